// The physics check of a robot grasp (issue 16, docs/barrett-hand.md "Physics check"): the
// object from its mesh and the hand from its hand file in MuJoCo (src/simulation/mujoco_lift.cpp;
// callers never see mjModel), the fingers closing with their torque (or force) limits, then the
// hand lifting the object 10 cm against gravity and holding it for 2 s. Held = the object is
// still in the hand at the end: its centre of mass rose with the hand, it touches the hand and
// not the table, and it did not move in the hand during the hold (mujoco_lift.cpp, verdict()).
//
// Frame: the object's frame (metres) is MuJoCo's world frame; gravity along -up. The object rests
// on a table under its lowest point, which the hand collides with too; the hand rides on three
// servo-driven slides (the arm) that carry the lift.
#pragma once

#include "prehend/geometry/mesh.h"
#include "prehend/robot/barrett_hand.h"
#include "prehend/robot/hand_model.h"
#include "prehend/robot/parallel_jaw.h"

#include <cstdint>
#include <string>

namespace prehend::simulation {

struct LiftOptions {
  double timestep_s = 0.002;
  double close_s = 0.5;        // fingers close under their limits, the hand still
  double lift_m = 0.10;        // then the hand rises this far ...
  double lift_s = 1.0;         // ... in this time (constant speed) ...
  double hold_s = 2.0;         // ... and holds still this long
  double object_mass_kg = 0.3;
  double friction = 0.6;       // sliding friction, hand on object (seed 001's mu)
  double gravity_mps2 = 9.80665;
  geometry::Vec3 up = geometry::Vec3::UnitZ();  // the object frame's up (gravity along -up)
  double held_tolerance_m = 0.02;  // held: risen lift - this, and moved less than this in the
                                   // hand during the hold
  // A start deeper inside the object's collision shape gets no verdict: the planners' 2 mm
  // penetration tolerance (hand_configuration.h, parallel_jaw.h) plus the 4 mm by which a
  // collision piece may stand proud of the surface (its flatness bound, mujoco_lift.cpp).
  double start_overlap_limit_m = 0.006;
  // The object's collision shape: 1 = MuJoCo's mesh geom, which collides as the convex hull of
  // the whole mesh (fills handles and cavities); k > 1 = k convex pieces, each the hull of one
  // cluster of the surface (k-means of the triangles' centroids) thickened 3 mm inwards.
  int convex_pieces = 12;
  std::uint64_t seed = 1;      // the k-means start (the simulation itself is deterministic)
  double open_rad = 0.05;      // BarrettHand: start each proximal joint this far open
};

struct LiftResult {
  bool held = false;
  // Measured at the object's centre of mass (session 9; before, at its frame's origin).
  double object_rise_m = 0;     // along up, from the start to the end of the hold
  double offset_change_m = 0;   // the centre of mass in the hand frame: end of hold vs end of
                                // closing (the slip over lift and hold)
  double hold_drift_m = 0;      // the same over the hold alone (still slipping at the end?)
  double turned_deg = 0;        // the object's turn in the hand, end of closing to end of hold
  int contacts_at_end = 0;      // hand-object contacts at the end
  int table_contacts_at_end = 0;  // object-table contacts at the end (the table still bears it)
  double start_penetration_m = 0;  // the deepest hand-object overlap at the start (the planned
                                   // pose inside the object's collision shape; MuJoCo pushes out)
  double simulated_s = 0;
  int peak_contacts = 0;        // the most contacts MuJoCo held at once during the run
  int contact_buffer = 0;       // its contact buffer (nconmax), sized from the pieces and hand geoms
  int contacts_dropped = 0;     // contact or constraint buffer overflows (warnings); > 0: no verdict
  std::string problem;          // why not held ("stayed on the table", "slipped 3.1 cm", ...)
};

/// The BarrettHand at `grasp` (wrist, orientation, spread; the proximal joints are the closing
/// targets' starting point, opened by open_rad) on `object`. Throws InputError for an empty mesh.
LiftResult lift_barrett(const geometry::TriangleMesh& object, const robot::BarrettHandModel& hand,
                        const robot::HandPose& grasp, const LiftOptions& options = {});

/// The parallel-jaw gripper at `grasp` (its opening is where the pads start) on `object`.
LiftResult lift_parallel_jaw(const geometry::TriangleMesh& object,
                             const robot::ParallelJawModel& jaw, const robot::JawPose& grasp,
                             const LiftOptions& options = {});

}  // namespace prehend::simulation
