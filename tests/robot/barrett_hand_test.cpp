#include "prehend/robot/barrett_hand.h"

#include "prehend/geometry/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace prehend::robot {

using geometry::Vec3;
namespace {

constexpr double kPi = std::numbers::pi;

void expect_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR((a - b).norm(), 0, tol) << a.transpose() << " vs " << b.transpose();
}

// The fingertips at three joint settings against hand computations from the cited dimensions
// are in hand_file_test.cpp (Bh8FingertipsAtThreeJointSettings).

// Spread 90 deg: F1 and F2 face each other along x (T-shaped hand), knuckles at x = -+0.075.
TEST(BarrettHand, SpreadNinetyPutsFingersOneAndTwoOpposite) {
  const BarrettHandModel hand;
  HandPose pose;
  pose.joints.spread_rad = kPi / 2;
  const HandGeometry g = forward_kinematics(hand, pose);
  expect_near(g.fingers[0].knuckle_m, Vec3(-0.075, 0, 0.0754), 1e-12);
  expect_near(g.fingers[1].knuckle_m, Vec3(0.075, 0, 0.0754), 1e-12);
  expect_near(g.fingers[2].knuckle_m, Vec3(0, 0.05, 0.0754), 1e-12);
}

TEST(BarrettHand, ChainKeepsLinkLengthsAndMovesRigidly) {
  const BarrettHandModel hand;
  geometry::Random rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    HandPose pose;
    pose.joints.spread_rad = rng.uniform(0, kPi);
    for (double& q : pose.joints.proximal_rad) q = rng.uniform(0, hand.proximal_max_rad);
    const HandGeometry local = forward_kinematics(hand, pose);
    pose.wrist_position_m = Vec3(rng.normal(), rng.normal(), rng.normal());
    pose.orientation = Eigen::Quaterniond(rng.normal(), rng.normal(), rng.normal(), rng.normal());
    pose.orientation.normalize();
    const HandGeometry g = forward_kinematics(hand, pose);
    const Eigen::Matrix3d r = pose.orientation.toRotationMatrix();
    for (int k = 0; k < 3; ++k) {
      const FingerChain& f = g.fingers[k];
      EXPECT_NEAR((f.knuckle_m - f.base_m).norm(), k == 2 ? hand.a1_m : hand.a1_m, 1e-12);
      EXPECT_NEAR((f.distal_m - f.knuckle_m).norm(), hand.a2_m, 1e-12);
      EXPECT_NEAR((f.tip_end_m - f.distal_m).norm(), hand.a3_m, 1e-12);
      EXPECT_NEAR((f.fingertip_m - f.tip_end_m).norm(), hand.d3_m, 1e-12);
      EXPECT_NEAR((f.fingertip_m - f.tip_end_m).dot(f.tip_end_m - f.distal_m), 0, 1e-12);
      EXPECT_NEAR(f.pad_normal.norm(), 1, 1e-12);
      expect_near(f.fingertip_m, pose.wrist_position_m + r * local.fingers[k].fingertip_m, 1e-12);
      // The finger moves in the plane through its spread axis and the approach axis.
      EXPECT_NEAR((f.fingertip_m - f.base_m).dot((f.knuckle_m - f.base_m).cross(g.approach)), 0,
                  1e-12);
    }
  }
}

TEST(BarrettHand, ChainDerivativesMatchFiniteDifferences) {
  const BarrettHandModel hand;
  geometry::Random rng(4);
  const double h = 1e-6;
  for (int trial = 0; trial < 30; ++trial) {
    const int k = trial % 3;
    const double s = rng.uniform(0.1, 3.0), q = rng.uniform(0.1, 2.3);
    const FingerChainHandFrame f = finger_chain_hand_frame(hand, k, s, q);
    const FingerChainHandFrame sp = finger_chain_hand_frame(hand, k, s + h, q);
    const FingerChainHandFrame sm = finger_chain_hand_frame(hand, k, s - h, q);
    const FingerChainHandFrame qp = finger_chain_hand_frame(hand, k, s, q + h);
    const FingerChainHandFrame qm = finger_chain_hand_frame(hand, k, s, q - h);
    for (int i = 0; i < 5; ++i) {
      expect_near(f.d_spread[i], (sp.points_m[i] - sm.points_m[i]) / (2 * h), 1e-8);
      expect_near(f.d_proximal[i], (qp.points_m[i] - qm.points_m[i]) / (2 * h), 1e-8);
    }
  }
}

TEST(BarrettHand, CapsuleAndPalmDepths) {
  const Capsule c{Vec3(0, 0, 0), Vec3(1, 0, 0), 0.1};
  EXPECT_NEAR(capsule_depth_m(c, Vec3(0.5, 0.05, 0)), 0.05, 1e-15);
  EXPECT_NEAR(capsule_depth_m(c, Vec3(-0.05, 0, 0)), 0.05, 1e-15);   // round end
  EXPECT_NEAR(capsule_depth_m(c, Vec3(1.3, 0, 0)), -0.2, 1e-15);
  const BarrettHandModel hand;
  const HandGeometry g = forward_kinematics(hand, HandPose{});
  EXPECT_NEAR(palm_depth_m(hand, g, Vec3(0, 0, 0.0747)), 0.004, 1e-12);  // 4 mm under the surface
  EXPECT_NEAR(palm_depth_m(hand, g, Vec3(0.04, 0, 0.04)), 0.005, 1e-12);  // 5 mm inside the rim
  EXPECT_LT(palm_depth_m(hand, g, Vec3(0, 0, 0.1)), 0);
  // A point just under the F3 fingertip's pad is outside every link; one on the distal link's
  // axis is inside.
  const std::vector<Vec3> cloud = {g.fingers[2].fingertip_m + 0.001 * g.fingers[2].pad_normal,
                                   0.5 * (g.fingers[2].distal_m + g.fingers[2].tip_end_m),
                                   Vec3(0, 0, 0.06)};
  const CollisionReport r = hand_collisions(hand, g, cloud, 0.002);
  EXPECT_EQ(r.penetrating_points, 2);
  EXPECT_NEAR(r.max_depth_m, 0.0187, 1e-12);  // the palm point, 18.7 mm under the palm surface
  EXPECT_EQ(hand_collisions(hand, g, std::span(cloud).first(1), 0.002).penetrating_points, 0);
}

TEST(BarrettHand, FingertipAreaRange) {
  const BarrettHandModel hand;
  const AreaRange a = fingertip_area_range(hand, 8);
  EXPECT_GE(a.min_m2, 0);
  EXPECT_LT(a.min_m2, 1e-4);
  // The widest triangle is below the one of the fully open hand's reach circle (r < 0.23 m).
  EXPECT_GT(a.max_m2, 0.01);
  EXPECT_LT(a.max_m2, 3 * std::sqrt(3.0) / 4 * 0.23 * 0.23);
  // The longest fingertip distance: at least that of the open hand at full spread (a grid
  // point), at most the reach circle's diameter.
  HandPose open;
  open.joints.spread_rad = hand.spread_max_rad;
  const auto t = fingertips(hand, open);
  EXPECT_GE(a.max_side_m, (t[0] - t[2]).norm());
  EXPECT_GE(a.max_side_m, (t[0] - t[1]).norm());
  EXPECT_LT(a.max_side_m, 2 * 0.23);
}

}  // namespace
}  // namespace prehend::robot
