// The mirror completion of a one-view graspable component (robot/completion.h): a heuristic,
// tested on the shape it assumes (a bar symmetric about the plane through its far silhouette).
#include "prehend/robot/completion.h"

#include "prehend/robot/close_hand.h"

#include "prehend/geometry/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace prehend::robot {
namespace {

using geometry::Vec3;

// The camera-facing half (z > 0) of a bar of radius 2 cm along y, seen along -z.
std::vector<Contact> front_half(int n) {
  std::vector<Contact> out;
  geometry::Random rng(3);
  for (int i = 0; i < n; ++i) {
    const double a = std::numbers::pi * (i + 0.5) / n;  // 0..pi: x = r cos a, z = r sin a > 0
    const Vec3 normal(std::cos(a), 0, std::sin(a));
    out.push_back({0.02 * normal + Vec3(0, rng.uniform(-0.05, 0.05), 0), normal});
  }
  return out;
}

TEST(MirrorCompletion, HalfBarBecomesTheWholeBar) {
  const std::vector<Contact> visible = front_half(200);
  std::vector<Vec3> cloud;
  for (const Contact& c : visible) cloud.push_back(c.position_m);
  cloud.push_back(Vec3(0.3, 0.3, 0.3));  // a body point: kept, never mirrored
  const MirrorCompletion m = mirror_complete(visible, cloud, Vec3(0, 0, -1), {.far_quantile = 1.0});
  // The far silhouette is z = r sin(pi / 400), almost 0: every other point gets its image.
  EXPECT_NEAR(m.plane_depth_m, -0.02 * std::sin(std::numbers::pi / 400), 1e-12);
  // The two silhouette points lie on the plane (one of them may sit an ulp in front of it).
  EXPECT_GE(m.mirrored, 198u);
  EXPECT_LE(m.mirrored, 199u);
  ASSERT_EQ(m.graspable.size(), visible.size() + m.mirrored);
  ASSERT_EQ(m.cloud.size(), cloud.size() + m.mirrored);
  for (std::size_t i = visible.size(); i < m.graspable.size(); ++i) {
    const Contact& c = m.graspable[i];
    EXPECT_LT(c.position_m.z(), -m.plane_depth_m);  // behind the plane, where the camera saw nothing
    EXPECT_NEAR(std::hypot(c.position_m.x(), c.position_m.z() + 2 * m.plane_depth_m), 0.02, 1e-12);
    EXPECT_NEAR(c.normal_out.norm(), 1, 1e-12);
    EXPECT_LT(c.normal_out.z(), 0);  // outward on the back
    EXPECT_EQ(m.cloud[cloud.size() + (i - visible.size())], c.position_m);
  }
  // The point straight in front (normal +z) faces its image (normal -z): an antipodal pair.
  const Contact& front = m.graspable[100];
  int images = 0;
  for (std::size_t i = visible.size(); i < m.graspable.size(); ++i) {
    const Contact& back = m.graspable[i];
    if (back.position_m.x() != front.position_m.x() || back.position_m.y() != front.position_m.y()) continue;
    ++images;
    EXPECT_LT(front.normal_out.dot(back.normal_out), -0.99);
    EXPECT_NEAR((front.position_m - back.position_m).norm(), 0.04, 1e-3);  // the diameter, less 2 x the plane offset
  }
  EXPECT_EQ(images, 1);
}

// Two bars 20 cm apart, the second 10 cm deeper: each piece is mirrored about its own plane (one
// plane for both would put the near bar's back 10 cm behind it, in the air).
TEST(MirrorCompletion, EachPieceHasItsOwnPlane) {
  std::vector<Contact> visible = front_half(100);
  for (const Contact& c : front_half(100)) visible.push_back({c.position_m + Vec3(0.2, 0, -0.1), c.normal_out});
  const MirrorCompletion m = mirror_complete(visible, {}, Vec3(0, 0, -1), {.far_quantile = 1.0});
  EXPECT_EQ(m.pieces, 2);
  for (std::size_t i = visible.size(); i < m.graspable.size(); ++i) {
    const Vec3& p = m.graspable[i].position_m;
    const Vec3 axis = p.x() > 0.1 ? Vec3(0.2, 0, -0.1) : Vec3::Zero();
    EXPECT_NEAR(std::hypot(p.x() - axis.x(), p.z() - axis.z()), 0.02, 2e-3) << i;  // on its own bar
    EXPECT_LT(p.z(), axis.z() + 1e-3);
  }
}

// A round bar (radius 2 cm, along x) lying on a table (y up, the table at y = 0), seen from 35 deg
// above the horizon: the visible points are those facing the camera. Mirrored about the plane
// perpendicular to the view, the images are pushed down towards the table (session 6's suspected
// cause); with the table's up the plane stands vertical, and every image keeps its height.
TEST(MirrorCompletion, WithATableThePlaneIsVertical) {
  const double r = 0.02, tilt = 35 * std::numbers::pi / 180;
  const Vec3 view(0, -std::sin(tilt), -std::cos(tilt));  // camera above, in front (+z), looking down
  std::vector<Contact> visible;
  for (int i = 0; i < 360; ++i) {
    const double a = 2 * std::numbers::pi * (i + 0.5) / 360;
    const Vec3 normal(0, std::sin(a), std::cos(a));
    if (normal.dot(view) > -0.17) continue;  // facing away, or grazing (dropped like the camera does)
    visible.push_back({Vec3(0.001 * (i % 40), r, 0) + r * normal, normal});
  }
  const std::vector<Vec3> cloud;
  const MirrorCompletion tilted = mirror_complete(visible, cloud, view, {.far_quantile = 1.0});
  double drop = 0;  // the most an image lies below its original (the plane tilted with the view)
  for (std::size_t k = visible.size(), i = 0; i < visible.size(); ++i)
    if (visible[i].position_m.dot(view) < tilted.plane_depth_m)
      drop = std::max(drop, visible[i].position_m.y() - tilted.graspable[k++].position_m.y());
  EXPECT_GT(drop, 0.01);  // the fault: the view's plane pushes images down, towards the table

  const MirrorCompletion m = mirror_complete(visible, cloud, view, {.far_quantile = 1.0, .up = Vec3::UnitY()});
  EXPECT_NEAR(m.axis.dot(Vec3::UnitY()), 0, 1e-12);
  EXPECT_NEAR(m.axis.z(), -1, 1e-12);
  ASSERT_GT(m.mirrored, 50u);
  // One piece, so image k belongs to the k-th visible point in front of the plane: a reflection
  // in a vertical plane keeps its height and its normal's vertical part.
  std::size_t k = visible.size();
  for (const Contact& v : visible) {
    if (v.position_m.dot(m.axis) >= m.plane_depth_m) continue;
    ASSERT_LT(k, m.graspable.size());
    const Contact& c = m.graspable[k++];
    EXPECT_NEAR(c.position_m.y(), v.position_m.y(), 1e-12);
    EXPECT_NEAR(c.normal_out.y(), v.normal_out.y(), 1e-12);
    EXPECT_GE(c.position_m.y(), -1e-9);  // never under the table
    EXPECT_LT(c.position_m.z(), m.plane_depth_m * m.axis.z() + 1e-12);  // behind the plane
  }
  EXPECT_EQ(k, m.graspable.size());
  // Mirror images keep their height: a reflection in a vertical plane.
  EXPECT_EQ(mirror_axis(Vec3(0, -1, 0), Vec3::UnitY()), Vec3(0, -1, 0));  // straight down: the view
  EXPECT_EQ(mirror_axis(view, Vec3::Zero()), view);                        // no table: the view
}

TEST(MirrorCompletion, TooFewPointsAreReturnedUnchanged) {
  const std::vector<Contact> two = {{Vec3(0, 0, 0.01), Vec3::UnitZ()}, {Vec3(0.01, 0, 0), Vec3::UnitX()}};
  const std::vector<Vec3> cloud = {Vec3::Zero()};
  const MirrorCompletion m = mirror_complete(two, cloud, Vec3(0, 0, -1));
  EXPECT_EQ(m.mirrored, 0u);
  EXPECT_EQ(m.graspable.size(), 2u);
  EXPECT_EQ(m.cloud.size(), 1u);
}

// A box |x| <= 1 cm, |y| <= 2 cm, |z| <= 3 cm seen by a camera on the +x axis: only its face
// x = +1 cm is seen (every other face turns away from the eye or is edge-on).
constexpr double kHx = 0.01, kHy = 0.02, kHz = 0.03;
std::vector<Vec3> seen_face(double step) {
  std::vector<Vec3> out;
  for (double y = -kHy; y <= kHy + 1e-12; y += step)
    for (double z = -kHz; z <= kHz + 1e-12; z += step) out.push_back(Vec3(kHx, y, z));
  return out;
}

TEST(OcclusionShadow, FillsTheUnseenSpaceBehindTheSeenFaceToItsDepth) {
  const Vec3 eye(1, 0, 0);
  const std::vector<Vec3> face = seen_face(0.002);
  const OcclusionShadow s = occlusion_shadow(face, eye, {}, {}, {.depth_m = 0.04, .voxel_m = 0.005});
  EXPECT_EQ(s.casting, face.size());
  ASSERT_FALSE(s.points.empty());
  for (const Vec3& q : s.points) {
    EXPECT_LT(q.x(), kHx - 0.004);           // behind the face, seen from the eye
    EXPECT_GT(q.x(), kHx - 0.04 - 1e-9);     // no deeper than depth_m (rays almost along -x)
  }
  // Every point of the hidden box is within a voxel's diagonal of a sample.
  for (double x = -kHx; x <= kHx - 0.005; x += 0.003)
    for (double z = -0.025; z <= 0.025; z += 0.01) {
      double nearest = 1e300;
      for (const Vec3& q : s.points) nearest = std::min(nearest, (q - Vec3(x, 0.01, z)).norm());
      EXPECT_LT(nearest, 0.005 * std::sqrt(3.0) + 1e-9) << x << " " << z;
    }
  // The graspable part casts no shadow (its hidden back is the mirror completion's), and the
  // table cuts the shadow.
  std::vector<Contact> graspable;
  for (const Vec3& p : face) graspable.push_back({p, Vec3::UnitX()});
  EXPECT_TRUE(occlusion_shadow(face, eye, graspable, {}).points.empty());
  const OcclusionShadow cut = occlusion_shadow(face, Vec3(1, 0, 1), {}, SupportPlane{Vec3::UnitZ(), -kHz});
  ASSERT_FALSE(cut.points.empty());
  for (const Vec3& q : cut.points) EXPECT_GE(q.z(), -kHz);
}

// The BarrettHand from above (approach -z), palm 1 cm over the box: the fingers closing on the
// unseen faces find nothing the camera saw and close through the real box; with the shadow in
// the cloud they stop on it, outside the box (issue 16: "the hand starts N mm inside the object").
TEST(OcclusionShadow, AFingerClosingIntoTheHiddenSideOfABoxIsStopped) {
  const BarrettHandModel hand;
  HandPose pose;
  Eigen::Matrix3d r;
  r.col(0) = Vec3::UnitX();
  r.col(1) = -Vec3::UnitY();
  r.col(2) = -Vec3::UnitZ();
  pose.orientation = Eigen::Quaterniond(r);
  const Vec3 palm = forward_kinematics(hand, pose).palm_center_m;
  pose.wrist_position_m = Vec3(0, 0, kHz + 0.01) - palm;
  std::vector<Vec3> solid;  // the real box, to measure how far the closed hand is inside it
  for (double x = -kHx; x <= kHx + 1e-12; x += 0.002)
    for (double y = -kHy; y <= kHy + 1e-12; y += 0.002)
      for (double z = -kHz; z <= kHz + 1e-12; z += 0.002) solid.push_back(Vec3(x, y, z));
  const std::vector<Vec3> face = seen_face(0.002);
  const ClosedHand seen_only = close_fingers(hand, pose, face);
  ASSERT_TRUE(seen_only.palm_clear);
  const CollisionReport into = hand_collisions(hand, forward_kinematics(hand, seen_only.pose), solid, 0.0);
  EXPECT_GT(into.max_depth_m, 0.006);  // the premise: without the shadow a link passes through the box
  std::vector<Vec3> cloud = face;
  const OcclusionShadow s = occlusion_shadow(face, Vec3(1, 0, 0), {}, {});
  cloud.insert(cloud.end(), s.points.begin(), s.points.end());
  const ClosedHand shadowed = close_fingers(hand, pose, cloud);
  ASSERT_TRUE(shadowed.palm_clear);
  const CollisionReport out = hand_collisions(hand, forward_kinematics(hand, shadowed.pose), solid, 0.0);
  EXPECT_LT(out.max_depth_m, 0.004);  // at most a sample spacing
  EXPECT_GT(shadowed.fingers_touching, seen_only.fingers_touching);
}

}  // namespace
}  // namespace prehend::robot
