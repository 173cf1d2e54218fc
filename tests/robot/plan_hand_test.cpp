// The pipeline (DPSO triplet + epsilon + Eq. 7) in-process, and `prehend plan-hand` end to end
// with real files, including malformed ones.
#include "prehend/robot/hand_model.h"
#include "prehend/robot/parallel_jaw.h"
#include "prehend/robot/plan_hand.h"

#include "prehend/error.h"
#include "prehend/geometry/primitives.h"
#include "prehend/geometry/random.h"
#include "prehend/geometry/sampling.h"
#include "prehend/io/write_mesh.h"
#include "support/test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <utility>

namespace prehend::robot {

using geometry::Vec3;
namespace {

using prehend::test::run_command;
using prehend::test::slurp;
using prehend::test::TempDir;

// A standing cylinder (r = 3 cm, h = 15 cm): the whole surface is graspable.
struct Cylinder {
  std::vector<Contact> graspable;
  std::vector<Vec3> cloud;
};
Cylinder cylinder(std::uint64_t seed) {
  geometry::Random rng(seed);
  const auto s = geometry::sample_surface(geometry::make_cylinder(0.03, 0.15, 96), 1500, {}, rng);
  Cylinder c;
  c.cloud = s.points;
  for (std::size_t i = 0; i < s.size(); ++i) c.graspable.push_back({s.points[i], s.normals[i]});
  return c;
}

TEST(PlanHand, CylinderIsGraspedAndEpsilonPositive) {
  const Cylinder c = cylinder(1);
  const HandPlan p = plan_hand(c.graspable, c.cloud);
  EXPECT_TRUE(p.success);
  EXPECT_TRUE(p.search.found());
  EXPECT_TRUE(planar_force_closure(p.contacts).force_closure);
  EXPECT_TRUE(p.quality.force_closure);
  EXPECT_GT(p.quality.epsilon, 0);
  // Success is the closed grasp: every finger touches, nothing of the hand inside the cloud,
  // the real contacts in force closure.
  EXPECT_TRUE(p.closed_success);
  EXPECT_TRUE(p.closed.palm_clear);
  EXPECT_EQ(p.closed.fingers_touching, 3);
  EXPECT_EQ(p.closed.final_collisions.penetrating_points, 0);
  EXPECT_GT(p.closed_quality.epsilon, 0);
  // Without friction nothing is in force closure: no plan succeeds.
  PlanHandOptions frictionless;
  frictionless.friction.mu = 0;
  frictionless.attempts = 1;
  const HandPlan q = plan_hand(c.graspable, c.cloud, frictionless);
  EXPECT_FALSE(q.search.found());
  EXPECT_FALSE(q.success);
}

TEST(PlanHand, AreaRangeComesFromTheHand) {
  const PlanHandOptions o = resolved({});
  const AreaRange a = fingertip_area_range(o.hand.hand);
  EXPECT_EQ(o.search.cost.min_area_m2, a.min_m2);
  EXPECT_EQ(o.search.cost.max_area_m2, a.max_m2);
  EXPECT_EQ(o.search.cost.max_side_m, a.max_side_m);
  EXPECT_EQ(o.search.friction.mu, o.friction.mu);
}

TEST(PlanHand, CollectsSuccessfulConfigurations) {
  std::vector<GraspablePart> parts(2);
  for (int i = 0; i < 2; ++i) {
    const Cylinder c = cylinder(10 + i);
    parts[i] = {"cylinder" + std::to_string(i), c.graspable, c.cloud};
  }
  PlanHandOptions o;
  const ConfigurationCollection a = collect_configurations(parts, 3, o, 1);
  const ConfigurationCollection b = collect_configurations(parts, 3, o, 2);
  const auto& one = a.configurations;
  const auto& two = b.configurations;
  ASSERT_EQ(one.size(), two.size());
  EXPECT_GE(one.size(), 3u);
  // The counts add up: one configuration per seed at most, up to `attempts` searches per seed.
  EXPECT_EQ(a.seeds, 6);
  EXPECT_EQ(a.configured, static_cast<long>(one.size()));
  EXPECT_LE(a.configured, a.seeds);
  EXPECT_GE(a.searches, a.seeds);
  EXPECT_LE(a.searches, a.seeds * o.attempts);
  EXPECT_LE(a.configured + a.duplicates, a.found);
  EXPECT_EQ(a.searches, b.searches);
  EXPECT_EQ(a.duplicates, b.duplicates);
  std::set<std::pair<int, TripletIndex>> distinct;
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].part, two[i].part);
    EXPECT_EQ(one[i].triplet, two[i].triplet);
    EXPECT_EQ(one[i].sample.wrist_position_m, two[i].sample.wrist_position_m);
    // Collected means the closed grasp holds in force closure with all three fingers touching.
    EXPECT_TRUE(one[i].closed_quality.force_closure);
    EXPECT_EQ(one[i].closed.fingers_touching, 3);
    // ... by the one grasp test plan_hand uses (session 9: close_and_check, which the ELM study
    // also applies to a predicted wrist); closed again from the collected pose, it gives the same.
    const ClosedGrasp again = close_and_check(one[i].hand.pose, parts[one[i].part].cloud_m, o);
    EXPECT_TRUE(again.success);
    EXPECT_EQ(again.closed.fingers_touching, 3);
    EXPECT_DOUBLE_EQ(again.quality.epsilon, one[i].closed_quality.epsilon);
    // Contacts are stored in finger order: finger k's contact is contact_of_finger[k] of the
    // triplet.
    const auto& graspable = parts[one[i].part].graspable;
    for (int k = 0; k < 3; ++k) {
      const Vec3 contact = graspable[one[i].triplet[one[i].hand.contact_of_finger[k]]].position_m;
      EXPECT_EQ(one[i].sample.contacts[k].position_m, contact);
    }
    // No triplet is collected twice on a part.
    TripletIndex key = one[i].triplet;
    std::sort(key.begin(), key.end());
    EXPECT_TRUE(distinct.insert({one[i].part, key}).second) << "configuration " << i;
  }
}

// Three graspable points only (120 degrees apart near the top of the cylinder): the one
// triplet is collected once, and every later DPSO run that finds it again counts as a duplicate.
TEST(PlanHand, CollectsATripletOnce) {
  const Cylinder c = cylinder(1);
  GraspablePart part{"three points", {}, c.cloud};
  for (int k = 0; k < 3; ++k) {
    const double t = 2 * std::numbers::pi * k / 3 + 0.3;
    const Vec3 n(std::cos(t), std::sin(t), 0);
    part.graspable.push_back({0.03 * n + Vec3(0, 0, 0.045), n});
  }
  PlanHandOptions o;
  o.attempts = 2;
  const ConfigurationCollection r = collect_configurations(std::span(&part, 1), 3, o);
  ASSERT_EQ(r.configurations.size(), 1u);
  EXPECT_EQ(r.seeds, 3);
  EXPECT_EQ(r.searches, 1 + 2 * 2);  // the first seed succeeds at once, the others try twice
  EXPECT_EQ(r.found, 5);
  EXPECT_EQ(r.duplicates, 4);
}

