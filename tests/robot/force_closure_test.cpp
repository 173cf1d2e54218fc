#include "prehend/robot/force_closure.h"

#include "prehend/error.h"
#include "robot_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace prehend::robot {

using geometry::Vec3;
namespace {

using test::on_cylinder;
constexpr double kPi = std::numbers::pi;

Triplet around_cylinder(double radius_m = 0.03) {
  return {on_cylinder(radius_m, 0, 0.01), on_cylinder(radius_m, 2 * kPi / 3, 0.01),
          on_cylinder(radius_m, 4 * kPi / 3, 0.01)};
}

TEST(PlanarForceClosure, ThreeContactsAroundCylinder) {
  const PlanarClosure pc = planar_force_closure(around_cylinder());
  EXPECT_TRUE(pc.full_rank);
  for (const PlanarCone& c : pc.cones) {
    EXPECT_TRUE(c.cut);
    // The contact plane z = 0.01 holds the cone axis, so the cut is the cone's full width:
    // the two edges are 2 atan(0.6) apart and lie in the plane.
    EXPECT_NEAR(std::acos(c.edge_a.dot(c.edge_b)), 2 * std::atan(0.6), 1e-12);
    EXPECT_NEAR(c.edge_a.z(), 0, 1e-12);
    EXPECT_NEAR(c.edge_a.norm(), 1, 1e-12);
  }
  EXPECT_TRUE(pc.force_closure);
}

TEST(PlanarForceClosure, ThreeContactsOnOneFace) {
  const Vec3 up = Vec3::UnitZ();
  const Triplet t = {Contact{{0, 0, 0.02}, up}, Contact{{0.03, 0, 0.02}, up},
                     Contact{{0, 0.02, 0.02}, up}};
  const PlanarClosure pc = planar_force_closure(t);
  EXPECT_TRUE(pc.full_rank);
  for (const PlanarCone& c : pc.cones) EXPECT_FALSE(c.cut);  // cone axis normal to the plane
  EXPECT_FALSE(pc.force_closure);
  EXPECT_FALSE(planar_force_closure(t, {.mu = 100}).force_closure);
}

TEST(PlanarForceClosure, FrictionlessNeverCloses) {
  EXPECT_FALSE(planar_force_closure(around_cylinder(), {.mu = 0}).force_closure);
  geometry::Random rng(7);
  const test::SolidSampler solids[] = {
      {test::Solid::kSphere}, {test::Solid::kCylinder}, {test::Solid::kBox}};
  for (const auto& s : solids) {
    for (int i = 0; i < 2000; ++i) {
      const Triplet t = {s.draw(rng), s.draw(rng), s.draw(rng)};
      ASSERT_FALSE(planar_force_closure(t, {.mu = 0}).force_closure);
    }
  }
}

TEST(PlanarForceClosure, NegativeFrictionIsABug) {
  EXPECT_THROW((void)planar_force_closure(around_cylinder(), {.mu = -0.1}), InternalError);
}

TEST(PlanarForceClosure, CollinearContactsAreRankDeficient) {
  const Vec3 n = Vec3::UnitY();
  const Triplet t = {Contact{{0, 0, 0}, n}, Contact{{0.01, 0, 0}, -n}, Contact{{0.03, 0, 0}, n}};
  const PlanarClosure pc = planar_force_closure(t);
  EXPECT_FALSE(pc.full_rank);
  EXPECT_FALSE(pc.force_closure);
}

TEST(PlanarForceClosure, ConeTiltedOutOfThePlane) {
  // Contacts around a cylinder but the first normal tilted by gamma out of the contact plane:
  // the plane cuts its cone iff gamma < atan(mu), and then the cut's half-width t satisfies
  // cos t = cos(atan mu) / cos gamma.
  const double alpha = std::atan(0.6);
  for (double gamma : {0.3, 0.5, 0.55}) {
    Triplet t = around_cylinder();
    t[0].normal_out = Vec3(std::cos(gamma), 0, std::sin(gamma));
    const PlanarClosure pc = planar_force_closure(t);
    const bool cut = gamma < alpha;
    EXPECT_EQ(pc.cones[0].cut, cut) << gamma;
    if (cut) {
      const double half = 0.5 * std::acos(pc.cones[0].edge_a.dot(pc.cones[0].edge_b));
      EXPECT_NEAR(std::cos(half), std::cos(alpha) / std::cos(gamma), 1e-12);
    }
    EXPECT_EQ(pc.force_closure, cut) << gamma;
  }
}

TEST(PlanarForceClosure, InvariantUnderRigidMotionAndScale) {
  geometry::Random rng(11);
  const test::SolidSampler s{test::Solid::kBox};
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Vec3 shift(0.4, -1.2, 3.0);
  for (int i = 0; i < 3000; ++i) {
    Triplet t = {s.draw(rng), s.draw(rng), s.draw(rng)};
    const bool fc = planar_force_closure(t).force_closure;
    for (Contact& c : t) c = {2.5 * (rot * c.position_m) + shift, rot * c.normal_out};
    ASSERT_EQ(planar_force_closure(t).force_closure, fc) << i;
  }
}

TEST(GraspShapeCost, HandComputedCylinderTriplet) {
  // Equilateral triplet around a cylinder: each chord makes 30 degrees with the radius, so
  // chord directions lie inside a cone of half-angle atan(mu) iff atan(mu) > 30 degrees.
  // mu = 0.6: atan = 30.96 deg, all three pairs counter-overlap, C = 2 atan(0.6) - pi/3.
  EXPECT_EQ(counter_overlapping_pairs(around_cylinder(), {.mu = 0.6}), 3);
  EXPECT_NEAR(grasp_shape_cost(around_cylinder(), {.mu = 0.6}), 2 * std::atan(0.6) - kPi / 3,
              1e-12);
  // mu = 0.5: atan = 26.57 deg < 30, no pair counter-overlaps, C = min angle = pi/3.
  EXPECT_EQ(counter_overlapping_pairs(around_cylinder(), {.mu = 0.5}), 0);
  EXPECT_NEAR(grasp_shape_cost(around_cylinder(), {.mu = 0.5}), kPi / 3, 1e-12);
  // Two antipodal contacts and a third at 90 degrees: exactly the antipodal pair, C = 0.
  const Triplet t = {on_cylinder(0.03, 0, 0), on_cylinder(0.03, kPi, 0),
                     on_cylinder(0.03, kPi / 2, 0)};
  EXPECT_EQ(counter_overlapping_pairs(t), 1);
  EXPECT_EQ(grasp_shape_cost(t), 0.0);
}

TEST(TripletCost, Eq3To6) {
  const Triplet good = around_cylinder();
  const double area_m2 = 3 * std::sqrt(3.0) / 4 * 0.03 * 0.03;  // equilateral, circumradius r
  TripletCostOptions opt{.min_area_m2 = 0.5 * area_m2, .max_area_m2 = 2 * area_m2};
  TripletCost c = triplet_cost(good, {}, opt);
  EXPECT_NEAR(c.area_m2, area_m2, 1e-15);
  EXPECT_EQ(c.closure, 0.0);
  EXPECT_EQ(c.area, 0.0);
  EXPECT_NEAR(c.total, 0.8 * (2 * std::atan(0.6) - kPi / 3), 1e-12);
  opt.max_area_m2 = 0.9 * area_m2;
  c = triplet_cost(good, {}, opt);
  EXPECT_EQ(c.area, opt.area_penalty);
  c = triplet_cost(good, {.mu = 0}, opt);
  EXPECT_EQ(c.closure, opt.closure_penalty);
  // The longest side (not in the seed): the equilateral triangle's sides are r sqrt(3).
  opt.max_area_m2 = 2 * area_m2;
  const double side_m = 0.03 * std::sqrt(3.0);
  EXPECT_NEAR(triplet_cost(good, {}, opt).longest_side_m, side_m, 1e-15);
  opt.max_side_m = 1.01 * side_m;
  EXPECT_EQ(triplet_cost(good, {}, opt).area, 0.0);
  opt.max_side_m = 0.99 * side_m;
  EXPECT_EQ(triplet_cost(good, {}, opt).area, opt.area_penalty);
}

// Eq. 5 bounds the area only: two contacts a metre apart with the third near their line span
// a small triangle, which the area window admits; the side bound refuses it.
TEST(TripletCost, ALongThinTriangleIsOutOfTheHandsSpan) {
  const Triplet thin = {Contact{{0, 0, 0}, {-1, 0, 0}}, Contact{{1, 0, 0}, {1, 0, 0}},
                        Contact{{0.5, 0.01, 0}, {0, 1, 0}}};
  TripletCostOptions opt{.min_area_m2 = 0, .max_area_m2 = 0.0347};
  const TripletCost c = triplet_cost(thin, {}, opt);
  EXPECT_NEAR(c.area_m2, 0.005, 1e-12);
  EXPECT_EQ(c.area, 0.0);
  opt.max_side_m = 0.3;
  EXPECT_EQ(triplet_cost(thin, {}, opt).area, opt.area_penalty);
}

}  // namespace
}  // namespace prehend::robot
