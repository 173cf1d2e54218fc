// A parallel-jaw gripper's grasp (docs/barrett-hand.md, "The parallel-jaw gripper"): an
// antipodal contact pair on the graspable points, the gripper pose that puts its pads on the
// pair with the body and fingers clear of the cloud.
#pragma once

#include "prehend/robot/barrett_hand.h"
#include "prehend/robot/contact.h"
#include "prehend/robot/hand_model.h"

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace prehend::robot {

using ContactPair = std::array<Contact, 2>;
using PairIndex = std::array<std::uint32_t, 2>;

/// Gripper pose in the object's frame: p_object = wrist + orientation * p_hand; hand +z the
/// approach, the left pad at +y, the right at -y, each half_opening_m from the centre line.
struct JawPose {
  geometry::Vec3 wrist_position_m = geometry::Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double half_opening_m = 0.04;
};

/// A box with its own axes (columns of `axes`, unit) and half extents.
struct OrientedBox {
  geometry::Vec3 centre_m = geometry::Vec3::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  geometry::Vec3 half_m = geometry::Vec3::Zero();
};
/// Penetration depth of `point` into the box (> 0 inside: the smallest move that leaves it).
double box_depth_m(const OrientedBox& box, const geometry::Vec3& point_m);

/// The gripper's shapes at `pose`: body, left finger, right finger, left pad, right pad.
std::array<OrientedBox, 5> jaw_boxes(const ParallelJawModel& jaw, const JawPose& pose);

/// Cloud points deeper than `tolerance_m` in any of the gripper's boxes.
CollisionReport jaw_collisions(const ParallelJawModel& jaw, const JawPose& pose,
                               std::span<const geometry::Vec3> cloud_m, double tolerance_m);

/// How far the lowest corner of the gripper's boxes lies below `table` (negative: above).
double jaw_below_table_m(const ParallelJawModel& jaw, const JawPose& pose, const SupportPlane& table);

/// The antipodal test of a pair with Coulomb friction: the line between the contacts lies inside
/// both friction cones (angle to each inward normal below atan mu). Returns the larger of the
/// two angles (radians); the pair is antipodal when it is < atan(mu).
double antipodal_angle_rad(const ContactPair& pair);

/// Session 8: the lever (metres) of the object's weight about a pair's grasp axis: the torque
/// gravity puts about the line through the two pads is the weight times this (|axis . (r x -up)|,
/// r from the pads' midpoint to `centre_of_mass_m`). Two pads resist a torque about that line
/// only by their torsional friction, which is small (the simulator's 0.005 m x the normal force
/// per pad, docs/barrett-hand.md), so a pinch far from the centre of mass lets the object turn
/// out of the pads.
double gravity_lever_m(const ContactPair& pair, const geometry::Vec3& centre_of_mass_m, const geometry::Vec3& up);

struct JawPlanOptions {
  FrictionOptions friction;     // mu (seed 001's 0.6)
  long pair_samples = 4000;     // random pairs drawn (our search: uniform random pairs)
  long max_pairs = 1000000;     // session 8: if no drawn pair is antipodal, every pair of the
                                // graspable points when they make at most this many (0: never)
  int candidates = 0;           // antipodal pairs with an approach above the table tried for a
                                // collision-free pose, in order (pairs refused by the table do not
                                // count); 0: every one (session 9; until then the first 24, and
                                // mug_006 view 1 ended with no clear pose after 24 of its pairs)
  int approach_steps = 16;      // approach directions tried about the closing axis
  double clearance_m = 0.005;   // pads open this much wider than the pair on each side
  double penetration_tolerance_m = 0.002;  // success: no cloud point deeper in a box
  std::uint64_t seed = 1;
  SupportPlane table;           // poses reaching deeper than penetration_tolerance_m below it
                                // are refused (the gripper would go through the table). With a
                                // table the antipodal pairs are tried in the order of
                                // gravity_lever_m about the cloud's centroid (a heuristic: the
                                // centroid stands in for the centre of mass), then by angle
  bool open_wide = true;        // the pre-grasp opening as wide as the cloud and the table allow
                                // (up to the stroke), else the pair's width + 2 x clearance_m
};

struct JawPlan {
  PairIndex pair{0, 0};
  ContactPair contacts;
  double antipodal_angle_rad = 0;  // of the chosen pair
  bool pair_found = false;         // an antipodal pair within the stroke exists among the draws
  JawPose pose;                    // pre-grasp pose: pads open by clearance_m, or wider (open_wide)
  CollisionReport collisions;      // of the chosen pose
  double below_table_m = 0;        // how far the chosen pose's lowest box corner is below the table
  bool success = false;            // antipodal pair and a collision-free pose
  long evaluations = 0;            // pairs scored
  int poses_tried = 0;             // poses above the table tested against the cloud
  int poses_below_table = 0;       // approach poses refused by the table before the cloud test
  int pairs_below_table = 0;       // antipodal pairs refused: every approach goes through the table
  int pairs_above_table = 0;       // antipodal pairs with an approach above the table, tried
};

/// Why a gripper plan is not a grasp, as one line (empty for a success): no antipodal pair within
/// the stroke, every pair's every approach through the table, or no pose above the table on the
/// best pairs that is free of the cloud.
std::string failure_reason(const JawPlan& plan);

/// Plans on `graspable` with the whole object's `cloud_m` for the collisions. Throws InputError
/// with fewer than 2 graspable points or an empty cloud.
[[nodiscard]] JawPlan plan_parallel_jaw(std::span<const Contact> graspable,
                                        std::span<const geometry::Vec3> cloud_m, const ParallelJawModel& jaw,
                                        const JawPlanOptions& options = {});

}  // namespace prehend::robot