// The table (issue 16): a 5 x 5 x 10 cm box standing on z = 0 whose graspable points are its
// sides' lowest 2 cm. Without a table the gripper may come from below; with the table at the
// box's base every pose the planner accepts keeps all five boxes above it, and the BarrettHand's
// closed grasp, if any, does too.
TEST(PlanHand, PosesThroughTheTableAreRefused) {
  geometry::Random rng(3);
  const auto s = geometry::sample_surface(geometry::make_box(Vec3(0.05, 0.05, 0.1), Vec3(0, 0, 0.05)), 3000, {}, rng);
  std::vector<Contact> low;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.points[i].z() < 0.02 && std::abs(s.normals[i].z()) < 0.1) low.push_back({s.points[i], s.normals[i]});
  const ParallelJawModel jaw = load_hand("franka-hand").jaw;
  const SupportPlane table{Vec3::UnitZ(), 0.0};
  JawPlanOptions free_options;
  const JawPlan free_plan = plan_parallel_jaw(low, s.points, jaw, free_options);
  ASSERT_TRUE(free_plan.success);
  EXPECT_GT(jaw_below_table_m(jaw, free_plan.pose, table), 0.002);  // it came through the table
  JawPlanOptions on_table;
  on_table.table = table;
  const JawPlan plan = plan_parallel_jaw(low, s.points, jaw, on_table);
  if (plan.success) {
    EXPECT_LE(jaw_below_table_m(jaw, plan.pose, table), 0.002);
  }
  EXPECT_NEAR(plan.below_table_m, jaw_below_table_m(jaw, plan.pose, table), 1e-12);
  PlanHandOptions o;
  o.table = table;
  const HandPlan hand = plan_hand(low, s.points, o);
  EXPECT_NEAR(hand.below_table_m, hand_below_table_m(o.hand.hand, hand.closed.pose, table), 1e-12);
  if (hand.closed_success) {
    EXPECT_LE(hand.below_table_m, 0.002);
  }
}

// Session 8: gravity's lever about a grasp axis, against the hand computation: pads along x, the
// centre of mass d off the pads' midpoint horizontally across the axis (lever d), along the axis
// or straight under it (lever 0), and in general |x . (r x -up)|.
TEST(PlanHand, GravityLeverAboutTheGraspAxis) {
  const Vec3 up = Vec3::UnitY();
  const ContactPair pair{Contact{Vec3(-0.01, 0.1, 0), Vec3(-1, 0, 0)}, Contact{Vec3(0.01, 0.1, 0), Vec3(1, 0, 0)}};
  EXPECT_NEAR(gravity_lever_m(pair, Vec3(0, 0.1, 0.07), up), 0.07, 1e-15);
  EXPECT_NEAR(gravity_lever_m(pair, Vec3(0.2, 0.1, 0), up), 0.0, 1e-15);
  EXPECT_NEAR(gravity_lever_m(pair, Vec3(0, -0.3, 0), up), 0.0, 1e-15);
  EXPECT_NEAR(gravity_lever_m(pair, Vec3(0.05, 0.03, -0.04), 2 * up), 0.04, 1e-15);
}

// Session 8 (traced on the end-to-end study: mug_006, the gripper pinched the handle 2.4-7 cm
// from the centre of mass in 4 of 5 views and the mug turned out of the pads): a 30 cm bar of
// 3 cm square section lying along x on a table, every side face graspable. With the table the
// pairs are tried by gravity's lever about the cloud's centroid, so the pinch is near the bar's
// middle; the pre-grasp opening is then as wide as the scene allows (measured: 37.6 of the 40 mm
// stroke per pad, the approach being tilted, a wider pad's corner would reach the table), and the
// pose is clear of the cloud and above the table.
TEST(PlanHand, GripperPinchesNearTheCentreOfMassAndOpensWide) {
  geometry::Random rng(5);
  const auto s = geometry::sample_surface(geometry::make_box(Vec3(0.30, 0.03, 0.03), Vec3(0.05, 0, 0.015)), 6000, {}, rng);
  std::vector<Contact> sides;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (std::abs(s.normals[i].z()) < 0.1 && std::abs(s.normals[i].x()) < 0.1) sides.push_back({s.points[i], s.normals[i]});
  const ParallelJawModel jaw = load_hand("franka-hand").jaw;
  JawPlanOptions o;
  o.table = {Vec3::UnitZ(), 0.0};
  const JawPlan plan = plan_parallel_jaw(sides, s.points, jaw, o);
  ASSERT_TRUE(plan.success);
  const Vec3 mid = 0.5 * (plan.contacts[0].position_m + plan.contacts[1].position_m);
  EXPECT_LT(std::abs(mid.x() - 0.05), 0.01);
  EXPECT_LT(gravity_lever_m(plan.contacts, Vec3(0.05, 0, 0.015), Vec3::UnitZ()), 0.01);
  EXPECT_GT(plan.pose.half_opening_m, 0.5 * (plan.contacts[1].position_m - plan.contacts[0].position_m).norm() + o.clearance_m + 0.015);
  EXPECT_LE(plan.pose.half_opening_m, jaw.max_half_opening_m);
  EXPECT_EQ(jaw_collisions(jaw, plan.pose, s.points, o.penetration_tolerance_m).penetrating_points, 0);
  EXPECT_LE(jaw_below_table_m(jaw, plan.pose, o.table), o.penetration_tolerance_m);
  JawPlanOptions narrow = o;
  narrow.open_wide = false;
  const JawPlan planned = plan_parallel_jaw(sides, s.points, jaw, narrow);
  // Session 10: the pads close along the normals' bisector (the pose's y), so the opening is
  // the pair's width along it.
  const Vec3 closing = planned.pose.orientation.toRotationMatrix().col(1);
  EXPECT_NEAR(planned.pose.half_opening_m,
              0.5 * std::abs((planned.contacts[1].position_m - planned.contacts[0].position_m).dot(closing)) + o.clearance_m, 1e-12);
  EXPECT_GT(std::abs(closing.dot((planned.contacts[1].normal_out - planned.contacts[0].normal_out).normalized())), 1 - 1e-9);
}

