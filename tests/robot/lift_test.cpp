// The MuJoCo lift check (include/prehend/simulation/lift.h): grasps that must hold, one that must
// not, and the same result for the same seed.
#include "prehend/simulation/lift.h"

#include "prehend/error.h"
#include "prehend/geometry/primitives.h"
#include "prehend/geometry/random.h"
#include "prehend/geometry/sampling.h"
#include "prehend/robot/close_hand.h"
#include "prehend/robot/hand_model.h"
#include "prehend/io/read_model.h"
#include "prehend/io/write_mesh.h"
#include "prehend/synth/catalogue.h"
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <numbers>
#include <string>

namespace prehend::simulation {
namespace {

using geometry::Vec3;
constexpr double kPi = std::numbers::pi;

// A box standing on the table (z up): 5 x 5 x 10 cm, its base at z = 0.
geometry::TriangleMesh box(const Vec3& size) {
  return geometry::make_box(size, Vec3(0, 0, size.z() / 2));
}

// Approach from above (hand +z = world -z), closing axis (hand y) along world x.
Eigen::Quaterniond from_above() {
  Eigen::Matrix3d r;
  r.col(0) = Vec3::UnitY();
  r.col(1) = Vec3::UnitX();
  r.col(2) = -Vec3::UnitZ();
  return Eigen::Quaterniond(r);
}

// From above (closing along world x), the pads' centres at `pads_m`, each pad `half_opening_m`
// from the closing axis.
robot::JawPose pinch_from_above(const robot::ParallelJawModel& jaw, const Vec3& pads_m, double half_opening_m) {
  robot::JawPose pose;
  pose.orientation = from_above();
  pose.wrist_position_m = pads_m + Vec3(0, 0, jaw.pad_centre_m);
  pose.half_opening_m = half_opening_m;
  return pose;
}

TEST(Lift, ParallelJawPinchOnABoxHolds) {
  const robot::ParallelJawModel jaw = robot::load_hand("franka-hand").jaw;
  robot::JawPose pose = pinch_from_above(jaw, Vec3(0, 0, 0.07), 0.025 + 0.005);  // pads 7 cm up the box's sides
  const LiftResult r = lift_parallel_jaw(box(Vec3(0.05, 0.05, 0.1)), jaw, pose);
  EXPECT_TRUE(r.held) << r.problem;
  EXPECT_NEAR(r.object_rise_m, 0.10, 0.02);
  EXPECT_LT(r.offset_change_m, 0.02);
  EXPECT_GT(r.contacts_at_end, 0);
  EXPECT_NEAR(r.simulated_s, 3.5, 0.01);
}

// From the side (hand +z = world +y), closing along world x, the pads 25 cm up, their midpoint
// `off_axis` along x from the standing 3 x 3 x 30 cm bar's axis, open 4 cm.
robot::JawPose side_pinch_25cm_up(const robot::ParallelJawModel& jaw, double off_axis) {
  Eigen::Matrix3d r;
  r.col(0) = Vec3::UnitZ();
  r.col(1) = Vec3::UnitX();
  r.col(2) = Vec3::UnitY();
  robot::JawPose pose;
  pose.orientation = Eigen::Quaterniond(r);
  pose.wrist_position_m = Vec3(off_axis, -jaw.pad_centre_m, 0.25);
  pose.half_opening_m = 0.04;
  return pose;
}

// Session 8, traced on the end-to-end study (hammer_008, standing on its handle's end, the
// gripper from the side in 4 of 5 views: the hammer was knocked over, "stayed down (rose 1.77
// cm)"): the pads were driven straight to closed and reached 3-4 m/s, so the first pad to touch
// struck the handle. They now close at the hand file's finger speed (franka_description's 0.2 m/s)
// and press with its force. A 3 x 3 x 30 cm bar standing on the table, pinched 25 cm up from the
// side with the pads' midpoint 1 cm off the bar's axis (as a one-view estimate of its back can
// leave it), the pads open 4 cm: it is lifted; with the speed limit lifted (100 m/s) it is knocked
// over. (5 mm off at 20 cm up, both were held: the fast pads do not always knock it over.)
TEST(Lift, GripperClosingAtItsRatedSpeedDoesNotKnockAStandingBarOver) {
  robot::ParallelJawModel jaw = robot::load_hand("franka-hand").jaw;
  EXPECT_NEAR(jaw.finger_velocity_mps, 0.2, 1e-12);
  const robot::JawPose pose = side_pinch_25cm_up(jaw, 0.010);
  const geometry::TriangleMesh bar = box(Vec3(0.03, 0.03, 0.30));
  const LiftResult held = lift_parallel_jaw(bar, jaw, pose);
  EXPECT_TRUE(held.held) << held.problem;
  jaw.finger_velocity_mps = 100;
  const LiftResult struck = lift_parallel_jaw(bar, jaw, pose);
  EXPECT_FALSE(struck.held);
  EXPECT_LT(struck.object_rise_m, 0.05) << struck.problem;
}

// Session 9, traced on the study: the gripper's one drive on the left finger, its target at
// closed, pressed min(kp x half-opening, 20 N) / 2 per pad: 2.5 N on a 5 mm part, at most 10 N.
// Each finger joint now has its own drive at the hand file's effort, past closed: each pad
// presses 20 N whatever the width. A 1 kg plate 6 mm thick, pinched 7 cm up: 2 x 0.6 x 20 N =
// 24 N of friction holds its 9.8 N (the old drive's 2 x 0.6 x 3 N = 3.6 N let it fall).
TEST(Lift, GripperPressesAThinPartWithItsFullEffort) {
  const robot::ParallelJawModel jaw = robot::load_hand("franka-hand").jaw;
  robot::JawPose pose = pinch_from_above(jaw, Vec3(0, 0, 0.07), 0.003 + 0.005);
  LiftOptions o;
  o.object_mass_kg = 1.0;
  const LiftResult r = lift_parallel_jaw(box(Vec3(0.006, 0.05, 0.1)), jaw, pose, o);
  EXPECT_TRUE(r.held) << r.problem;
  EXPECT_GT(r.object_rise_m, 0.08);
}

// Session 10 (traced: the end-to-end study's pliers_018, view 3, the Franka Hand): the synthetic
// catalogue's pliers (seed 2, object 18, y up) lying flat, pinched with the pose plan-hand planned
// on that view's cloud. Each pad is a stack of 5 boxes 4 mm tall in the simulator: with one 20 mm
// box, MuJoCo 2.2's MPR takes the contact normal along the line between the centres of the
// pliers' convex piece and of the pad, which for a pad pinching a thin part near its tip points
// steeply down (traced on wrench_009: 26 N pressing the part into the table); the pads then slid
// over the pliers as the hand rose ("the object stayed down"), and held them with the stack.
TEST(Lift, GripperPinchesFlatPliersLyingOnTheTable) {
  synth::CatalogueOptions catalogue;
  catalogue.count = 19;
  catalogue.seed = 2;
  const synth::SynthObject object = synth::build_object(synth::draw_catalogue(catalogue)[18]);
  ASSERT_EQ(object.spec.name, "pliers_018");
  // Through the STL file and its reader, as the study's plan-hand read it (float vertices, welded):
  // the simulation is sensitive to the mesh's last bits.
  const test::TempDir dir("prehend_lift_");
  const std::string stl = dir.path("pliers_018.stl");
  io::write_stl_binary(object.mesh, stl);
  const geometry::TriangleMesh pliers = io::read_model(stl).mesh;
  const robot::ParallelJawModel jaw = robot::load_hand("franka-hand").jaw;
  robot::JawPose pose;  // as plan-hand planned it (docs/barrett-hand.md, "Session 10")
  pose.orientation = Eigen::Quaterniond(0.453654, -0.076236, -0.539394, 0.705295).normalized();
  pose.wrist_position_m = Vec3(0.074582, 0.085611, -0.024998);
  pose.half_opening_m = 0.021306;
  LiftOptions o;
  o.up = Vec3::UnitY();
  const LiftResult lift = lift_parallel_jaw(pliers, jaw, pose, o);
  EXPECT_TRUE(lift.held) << lift.problem;
  EXPECT_GT(lift.object_rise_m, 0.08);
}

// The verdict is taken at the object's centre of mass, not at its frame's origin (session 9:
// the catalogue's origins lie at the objects' bases; a hammer that turned 13 deg in the pads had
// moved its origin 5.7 cm, its centre of mass 1.6 cm). A 3 x 3 x 30 cm bar standing on the table
// (its frame's origin at its base), pinched from the side 25 cm up with the pads' midpoint 2.5 cm
// off its axis: the first pad tilts it, and lifted it swings a few degrees in the pads to hang
// under them. Its centre of mass moved about 1 cm in the hand; its base, 25 cm below the pads,
// more than the 2 cm tolerance (the old measure, on main: "slipped 2.8 cm").
TEST(Lift, AStandingBarThatSwingsAFewDegreesInThePadsIsHeld) {
  const robot::ParallelJawModel jaw = robot::load_hand("franka-hand").jaw;
  const LiftResult lift = lift_parallel_jaw(box(Vec3(0.03, 0.03, 0.30)), jaw, side_pinch_25cm_up(jaw, 0.025));
  EXPECT_TRUE(lift.held) << lift.problem;
  EXPECT_LT(lift.offset_change_m, 0.015);
  EXPECT_GT(lift.turned_deg * kPi / 180 * 0.25, 0.02) << "the base's arc: turned " << lift.turned_deg << " deg";
}

// The gripper from above a 3 x 3 cm bar of `length` lying on the table along x, its pads across
// the bar `from_centre` along it from the bar's centre (its centre of mass), 5 mm clear of it.
LiftResult pinch_lying_bar(double length, double from_centre, const LiftOptions& o = {}) {
  const robot::ParallelJawModel jaw = robot::load_hand("franka-hand").jaw;
  Eigen::Matrix3d r;
  r.col(0) = -Vec3::UnitX();
  r.col(1) = Vec3::UnitY();  // closing across the bar
  r.col(2) = -Vec3::UnitZ();
  robot::JawPose pose;
  pose.orientation = Eigen::Quaterniond(r);
  pose.wrist_position_m = Vec3(from_centre, 0, 0.015 + jaw.pad_centre_m);
  pose.half_opening_m = 0.015 + 0.005;
  return lift_parallel_jaw(geometry::make_box(Vec3(length, 0.03, 0.03), Vec3(0, 0, 0.015)), jaw, pose, o);
}

// A 1 kg bar, 3 x 3 x 60 cm, lying on the table, pinched from above 4 cm from its centre: the
// gravity torque (9.8 N x 4 cm) exceeds the pads' torsional friction, so the bar pivots in the
// pads until its far end rests on the table. Its centre of mass rose and barely moved in the
// hand, but the table still bears it: not held.
TEST(Lift, ABarThatPivotsInThePadsOntoTheTableIsNotHeld) {
  LiftOptions o;
  o.object_mass_kg = 1.0;
  const LiftResult lift = pinch_lying_bar(0.60, 0.04, o);
  EXPECT_FALSE(lift.held);
  EXPECT_GT(lift.table_contacts_at_end, 0) << lift.problem;
  EXPECT_GT(lift.turned_deg, 5.0) << lift.problem;
  EXPECT_GT(lift.object_rise_m, 0.08);  // risen as far as a held object
  EXPECT_LT(lift.offset_change_m, 0.02) << "the turn about a point 4 cm from the centre of mass";
  EXPECT_NE(lift.problem.find("table"), std::string::npos) << lift.problem;
}

// Session 9: MuJoCo's soft contacts let a grip creep under a load far inside the friction cone.
// A 3 x 3 x 30 cm bar lying on the table, pinched from above 2 cm from its centre of mass: the
// gravity torque (0.3 kg x g x 2 cm = 0.06 N m) is a third of the pads' torsional friction
// alone (2 x 0.005 m x 20 N), so Coulomb friction holds it still. At sessions 5-8's impratio 5 it
// turned 4.8 deg in the pads.
TEST(Lift, AGripWellInsideItsFrictionConeDoesNotCreep) {
  const LiftResult lift = pinch_lying_bar(0.30, 0.02);
  EXPECT_TRUE(lift.held) << lift.problem;
  EXPECT_LT(lift.turned_deg, 0.5);
  EXPECT_LT(lift.offset_change_m, 0.001);
}

// The same pinch lowered 8 cm: the pads' centres would be 1 cm under the table. The table stops
// the hand (it collides with the hand, not only with the object), so the box stays down.
TEST(Lift, GripperCannotReachThroughTheTable) {
  const robot::ParallelJawModel jaw = robot::load_hand("franka-hand").jaw;
  robot::JawPose pose = pinch_from_above(jaw, Vec3(0, 0, -0.01), 0.03);
  const LiftResult r = lift_parallel_jaw(box(Vec3(0.05, 0.05, 0.1)), jaw, pose);
  EXPECT_FALSE(r.held);
  EXPECT_LT(r.object_rise_m, 0.05) << r.problem;
}

// A pad placed inside the box: the lift reports the overlap at the start (the planned pose is
// inside the object's collision shape).
TEST(Lift, ReportsAPoseThatStartsInsideTheObject) {
  const robot::ParallelJawModel jaw = robot::load_hand("franka-hand").jaw;
  robot::JawPose pose = pinch_from_above(jaw, Vec3(0, 0, 0.07), 0.015);  // the pads' faces 1 cm inside the 5 cm box
  const LiftResult inside = lift_parallel_jaw(box(Vec3(0.05, 0.05, 0.1)), jaw, pose);
  EXPECT_GT(inside.start_penetration_m, 0.005);
  // Session 9: no verdict from a start inside the object (it was "held": MuJoCo pushed the pads
  // out and they squeezed the box).
  EXPECT_FALSE(inside.held);
  EXPECT_NE(inside.problem.find("inside the object"), std::string::npos) << inside.problem;
  pose.half_opening_m = 0.03;
  EXPECT_LT(lift_parallel_jaw(box(Vec3(0.05, 0.05, 0.1)), jaw, pose).start_penetration_m, 1e-3);
}

TEST(Lift, SameSeedSameResult) {
  const robot::ParallelJawModel jaw = robot::load_hand("franka-hand").jaw;
  robot::JawPose pose = pinch_from_above(jaw, Vec3(0.004, -0.003, 0.07), 0.03);
  LiftOptions o;
  o.seed = 7;
  const auto mesh = box(Vec3(0.05, 0.05, 0.1));
  const LiftResult a = lift_parallel_jaw(mesh, jaw, pose, o);
  const LiftResult b = lift_parallel_jaw(mesh, jaw, pose, o);
  EXPECT_EQ(a.held, b.held);
  EXPECT_EQ(a.object_rise_m, b.object_rise_m);
  EXPECT_EQ(a.offset_change_m, b.offset_change_m);
  EXPECT_EQ(a.contacts_at_end, b.contacts_at_end);
}

// The BarrettHand from above a 6 x 6 x 12 cm box: its fingers closed until contact by
// robot::close_fingers on a sampled cloud, then the lift.
robot::HandPose closed_on(const robot::BarrettHandModel& hand, const geometry::TriangleMesh& mesh,
                          const Vec3& wrist, double spread_rad, const Eigen::Quaterniond& q) {
  geometry::Random rng(3);
  const auto s = geometry::sample_surface(mesh, 4000, {}, rng);
  robot::HandPose pose;
  pose.wrist_position_m = wrist;
  pose.orientation = q;
  pose.joints.spread_rad = spread_rad;
  return robot::close_fingers(hand, pose, s.points).pose;
}

// Hand frame with +y along world y (F3 on the +y side), +z down.
Eigen::Quaterniond from_above_y() {
  Eigen::Matrix3d r;
  r.col(0) = -Vec3::UnitX();
  r.col(1) = Vec3::UnitY();
  r.col(2) = -Vec3::UnitZ();
  return Eigen::Quaterniond(r);
}

TEST(Lift, BarrettHandWrapsABoxAndHolds) {
  const robot::BarrettHandModel hand = robot::load_hand("bh8-280").barrett;
  const auto mesh = box(Vec3(0.06, 0.06, 0.12));
  // Palm 1 cm above the top, F3 against the +y face, F1 and F2 against the -y face.
  const Vec3 wrist(0, 0, 0.12 + 0.01 + hand.palm_surface_m);
  const robot::HandPose pose = closed_on(hand, mesh, wrist, 0.0, from_above_y());
  const LiftResult r = lift_barrett(mesh, hand, pose);
  EXPECT_TRUE(r.held) << r.problem;
  EXPECT_GT(r.object_rise_m, 0.08);
}

// Spread 180 deg puts all three fingers on the +y side: they only push the box's +y face, so
// nothing opposes them and the lift leaves the box behind.
TEST(Lift, AllContactsOnOneSideFalls) {
  const robot::BarrettHandModel hand = robot::load_hand("bh8-280").barrett;
  const auto mesh = box(Vec3(0.06, 0.06, 0.12));
  const Vec3 wrist(0, 0.03 + 0.02 - hand.a1_m, 0.12 + 0.01 + hand.palm_surface_m);
  const robot::HandPose pose = closed_on(hand, mesh, wrist, kPi, from_above_y());
  const LiftResult r = lift_barrett(mesh, hand, pose);
  EXPECT_FALSE(r.held);
  EXPECT_LT(r.object_rise_m, 0.05);
  EXPECT_FALSE(r.problem.empty());
}

// Issue 16: MuJoCo 2.2's contact buffer defaulted to 100 contacts and the lift of a mesh of many
// convex pieces overflowed it (contacts dropped, the verdict computed without them). A finely cut
// box in 128 pieces, many of them on the table and under the fingers, needs more than 100 at once;
// the buffer sized from the pieces and the hand's geoms holds them all.
TEST(Lift, ManyConvexPiecesDoNotFillTheContactBuffer) {
  const robot::BarrettHandModel hand = robot::load_hand("bh8-280").barrett;
  const auto mesh = geometry::make_subdivided_box(Vec3(0.06, 0.06, 0.12), 24, Vec3(0, 0, 0.06));
  const Vec3 wrist(0, 0, 0.12 + 0.01 + hand.palm_surface_m);
  const robot::HandPose pose = closed_on(hand, mesh, wrist, 0.0, from_above_y());
  LiftOptions o;
  o.convex_pieces = 128;
  const LiftResult r = lift_barrett(mesh, hand, pose, o);
  EXPECT_GT(r.peak_contacts, 100);  // more than MuJoCo's default buffer
  EXPECT_LE(r.peak_contacts, r.contact_buffer);
  EXPECT_EQ(r.contacts_dropped, 0);
  EXPECT_TRUE(r.held) << r.problem;
}

TEST(Lift, EmptyMeshIsAnInputError) {
  EXPECT_THROW((void)lift_parallel_jaw({}, robot::ParallelJawModel{}, robot::JawPose{}), InputError);
}

}  // namespace
}  // namespace prehend::simulation
