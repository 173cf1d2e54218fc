#include "prehend/geometry/frame.h"

#include "prehend/error.h"
#include "prehend/geometry/mass_properties.h"
#include "prehend/geometry/primitives.h"
#include "test_util.h"

#include <gtest/gtest.h>

namespace prehend::geometry {
namespace {

TEST(Frame, ParseAxis) {
  EXPECT_EQ(parse_axis("x", "--up"), Vec3::UnitX());
  EXPECT_EQ(parse_axis("+y", "--up"), Vec3::UnitY());
  EXPECT_EQ(parse_axis("-z", "--up"), -Vec3::UnitZ());
  EXPECT_EQ(parse_axis(" -X ", "--up"), -Vec3::UnitX());
  EXPECT_EQ(parse_axis("0,0,1", "--up"), Vec3::UnitZ());
  EXPECT_EQ(parse_axis("1, -2.5, 3e-1", "--up"), Vec3(1, -2.5, 0.3));
  for (const char* bad : {"", "w", "+", "--z", "xy", "1,2", "1,2,3,4", "1,,2", "a,b,c", "0,0,0",
                          "nan,0,1", "inf,0,0", "1,2,3,"}) {
    EXPECT_THROW(parse_axis(bad, "--up"), InputError) << bad;
  }
  try {
    parse_axis("sideways", "--front");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "--front");
  }
}

TEST(Frame, MakeFrameNormalisesAndRejects) {
  const Frame f = make_frame(Vec3(0, 0, 2), Vec3(0, -3, 0));
  EXPECT_EQ(f.up, Vec3::UnitZ());
  EXPECT_EQ(f.front, -Vec3::UnitY());
  EXPECT_THROW(make_frame(Vec3(0, 0, 1), Vec3(0, 1, 0.01)), InputError);
  EXPECT_THROW(make_frame(Vec3(0, 0, 1), Vec3(0, 0, -1)), InputError);
  EXPECT_THROW(make_frame(Vec3::Zero(), Vec3::UnitX()), InputError);
  EXPECT_THROW(make_frame(Vec3::UnitX(), Vec3::Zero()), InputError);
  EXPECT_NO_THROW(make_frame(Vec3(0, 0, 1), Vec3(0, 1, 1e-8)));
}

// A z-up model facing -y: up (+z) becomes +y, front (-y) becomes +z and x stays x, so
// (x, y, z) -> (x, z, -y).
TEST(Frame, ZUpModelRotatesIntoTheCanonicalFrame) {
  const Frame frame = make_frame(parse_axis("+z", "up"), parse_axis("-y", "front"));
  const CanonicalTransform T = canonical_transform(frame, BoundingBox{});
  EXPECT_LT((T.point_to_canonical(Vec3(0, 0, 1)) - Vec3(0, 1, 0)).norm(), 1e-15);
  EXPECT_LT((T.point_to_canonical(Vec3(0, -1, 0)) - Vec3(0, 0, 1)).norm(), 1e-15);
  EXPECT_LT((T.point_to_canonical(Vec3(1, 0, 0)) - Vec3(1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((T.point_to_canonical(Vec3(1, 2, 3)) - Vec3(1, 3, -2)).norm(), 1e-15);
  EXPECT_NEAR(T.T_canonical_input.linear().determinant(), 1.0, 1e-15);
  EXPECT_EQ(T.scale, 1.0);

  // A tall (z) box stands tall along canonical y and keeps its positive volume.
  const TriangleMesh box = make_box(Vec3(0.1, 0.2, 0.9), Vec3(0, 0, 0.45));
  const TriangleMesh canonical = transformed(box, T);
  const BoundingBox b = bounding_box(canonical.vertices);
  EXPECT_LT((b.size() - Vec3(0.1, 0.9, 0.2)).norm(), 1e-15);
  EXPECT_NEAR(b.min.y(), 0.0, 1e-15);
  EXPECT_NEAR(mass_properties(canonical, true).volume_m3, 0.1 * 0.2 * 0.9, 1e-15);
}

// R up = +y, R front = +z and R is a proper rotation, for random orthogonal frames.
TEST(Frame, RandomFramesMapUpAndFront) {
  Random rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d Q = test::random_rotation(rng);
    const Frame frame = make_frame(Q.col(0), Q.col(1));
    const CanonicalTransform T = canonical_transform(frame, BoundingBox{});
    const Eigen::Matrix3d R = T.T_canonical_input.linear();
    EXPECT_LT((R * frame.up - Vec3::UnitY()).norm(), 1e-12);
    EXPECT_LT((R * frame.front - Vec3::UnitZ()).norm(), 1e-12);
    EXPECT_LT((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  }
}

TEST(Frame, RoundTrip) {
  Random rng(6);
  const BoundingBox box = bounding_box({Vec3(-3, 1, 2), Vec3(5, 4, 2.5)});
  for (const CanonicalOptions& options :
       {CanonicalOptions{}, CanonicalOptions{.fit_to_box = true}, CanonicalOptions{.center = true},
        CanonicalOptions{.fit_to_box = true, .box_side_m = 2.0, .center = true}}) {
    const Eigen::Matrix3d Q = test::random_rotation(rng);
    const CanonicalTransform T = canonical_transform(make_frame(Q.col(2), Q.col(0)), box, options);
    for (int i = 0; i < 20; ++i) {
      const Vec3 p(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10));
      EXPECT_LT((T.point_to_input(T.point_to_canonical(p)) - p).norm(), 1e-12);
      const Vec3 n = Vec3(rng.normal(), rng.normal(), rng.normal()).normalized();
      EXPECT_LT((T.normal_to_input(T.normal_to_canonical(n)) - n).norm(), 1e-12);
    }
  }
}

// seed 000's pre-processing: the largest side becomes 0.5 m, and with centering the box centre
// goes to the origin; a z-up 2 x 3 x 8 model ends 0.125 x 0.5 x 0.1875 (x, y, z).
TEST(Frame, FitToBoxGivesLargestSideHalfAMetre) {
  const TriangleMesh model = make_box(Vec3(2, 3, 8), Vec3(10, 20, 30));
  const Frame frame = make_frame(Vec3::UnitZ(), -Vec3::UnitY());
  const BoundingBox input_box = bounding_box(model.vertices);
  const CanonicalTransform T =
      canonical_transform(frame, input_box, {.fit_to_box = true, .center = true});
  EXPECT_DOUBLE_EQ(T.scale, 0.5 / 8);
  const BoundingBox b = bounding_box(transformed(model, T).vertices);
  EXPECT_NEAR(b.size().maxCoeff(), 0.5, 1e-15);
  EXPECT_LT((b.size() - Vec3(0.125, 0.5, 0.1875)).norm(), 1e-15);
  EXPECT_LT((0.5 * (b.min + b.max)).norm(), 1e-14);

  // Without centering the box keeps its (scaled, rotated) place.
  const CanonicalTransform S = canonical_transform(frame, input_box, {.fit_to_box = true});
  const BoundingBox c = bounding_box(transformed(model, S).vertices);
  EXPECT_LT((0.5 * (c.min + c.max) - Vec3(10, 30, -20) / 16).norm(), 1e-14);
  EXPECT_THROW(canonical_transform(frame, BoundingBox{}, {.fit_to_box = true}), InputError);
  EXPECT_THROW(canonical_transform(frame, bounding_box({Vec3(1, 1, 1)}), {.fit_to_box = true}),
               InputError);
}

TEST(Frame, CloudNormalsRotate) {
  PointCloud cloud;
  cloud.points = {Vec3(1, 2, 3), Vec3(0, 0, 1)};
  cloud.normals = {Vec3(0, 0, 1), Vec3(0, -1, 0)};
  const CanonicalTransform T = canonical_transform(
      make_frame(Vec3::UnitZ(), -Vec3::UnitY()), bounding_box(cloud.points), {.fit_to_box = true});
  const PointCloud out = transformed(cloud, T);
  ASSERT_TRUE(out.has_normals());
  EXPECT_LT((out.normals[0] - Vec3::UnitY()).norm(), 1e-15);
  EXPECT_LT((out.normals[1] - Vec3::UnitZ()).norm(), 1e-15);
  EXPECT_LT((out.points[0] - T.scale * Vec3(1, 3, -2)).norm(), 1e-15);
}

}  // namespace
}  // namespace prehend::geometry