// Session 8 (traced on the end-to-end study: pliers_018, view 2, lying flat: 600 graspable
// points, nearly all on the top face with their normals up, and 7 antipodal pairs within the
// stroke among the 179,700; 4,000 random draws found none). A 6 mm plate, 600 points on its
// top, 3 on each long side 4 cm apart: 9 antipodal pairs among 183,315. When the 4,000 random
// draws find none (as here with the default seed), every pair is scored, so they are found.
TEST(PlanHand, GripperScoresEveryPairOfAFewHundredPoints) {
  std::vector<Contact> g;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 20; ++j) g.push_back({Vec3(-0.1 + 0.2 * i / 29, -0.019 + 0.038 * j / 19, 0.006), Vec3::UnitZ()});
  for (int k = 0; k < 3; ++k) {
    g.push_back({Vec3(0.01 * k, 0.02, 0.003), Vec3::UnitY()});
    g.push_back({Vec3(0.01 * k, -0.02, 0.003), -Vec3::UnitY()});
  }
  std::vector<Vec3> cloud;
  for (const Contact& c : g) cloud.push_back(c.position_m);
  const ParallelJawModel jaw = load_hand("franka-hand").jaw;
  JawPlanOptions draws_only;
  draws_only.max_pairs = 0;
  const JawPlan drawn = plan_parallel_jaw(g, cloud, jaw, draws_only);
  EXPECT_EQ(drawn.evaluations, 4000L);
  EXPECT_FALSE(drawn.pair_found);  // the traced failure
  const JawPlan plan = plan_parallel_jaw(g, cloud, jaw);
  EXPECT_EQ(plan.evaluations, 4000L + 606L * 605 / 2);
  ASSERT_TRUE(plan.pair_found);
  EXPECT_NEAR(std::abs(plan.contacts[0].normal_out.y()), 1.0, 1e-12);
}

// Session 8 (traced: pliers_018, views 0, 2, 3, and wrench_009, view 0, lying flat: their
// antipodal pairs lie a few mm above the table (measured 4.3 mm, wrench view 0; 7.1-7.5 mm,
// pliers view 2), and with the 20 mm pads centred on them every
// approach reached under it). A 6 mm thick bar on the table, its long sides graspable: the
// gripper is drawn back along its approach until the pads clear the table, the contacts still
// on the pads' faces, and the pose is clear of the cloud.
// A 20 cm x 3 cm bar `thickness` thick lying on the table (z up), its long sides graspable, and
// the gripper's plan on it.
struct FlatBarPlan {
  geometry::SurfaceSamples samples;
  ParallelJawModel jaw = load_hand("franka-hand").jaw;
  JawPlanOptions options;
  JawPlan plan;
  // The contacts' largest distance from the pads' centre along the approach.
  [[nodiscard]] double contact_offset_m() const {
    const Eigen::Matrix3d r = plan.pose.orientation.toRotationMatrix();
    double most = 0;
    for (const Contact& c : plan.contacts)
      most = std::max(most, std::abs((r.transpose() * (c.position_m - plan.pose.wrist_position_m)).z() - jaw.pad_centre_m));
    return most;
  }
};
FlatBarPlan plan_on_flat_bar(double thickness) {
  FlatBarPlan f;
  geometry::Random rng(7);
  f.samples = geometry::sample_surface(geometry::make_box(Vec3(0.20, 0.03, thickness), Vec3(0, 0, thickness / 2)), 6000, {}, rng);
  std::vector<Contact> sides;
  for (std::size_t i = 0; i < f.samples.size(); ++i)
    if (std::abs(f.samples.normals[i].y()) > 0.9) sides.push_back({f.samples.points[i], f.samples.normals[i]});
  f.options.table = {Vec3::UnitZ(), 0.0};
  f.plan = plan_parallel_jaw(sides, f.samples.points, f.jaw, f.options);
  return f;
}

TEST(PlanHand, GripperHoldsAThinFlatPartOnThePadsTips) {
  const FlatBarPlan f = plan_on_flat_bar(0.006);
  ASSERT_TRUE(f.plan.success) << failure_reason(f.plan);
  EXPECT_LE(jaw_below_table_m(f.jaw, f.plan.pose, f.options.table), f.options.penetration_tolerance_m);
  EXPECT_EQ(jaw_collisions(f.jaw, f.plan.pose, f.samples.points, f.options.penetration_tolerance_m).penetrating_points, 0);
  EXPECT_LE(f.contact_offset_m(), f.jaw.pad_half_m.z());  // on the pads' faces
}

// Session 10 (traced: wrench_009 view 0, 5.1 mm thick, lying flat): a pose that reaches the table
// rests on it instead, its lowest corner 0.5 mm above, the contacts still on the pads' faces.
// Until then poses up to the 2 mm tolerance into the table were planned, and in the simulator the
// arm pressed the pads into the table, where they dragged and did not close. A 4 mm bar on the
// table, its long sides graspable (contacts 0-4 mm up).
TEST(PlanHand, GripperPadsRestOnTheTableNotInIt) {
  const FlatBarPlan f = plan_on_flat_bar(0.004);
  ASSERT_TRUE(f.plan.success) << failure_reason(f.plan);
  EXPECT_LE(jaw_below_table_m(f.jaw, f.plan.pose, f.options.table), -0.0005 + 1e-9);
  EXPECT_LE(f.contact_offset_m(), f.jaw.pad_half_m.z() - 0.0005);  // on the pads' faces
}

// A hand that cannot close on anything: a 40 cm cube (wider than the hand's aperture: the
// fingers close on air, or no small triangle of contacts is in force closure) and a 3 mm cube
// (smaller than the fingertips' area) give no grasp, and the plan says why in one line, the
// first failed stage; nothing throws.
// Session 9: the gripper tries every antipodal pair (above the table) for a pose clear of the
// cloud before it says there is none; until then it stopped after 24 pairs (mug_006 view 1 of the
// study: no clear pose after 24 of its 117 pairs; with all 117 still none). A 4 cm cube whose two
// x faces are graspable, caged in a closed 12 cm box of points: every pose collides. (Session
// 10: with the pads closing along the faces' normals (x) a pose from +y put the cage's wall
// through the finger joints, where finger and body boxes meet: 0.6 mm deep in each, within the
// 2 mm tolerance, it was clear until jaw_collisions counted a point's depth in their union.)
TEST(PlanHand, GripperTriesEveryAntipodalPairBeforeSayingNoPoseIsClear) {
  geometry::Random rng(4);
  const auto cube = geometry::sample_surface(geometry::make_box(Vec3(0.04, 0.04, 0.04)), 2000, {}, rng);
  const auto cage = geometry::sample_surface(geometry::make_box(Vec3(0.12, 0.12, 0.12)), 20000, {}, rng);
  std::vector<Contact> graspable;
  std::vector<Vec3> cloud = cage.points;
  for (std::size_t i = 0; i < cube.size(); ++i) {
    cloud.push_back(cube.points[i]);
    if (std::abs(cube.normals[i].x()) > 0.99) graspable.push_back({cube.points[i], cube.normals[i]});
  }
  const ParallelJawModel jaw = load_hand("franka-hand").jaw;
  JawPlanOptions o;
  o.pair_samples = 200;  // the draws kept short: each antipodal draw is a candidate
  const JawPlan plan = plan_parallel_jaw(graspable, cloud, jaw, o);
  ASSERT_TRUE(plan.pair_found);
  EXPECT_FALSE(plan.success);
  EXPECT_EQ(failure_reason(plan).rfind("no gripper pose on the antipodal pairs is clear of the object", 0), 0u)
      << failure_reason(plan);
  // Every antipodal draw was tried: more than the old 24, and as many as the draws give.
  long antipodal = 0;
  geometry::Random draws(o.seed);
  const auto n = static_cast<std::uint32_t>(graspable.size());
  for (long k = 0; k < o.pair_samples; ++k) {
    const auto i = static_cast<std::uint32_t>(draws.index(n));
    auto j = static_cast<std::uint32_t>(draws.index(n - 1));
    if (j >= i) ++j;
    const ContactPair c{graspable[i], graspable[j]};
    const double w = (c[1].position_m - c[0].position_m).norm();
    antipodal += w <= 2 * (jaw.max_half_opening_m - o.clearance_m) && w >= 2 * jaw.pad_half_m.y() &&
                 antipodal_angle_rad(c) < std::atan(o.friction.mu);
  }
  EXPECT_GT(plan.pairs_above_table, 24);
  EXPECT_EQ(plan.pairs_above_table, antipodal);
}

TEST(PlanHand, HandThatCannotCloseOnAnythingSaysWhy) {
  for (const double side : {0.4, 0.003}) {
    geometry::Random rng(2);
    // Session 9: 20,000 samples (until then 1,500). Since a triplet's Eq. 7 solutions are closed
    // and checked until one can be placed, the 1,500 samples of the 40 cm cube (about 2.5 cm apart, against the 9
    // mm links) let one configuration close with a finger between the points: measured, 3 fingers
    // "touching" and the contacts in force closure on the cloud. The collision tests of a point
    // cloud need points closer than the links are thick (docs/barrett-hand.md, session 9). The
    // 3 mm cube keeps its 1,500.
    const std::size_t samples = side > 0.01 ? 20000 : 1500;
    const auto s = geometry::sample_surface(geometry::make_box(Vec3(side, side, side)), samples, {}, rng);
    std::vector<Contact> graspable;
    for (std::size_t i = 0; i < s.size(); ++i) graspable.push_back({s.points[i], s.normals[i]});
    const PlanHandOptions o = resolved(PlanHandOptions{});
    const HandPlan plan = plan_hand(graspable, s.points, o);
    EXPECT_FALSE(plan.success) << side;
    const std::string why = failure_reason(plan, o.hand.penetration_tolerance_m);
    // Measured: on the 40 cm cube the PSO finds a thin triplet and the palm runs into the cube;
    // on the 3 mm cube all three fingers touch but their contacts are not in force closure.
    const std::string no_triplet = "no force-closure triplet with the hand's fingertip area among the graspable points";
    const std::set<std::string> reasons = {
        no_triplet,
        "the hand's palm is inside the object", "the closed hand goes through the table",
        "only " + std::to_string(plan.closed.fingers_touching) + " of 3 fingers touch the object when closed",
        "the closed fingers' contacts are not in force closure"};
    EXPECT_TRUE(reasons.count(why)) << side << ": " << why;
    if (!plan.search.found()) {
      EXPECT_EQ(why, no_triplet);
    }
    const JawPlan jaw = plan_parallel_jaw(graspable, s.points, load_hand("franka-hand").jaw);
    EXPECT_FALSE(jaw.success) << side;
    EXPECT_FALSE(failure_reason(jaw).empty()) << side;
    EXPECT_EQ(failure_reason(jaw).find('\n'), std::string::npos);
  }
}

// Session 9: plan_hand keeps the candidate that passed more of the checks on the scan. Until then
// the closed contacts' epsilon came first: a hand whose palm was inside the object, closed on
// nothing (epsilon 0), beat every placed hand whose contacts were not in force closure
// (epsilon < 0). Traced on the study: hammer_008 view 1, screwdriver_012 view 1 and ladder_016
// view 0 ended "palm inside" with a placed, three-finger configuration among their attempts.
TEST(PlanHand, ACandidateThatPassesMoreChecksIsKeptWhateverItsEpsilon) {
  HandPlan inside;  // a triplet, configured, the palm inside: closed on nothing
  inside.search.cost = {};  // closure = area = 0: found
  inside.hand.starts = 12;
  inside.closed.palm_clear = false;
  inside.closed_quality.epsilon = 0;
  HandPlan placed = inside;  // palm clear, above the table, three fingers, not in force closure
  placed.closed.palm_clear = true;
  placed.below_table_m = -0.05;
  placed.closed.fingers_touching = 3;
  placed.closed_quality.epsilon = -0.04;
  ASSERT_EQ(plan_checks(inside, 0.002).passed, 2);
  ASSERT_EQ(plan_checks(placed, 0.002).passed, 5);
  EXPECT_TRUE(better_plan(placed, inside, 0.002));
  EXPECT_FALSE(better_plan(inside, placed, 0.002));
  // Each check holds only if the ones before it hold: a palm-clear plan with no triplet passes 0.
  HandPlan no_triplet = placed;
  no_triplet.search.cost.closure = 1e6;
  EXPECT_EQ(plan_checks(no_triplet, 0.002).passed, 0);
  EXPECT_FALSE(plan_checks(no_triplet, 0.002).palm_clear);
  // At the same check, more fingers touching, then the larger epsilon, then the smaller objective.
  HandPlan two = placed;
  two.closed.fingers_touching = 2;
  HandPlan one = two;
  one.closed.fingers_touching = 1;
  one.closed_quality.epsilon = 0.1;
  EXPECT_TRUE(better_plan(two, one, 0.002));
  HandPlan near = two, far = two;
  near.hand.objective_m = 0.01;
  far.hand.objective_m = 0.02;
  EXPECT_TRUE(better_plan(near, far, 0.002));
  EXPECT_FALSE(better_plan(far, near, 0.002));
}

// Session 9: on a force-closure triplet, when Eq. 7's best configuration cannot be placed (its
// palm inside the cloud, or the closed hand below the table), the next ones are closed and
// checked, in Eq. 7's order, before the next triplet. A 6 x 6 x 12 cm box standing on a table,
// all of it graspable: on some seeds the configuration kept is not Eq. 7's best.
TEST(PlanHand, TriesTheTripletsNextConfigurationsWhenTheBestFailsACheck) {
  const SupportPlane table{Vec3::UnitZ(), 0.0};
  int later = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    geometry::Random rng(seed);
    const auto s = geometry::sample_surface(geometry::make_box(Vec3(0.06, 0.06, 0.12), Vec3(0, 0, 0.06)), 1500, {}, rng);
    std::vector<Contact> graspable;
    for (std::size_t i = 0; i < s.size(); ++i) graspable.push_back({s.points[i], s.normals[i]});
    PlanHandOptions o;
    o.table = table;
    o.search.seed = seed;
    o = resolved(o);
    const HandPlan plan = plan_hand(graspable, s.points, o);
    const PlanRejections& r = plan.rejected;
    EXPECT_EQ(r.configurations,
              r.palm_inside + r.closed_below_table + r.fingers_not_touching + r.not_force_closure + (plan.success ? 1 : 0))
        << seed;
    PlanHandOptions first_only = o;
    first_only.every_configuration = false;
    const HandPlan old = plan_hand(graspable, s.points, first_only);
    EXPECT_EQ(old.configuration, 0);
    EXPECT_GE(plan_checks(plan, 0.002).passed, plan_checks(old, 0.002).passed) << seed;
    if (plan.configuration == 0) continue;
    ++later;
    // Eq. 7's best configuration of the same triplet, closed: it could not be placed.
    HandPlan best = plan;
    best.hand = configure_hand_starts(plan.contacts, s.points, o.hand).solved.front();
    best.closed = close_fingers(o.hand.hand, best.hand.pose, s.points, o.close);
    best.closed_quality = best.closed.contacts.empty() ? HullQuality{} : wrench_hull_quality(best.closed.contacts, o.friction);
    best.below_table_m = hand_below_table_m(o.hand.hand, best.closed.pose, table);
    EXPECT_FALSE(plan_checks(best, 0.002).closed_above_table) << seed;
    EXPECT_TRUE(better_plan(plan, best, 0.002)) << seed;
    if (best.hand.success == plan.hand.success) {
      EXPECT_LE(best.hand.objective_m, plan.hand.objective_m) << seed;  // Eq. 7's order
    }
  }
  EXPECT_GT(later, 0);
}

TEST(PlanHand, TooFewPointsIsAnInputError) {
  const Cylinder c = cylinder(1);
  EXPECT_THROW((void)plan_hand(std::span(c.graspable).first(2), c.cloud), InputError);
  EXPECT_THROW((void)plan_hand(c.graspable, {}), InputError);
}

// ---- the command line ---------------------------------------------------------------------

class PlanHandCli : public ::testing::Test {
 protected:
  TempDir dir{"prehend_plan_hand_"};
  std::string stl() {
    const std::string p = dir.path("cylinder.stl");
    if (!std::filesystem::exists(p)) io::write_stl_binary(geometry::make_cylinder(0.03, 0.15, 96), p);
    return p;
  }
  prehend::test::CommandResult run(std::vector<std::string> args) {
    args.insert(args.begin(), PREHEND_BIN);
    return run_command(args, dir.dir());
  }
  void expect_input_error(std::vector<std::string> args, const std::string& mentions) {
    const auto r = run(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(mentions), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
};

TEST_F(PlanHandCli, WritesAPlanAndRepeatsIt) {
  const std::string out = dir.path("plan.json"), again = dir.path("again.json");
  // The cylinder stands on its base along z (make_cylinder): --up z puts the table under it.
  auto r = run({"plan-hand", stl(), "--seed", "3", "--up", "z", "--json", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("success     yes"), std::string::npos) << r.out;
  const auto d = nlohmann::json::parse(slurp(out));
  EXPECT_TRUE(d["success"].get<bool>());
  // Session 9: the checks on the scan, each after the one before; a success passes all six.
  const auto& checks = d["checks"];
  EXPECT_EQ(checks["passed"].get<int>(), 6) << checks.dump();
  EXPECT_TRUE(checks["palm_clear"].get<bool>() && checks["closed_force_closure"].get<bool>());
  EXPECT_EQ(d["hand"]["rejected"]["configurations_checked"].get<int>(), d["configuration"].get<int>() + 1)
      << d["hand"]["rejected"].dump();  // one triplet, its solutions up to the one kept
  ASSERT_EQ(d["contacts"].size(), 3u);
  const auto& h = d["hand"];
  const auto& q = h["orientation_wxyz"];
  EXPECT_NEAR(std::hypot(q[0].get<double>(), q[1].get<double>(), q[2].get<double>()) *
                      std::hypot(q[0].get<double>(), q[1].get<double>(), q[2].get<double>()) +
                  q[3].get<double>() * q[3].get<double>(),
              1, 1e-9);
  EXPECT_GE(h["spread_rad"].get<double>(), 0);
  for (const auto& x : h["proximal_rad"]) EXPECT_LE(x.get<double>(), 140 * std::numbers::pi / 180 + 1e-12);
  // Each contact's reported fingertip error is the distance from its finger's tip in the chain.
  for (const auto& c : d["contacts"]) {
    const int finger = c["finger"].get<std::string>()[1] - '1';
    const auto& tip = h["finger_chains"][finger][4];
    double e2 = 0;
    for (int i = 0; i < 3; ++i) e2 += std::pow(tip[i].get<double>() - c["position"][i].get<double>(), 2);
    EXPECT_NEAR(std::sqrt(e2), c["fingertip_error_m"].get<double>(), 1e-9);
  }
  // The closed grasp: three fingers touching, its own epsilon on the real contacts.
  const auto& closed = d["closed"];
  EXPECT_TRUE(closed["success"].get<bool>());
  EXPECT_EQ(closed["fingers_touching"].get<int>(), 3);
  EXPECT_EQ(closed["fingers"].size(), 3u);
  EXPECT_GT(closed["epsilon"].get<double>(), 0);
  EXPECT_GE(closed["contacts"].size(), 3u);
  // The physics check ran on the mesh (MuJoCo: lift 10 cm, hold 2 s) and the cylinder is held.
  const auto& physics = d["physics"];
  EXPECT_TRUE(physics["ran"].get<bool>());
  EXPECT_TRUE(physics["held"].get<bool>()) << physics["problem"];
  EXPECT_GT(physics["object_rise_m"].get<double>(), 0.08);
  // Session 9's verdict in the JSON: at rest in the hand over the hold, off the table.
  EXPECT_LT(physics["hold_drift_m"].get<double>(), 0.02);
  EXPECT_GE(physics["turned_deg"].get<double>(), 0);
  EXPECT_EQ(physics["table_contacts_at_end"].get<int>(), 0);
  EXPECT_NE(r.out.find("physics     held"), std::string::npos) << r.out;
  EXPECT_TRUE(d["quality"]["force_closure"].get<bool>());
  EXPECT_GT(d["quality"]["epsilon"].get<double>(), 0);
  r = run({"plan-hand", stl(), "--seed", "3", "--up", "z", "--json", again});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto a = nlohmann::json::parse(slurp(again));
  auto b = d;
  a.erase("seconds");
  b.erase("seconds");
  a["physics"].erase("seconds");
  b["physics"].erase("seconds");
  EXPECT_EQ(a, b);
}

TEST_F(PlanHandCli, FrictionlessFindsNoClosure) {
  const auto r = run({"plan-hand", stl(), "--friction", "0", "--json", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto d = nlohmann::json::parse(r.out);
  EXPECT_FALSE(d["success"].get<bool>());
  EXPECT_FALSE(d["triplet"]["force_closure"].get<bool>());
}

TEST_F(PlanHandCli, PointCloudWithNormals) {
  // An ASCII PLY cloud with normals: 1500 samples of the cylinder.
  const Cylinder c = cylinder(4);
  const std::string p = dir.path("cloud.ply");
  std::ofstream f(p);
  f << "ply\nformat ascii 1.0\nelement vertex " << c.graspable.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\n"
       "property float nz\nend_header\n";
  for (const Contact& x : c.graspable)
    f << x.position_m.x() << " " << x.position_m.y() << " " << x.position_m.z() << " "
      << x.normal_out.x() << " " << x.normal_out.y() << " " << x.normal_out.z() << "\n";
  f.close();
  const auto r = run({"plan-hand", p, "--json", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto d = nlohmann::json::parse(r.out);
  EXPECT_EQ(d["kind"], "point_cloud");
  EXPECT_TRUE(d["success"].get<bool>());
  // No mesh, no physics: the stage says why.
  EXPECT_FALSE(d["physics"]["ran"].get<bool>());
  EXPECT_NE(d["physics"]["why"].get<std::string>().find("mesh"), std::string::npos);
}

TEST_F(PlanHandCli, MalformedInputsAreOneLineInputErrors) {
  expect_input_error({"plan-hand", dir.path("missing.stl")}, "missing.stl");
  const std::string junk = dir.path("junk.stl");
  std::ofstream(junk) << "solid x\n facet normal 0 0 1\n  outer loop\n vertex 1 2\n";
  expect_input_error({"plan-hand", junk}, "junk.stl");
  expect_input_error({"plan-hand", stl(), "--friction", "-1"}, "--friction");
  expect_input_error({"plan-hand", stl(), "--friction", "lots"}, "friction");
  expect_input_error({"plan-hand", stl(), "--tip-tolerance", "0"}, "--tip-tolerance");
  expect_input_error({"plan-hand", stl(), "--up", "sideways"}, "--up");
  // A cloud without normals.
  const std::string xyz = dir.path("bare.xyz");
  std::ofstream(xyz) << "0 0 0\n0.01 0 0\n0 0.01 0\n0 0 0.01\n";
  expect_input_error({"plan-hand", xyz}, "normals");
  // Labels: wrong count and a bad word.
  const std::string few = dir.path("few.labels"), bad = dir.path("bad.labels");
  std::ofstream(few) << "handle\nbody\n";
  expect_input_error({"plan-hand", stl(), "--labels", few}, "labels for");
  {
    std::ofstream b(bad);
    b << "handle\n";
    for (int i = 0; i < 96 * 4 - 2; ++i) b << "body\n";
    b << "grip\n";
  }
  expect_input_error({"plan-hand", stl(), "--labels", bad}, "'grip'");
}

TEST_F(PlanHandCli, LabelsRestrictTheContacts) {
  // Only the top cap (+z) counted as handle: every contact lies on z = 0.075 ... which cannot be
  // in force closure (one face), so the plan fails; all-handle labels succeed.
  const geometry::TriangleMesh mesh = geometry::make_cylinder(0.03, 0.15, 96);
  const std::string top = dir.path("top.labels"), all = dir.path("all.labels");
  std::ofstream t(top), a(all);
  for (std::size_t i = 0; i < mesh.num_triangles(); ++i) {
    const Vec3 n = geometry::triangle_normal(mesh, i);
    t << (n.z() > 0.9 ? "handle\n" : "body\n");
    a << "handle\n";
  }
  t.close();
  a.close();
  auto r = run({"plan-hand", stl(), "--labels", top, "--json", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto d = nlohmann::json::parse(r.out);
  EXPECT_FALSE(d["success"].get<bool>());
  for (const auto& c : d["contacts"]) EXPECT_NEAR(c["position"][2].get<double>(), 0.075, 1e-6);  // STL stores single precision
  r = run({"plan-hand", stl(), "--labels", all, "--json", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["success"].get<bool>());
}

TEST_F(PlanHandCli, HtmlReportEmbedsThePlan) {
  if (!std::filesystem::exists(std::string(PREHEND_SOURCE_DIR) + "/web/dist/views/plan_hand.js") &&
      std::getenv("PREHEND_WEB_DIR") == nullptr) {
    GTEST_FAIL() << "the plan_hand view is not built: run make web";
  }
  const std::string html = dir.path("plan.html");
  const auto r = run({"plan-hand", stl(), "--html", html});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string page = slurp(html);
  EXPECT_NE(page.find("prehend-data"), std::string::npos);
  EXPECT_NE(page.find("finger_chains"), std::string::npos);
  EXPECT_NE(page.find("CapsuleGeometry"), std::string::npos);  // the bundled three.js view
}

// The parallel-jaw gripper on the same cylinder (r = 3 cm: 6 cm across, inside the 8 cm
// stroke): an antipodal pair, the pads on it, nothing of the gripper inside the cloud.
TEST_F(PlanHandCli, ParallelJawGripperGraspsTheCylinder) {
  const auto r = run({"plan-hand", stl(), "--hand", "franka-hand", "--up", "z", "--json", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto d = nlohmann::json::parse(r.out);
  EXPECT_EQ(d["hand_kind"], "parallel_jaw");
  EXPECT_EQ(d["hand_name"], "franka-hand");
  EXPECT_TRUE(d["success"].get<bool>());
  ASSERT_EQ(d["contacts"].size(), 2u);
  EXPECT_LT(d["pair"]["antipodal_angle_rad"].get<double>(), std::atan(0.6));
  EXPECT_LE(d["pair"]["width_m"].get<double>(), 0.08);
  EXPECT_EQ(d["gripper"]["penetrating_points"].get<int>(), 0);
  EXPECT_EQ(d["gripper"]["boxes"].size(), 5u);
  EXPECT_TRUE(d["physics"]["ran"].get<bool>());
  EXPECT_TRUE(d["physics"].contains("held"));
  const auto plain = run({"plan-hand", stl(), "--hand", "franka-hand"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_NE(plain.out.find("(parallel jaw)"), std::string::npos) << plain.out;
}

// A box too wide for the stroke (12 cm across every face pair but the 3 cm one is fine): a cube
// of 12 cm has no antipodal pair the 8 cm stroke spans, which the plan says.
TEST_F(PlanHandCli, GripperTooSmallForTheObjectSaysSo) {
  const std::string cube = dir.path("cube.stl");
  io::write_stl_binary(geometry::make_box(Vec3(0.12, 0.12, 0.12)), cube);
  const auto r = run({"plan-hand", cube, "--hand", "franka-hand", "--json", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto d = nlohmann::json::parse(r.out);
  EXPECT_FALSE(d["success"].get<bool>());
  EXPECT_FALSE(d["pair"]["found"].get<bool>());
}

// Session 8: a gripper plan whose every pose goes through the table draws no gripper in its
// picture (it drew the default pose, the open gripper floating at the origin: the real part
// CrankArm's picture in docs/barrett-hand-real). A 12 x 12 x 1.5 cm plate lying on the table (z
// up): its only antipodal pairs within the stroke join its top and bottom, so every pose puts a
// pad under the table. The picture is the plate alone, byte for byte the picture of the same plate
// with friction 0, where no pair is antipodal and nothing is placed.
TEST_F(PlanHandCli, APictureOfAPlanRefusedByTheTableDrawsNoGripper) {
  const std::string plate = dir.path("plate.stl");
  io::write_stl_binary(geometry::make_box(Vec3(0.12, 0.12, 0.015), Vec3(0, 0, 0.0075)), plate);
  const std::string refused = dir.path("refused.png"), none = dir.path("none.png");
  auto r = run({"plan-hand", plate, "--hand", "franka-hand", "--up", "z", "--physics", "false", "--png", refused, "--json", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto d = nlohmann::json::parse(r.out);
  EXPECT_TRUE(d["pair"]["found"].get<bool>());
  EXPECT_EQ(d["gripper"]["poses_tried"].get<int>(), 0);
  EXPECT_NE(d["why_not"].get<std::string>().find("goes through the table"), std::string::npos) << d["why_not"];
  r = run({"plan-hand", plate, "--hand", "franka-hand", "--up", "z", "--physics", "false", "--friction", "0", "--png", none, "--json", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out)["pair"]["found"].get<bool>());
  EXPECT_EQ(prehend::test::slurp(refused), prehend::test::slurp(none));
}

// The command line's side of a hand that cannot close on anything: exit 0, "success no" with the
// reason on the same line, the JSON's why_not, and the physics stage not run for that reason.
TEST_F(PlanHandCli, HandThatCannotCloseOnAnythingSaysSo) {
  const std::string cube = dir.path("big-cube.stl");
  io::write_stl_binary(geometry::make_box(Vec3(0.4, 0.4, 0.4)), cube);
  const std::string json = dir.path("big.json");
  // 20,000 surface samples, not the default 1,500 (about 2.5 cm apart on this cube): with Eq. 7's
  // solutions tried until one can be placed (session 9) a finger passed between the sparse points, "touching" with
  // 3 fingers, and MuJoCo started the closed hand 5.8 cm inside the cube (PlanHand.
  // HandThatCannotCloseOnAnythingSaysWhy says more).
  auto r = run({"plan-hand", cube, "--samples", "20000", "--json", json});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto d = nlohmann::json::parse(slurp(json));
  EXPECT_FALSE(d["success"].get<bool>());
  // Either the PSO finds no triplet, or a thin one across the cube on which the fingers close on
  // air (measured on a 40 cm cube from an STL file: 0 of 3 touch).
  const std::string why = d["why_not"].get<std::string>();
  if (d["triplet"]["force_closure"].get<bool>() && d["triplet"]["area_ok"].get<bool>()) {
    const int touching = d["closed"]["fingers_touching"].get<int>();
    EXPECT_LT(touching, 3);
    EXPECT_EQ(why, "only " + std::to_string(touching) + " of 3 fingers touch the object when closed");
  } else {
    EXPECT_EQ(why, "no force-closure triplet with the hand's fingertip area among the graspable points");
  }
  EXPECT_NE(r.out.find("success     no: " + why + "\n"), std::string::npos) << r.out;
  // The physics check runs on a placeable hand (palm clear, above the table) and drops nothing:
  // the cube stays on the table.
  if (d["physics"]["ran"].get<bool>()) {
    EXPECT_FALSE(d["physics"]["held"].get<bool>());
  }
  const std::string jaw_json = dir.path("big-jaw.json");
  r = run({"plan-hand", cube, "--hand", "franka-hand", "--json", jaw_json});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("success     no: no antipodal pair within the gripper's stroke among the graspable points\n"),
            std::string::npos)
      << r.out;
  // No pair, no contacts: the JSON once carried the plan's uninitialised contact positions here.
  const auto jaw = nlohmann::json::parse(slurp(jaw_json));
  EXPECT_FALSE(jaw["pair"]["found"].get<bool>());
  EXPECT_TRUE(jaw["contacts"].is_array() && jaw["contacts"].empty()) << jaw["contacts"].dump();
}

TEST_F(PlanHandCli, BadHandsAreOneLineInputErrors) {
  expect_input_error({"plan-hand", stl(), "--hand", "bh9-999"}, "unknown hand 'bh9-999'");
  std::string urdf = slurp(hands_directory() + "/bh8-280.urdf");
  const auto at = urdf.find("<joint name=\"f3_proximal\"");
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, 26, "<joint name=\"f3_knuckle_x\"");
  const std::string bad = dir.path("bad-hand.urdf");
  std::ofstream(bad) << urdf;
  expect_input_error({"plan-hand", stl(), "--hand", bad}, "joint 'f3_proximal' missing");
  expect_input_error({"plan-hand", stl(), "--hand", "franka-hand", "--html", dir.path("x.html")},
                     "--html");
}

// Issue 16: --png draws the object with the planned hand (both hands), a PNG file; a point cloud
// has no mesh to draw: exit 2 and one line.
TEST_F(PlanHandCli, PngDrawsTheObjectAndTheHand) {
  for (const std::string hand : {"bh8-280", "franka-hand"}) {
    const std::string png = dir.path(hand + ".png");
    const auto r = run({"plan-hand", stl(), "--hand", hand, "--up", "z", "--physics", "false", "--png", png});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string bytes = slurp(png);
    ASSERT_GT(bytes.size(), 1000u) << hand;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << hand;
  }
  const std::string xyz = dir.path("cloud.ply");  // 200 points with normals on a 3 cm sphere
  std::ofstream f(xyz);
  f << "ply\nformat ascii 1.0\nelement vertex 200\nproperty float x\nproperty float y\nproperty float z\n"
       "property float nx\nproperty float ny\nproperty float nz\nend_header\n";
  for (int i = 0; i < 200; ++i) {
    const double z = -1 + (2 * i + 1) / 200.0, phi = 2.39996 * i, rho = std::sqrt(1 - z * z);
    const Vec3 n(rho * std::cos(phi), rho * std::sin(phi), z);
    f << 0.03 * n.x() << " " << 0.03 * n.y() << " " << 0.03 * n.z() << " " << n.x() << " " << n.y() << " " << n.z() << "\n";
  }
  f.close();
  expect_input_error({"plan-hand", xyz, "--png", dir.path("c.png")}, "--png");
}

// ---- seed 001's whole pipeline: --recognizer ------------------------------------------------

// A recogniser trained on the synthetic catalogue's first 13 objects (seed 1), made once for
// the suite (about 40 s on the shared machine).
class PlanHandRecognizerCli : public ::testing::Test {
 protected:
  // Made in the first test's SetUp (a failure there fails the test); the OCC solids take a while
  // on the shared machine, so the two commands get 10 minutes each.
  void SetUp() override {
    if (dir_) return;
    dir_ = new TempDir("prehend_plan_hand_rec_");
    const auto a = run_command({PREHEND_BIN, "synth", "objects", "--out", dir_->path("cat"), "--count", "13",
                                "--seed", "1"},
                               dir_->dir(), 600);
    ASSERT_EQ(a.exit_code, 0) << a.err;
    const auto b = run_command({PREHEND_BIN, "train-recognizer", "--objects", dir_->path("cat"), "--out",
                                dir_->path("rec.json"), "--interest-points", "300", "--points", "2000",
                                "--seed", "1"},
                               dir_->dir(), 600);
    ASSERT_EQ(b.exit_code, 0) << b.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static inline TempDir* dir_ = nullptr;
  prehend::test::CommandResult run(std::vector<std::string> args) {
    args.insert(args.begin(), PREHEND_BIN);
    return run_command(args, dir_->dir());
  }
  std::string object(const std::string& name) { return dir_->path("cat/" + name + ".stl"); }
  std::string rec() { return dir_->path("rec.json"); }
};

// The hammer: seen by the virtual depth camera (a partial, noisy cloud, normals estimated),
// categorised and segmented, then planned: every stage reports its result and time. (The closed
// grasp on this partial cloud is not in force closure, measured; the physics stage says so.)
TEST_F(PlanHandRecognizerCli, ReportsEveryStage) {
  const auto r = run({"plan-hand", object("hammer_008"), "--recognizer", rec(), "--json", "-"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto d = nlohmann::json::parse(r.out);
  ASSERT_EQ(d["stages"].size(), 5u);
  const char* names[] = {"scan", "recognize", "complete", "plan", "physics"};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(d["stages"][i]["stage"], names[i]);
    EXPECT_GE(d["stages"][i]["seconds"].get<double>(), 0);
  }
  const auto& scan = d["stages"][0];
  EXPECT_GT(scan["points"].get<int>(), 500);
  EXPECT_NE(scan["normals"].get<std::string>().find("estimated"), std::string::npos);
  const auto& recog = d["stages"][1];
  EXPECT_EQ(recog["category"], "hammer");
  // The completion (a heuristic, named as one) mirrors the visible graspable points behind them
  // and adds the images to the graspable points and the cloud.
  const auto& complete = d["stages"][2];
  EXPECT_EQ(complete["method"], "mirror");
  EXPECT_FALSE(complete["heuristic"].get<std::string>().empty());
  const std::size_t mirrored = complete["mirrored_points"].get<std::size_t>();
  EXPECT_GT(mirrored, 0u);
  EXPECT_EQ(recog["graspable_points"].get<std::size_t>() + mirrored, d["graspable_points"].get<std::size_t>());
  // Issue 16 (session 9): and the occlusion shadow (a heuristic too) adds its samples to the cloud.
  const auto& shadow = complete["shadow"];
  EXPECT_FALSE(shadow["heuristic"].get<std::string>().empty());
  EXPECT_EQ(shadow["depth_m"].get<double>(), 0.04);
  EXPECT_GT(shadow["points"].get<std::size_t>(), 0u);
  EXPECT_GT(shadow["casting_points"].get<std::size_t>(), 0u);
  EXPECT_LT(shadow["casting_points"].get<std::size_t>(), scan["points"].get<std::size_t>());  // not the handle's
  EXPECT_EQ(d["cloud_points"].get<std::size_t>(),
            scan["points"].get<std::size_t>() + mirrored + shadow["points"].get<std::size_t>());
  EXPECT_EQ(d["stages"][3]["ok"].get<bool>(), d["success"].get<bool>());
  EXPECT_LE(d["stages"][3]["seconds"].get<double>(), d["seconds"].get<double>());
  if (!d["success"].get<bool>()) {
    EXPECT_EQ(d["stages"][3]["why"], d["why_not"]);
  }
  if (!d["physics"]["ran"].get<bool>()) {
    EXPECT_FALSE(d["stages"][4]["why"].get<std::string>().empty());
  }
  // --complete none plans on the visible points alone.
  const auto n = run({"plan-hand", object("hammer_008"), "--recognizer", rec(), "--complete", "none", "--json", "-"});
  ASSERT_EQ(n.exit_code, 0) << n.err;
  const auto e = nlohmann::json::parse(n.out);
  EXPECT_EQ(e["stages"][2]["method"], "none");
  EXPECT_EQ(e["graspable_points"], e["stages"][1]["graspable_points"]);
}

TEST_F(PlanHandRecognizerCli, BadInputsAreOneLineInputErrors) {
  auto expect_error = [&](std::vector<std::string> args, const std::string& mentions) {
    const auto r = run(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(mentions), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  };
  // The mug seen from the default view: the SVM finds no graspable interest point (measured).
  expect_error({"plan-hand", object("mug_006"), "--recognizer", rec()}, "no graspable component");
  // A recogniser file whose descriptor is not the one this build computes.
  std::string text = slurp(rec());
  const auto at = text.find("seed001-modified-shot-v1");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 24, "pcl-shot-352-v1");
  const std::string other = dir_->path("other-descriptor.json");
  std::ofstream(other) << text;
  expect_error({"plan-hand", object("hammer_008"), "--recognizer", other}, "descriptor");
  expect_error({"plan-hand", object("hammer_008"), "--recognizer", rec(), "--labels", object("hammer_008")},
               "--labels");
  expect_error({"plan-hand", object("hammer_008"), "--recognizer", rec(), "--view", "0", "0", "0"}, "--view");
}

}  // namespace
}  // namespace prehend::robot
