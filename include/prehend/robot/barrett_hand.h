// Kinematic model of the BarrettHand BH8 series (seed 001, Section 5.2): palm, spread joint,
// three fingers with a proximal joint and a coupled distal joint, forward kinematics of the
// fingertips and capsule link shapes for collision with a point cloud. The numbers and their
// sources are in docs/barrett-hand.md.
#pragma once

#include "prehend/geometry/mesh.h"

#include <Eigen/Geometry>

#include <array>
#include <span>
#include <vector>

namespace prehend::robot {

/// BH8-280 dimensions (metres) and joint ranges (radians). The defaults are the values of
/// data/hands/bh8-280.urdf, where each is cited (docs/barrett-hand.md); load_hand() reads them
/// from that file (tests/robot/hand_file_test.cpp checks the two agree).
struct BarrettHandModel {
  double aw_m = 0.025;        // Aw: spread axes of fingers 1 and 2 off the palm centre
  double a1_m = 0.050;        // A1: spread axis to proximal joint (the knuckle link)
  double a2_m = 0.070;        // A2: proximal link, proximal joint to distal joint
  double a3_m = 0.050;        // A3: distal link, distal joint to fingertip
  double dw_m = 0.0754;       // Dw: wrist (hand base) to the plane of the knuckle axes
  double d3_m = 0.0095;       // D3: fingertip pad offset from the distal link's axis
  double phi2_rad = -0.0429351;  // Phi2 = -2.46 deg: proximal link offset (GraspIt!'s BH8-280)
  double phi3_rad = 0.7410668;   // Phi3 = 42.46 deg: distal joint offset relative to the
                                 // proximal link (GraspIt!'s BH8-280)
  double distal_ratio = 1.0 / 3.0;  // coupled distal angle = ratio x proximal (GraspIt!: 1/3)
  double spread_max_rad = 3.14159265358979;  // spread 0..180 deg
  double proximal_max_rad = 2.44346095279206;  // proximal 0..140 deg
  double palm_surface_m = 0.0787;  // palm surface above the hand base (GraspIt!: 3.32 mm above
                                   // the knuckle axes)
  double palm_radius_m = 0.045;  // palm body as a cylinder about the hand's z axis (our shape)
  double link_radius_m = 0.009;  // finger links as capsules of this radius (< D3: pad outside)
  double proximal_effort_nm = 1.5;  // stall torque of a proximal joint (docs: our derivation)
  double pad_length_m = 0.03;      // fingertip pad: a box on the distal link's inner face, this
  double pad_half_width_m = 0.009; // long back from the tip end, from the axis out to D3 (ours)
};
/// The four joints: spread (fingers 1 and 2 turn in opposite senses) and the proximal joints of
/// fingers 1, 2, 3 (each drives its distal joint by distal_ratio).
struct HandJoints {
  double spread_rad = 0;
  std::array<double, 3> proximal_rad{0, 0, 0};
  // Distal closing beyond the coupling after the proximal link stopped on the object (Barrett's
  // TorqueSwitch breakaway; close_fingers sets it): distal = ratio x proximal + this.
  std::array<double, 3> distal_extra_rad{0, 0, 0};
};

/// Hand pose in the object's frame: p_object = wrist_position_m + orientation * p_hand. Hand
/// frame: origin at the wrist, +z the approach direction (palm normal, towards the object).
struct HandPose {
  geometry::Vec3 wrist_position_m = geometry::Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  HandJoints joints;
};

/// The points of one finger's chain, in the object frame.
struct FingerChain {
  geometry::Vec3 base_m;         // on the spread axis, in the palm plane
  geometry::Vec3 knuckle_m;      // proximal joint
  geometry::Vec3 distal_m;       // distal joint
  geometry::Vec3 tip_end_m;      // end of the distal link's axis
  geometry::Vec3 fingertip_m;    // pad point: tip_end + D3 towards the grasp side (the contact point)
  geometry::Vec3 pad_normal;     // unit normal of the pad, pointing away from the finger (inwards)
};

struct HandGeometry {
  std::array<FingerChain, 3> fingers;
  geometry::Vec3 palm_center_m;  // the palm surface's centre (wrist + palm_surface z)
  geometry::Vec3 approach;       // unit hand z in the object frame
  geometry::Vec3 wrist_m;
};

/// Finger `finger` (0, 1, 2 = Barrett's F1, F2, F3) in the hand frame, with the derivatives of
/// each chain point by the spread angle and by the finger's proximal angle (for the analytic
/// gradients of the hand configuration). Points: base, knuckle, distal, tip_end, fingertip.
struct FingerChainHandFrame {
  std::array<geometry::Vec3, 5> points_m;
  std::array<geometry::Vec3, 5> d_spread;    // d point / d spread_rad, m/rad
  std::array<geometry::Vec3, 5> d_proximal;  // d point / d proximal_rad, m/rad
  geometry::Vec3 pad_normal;
};
FingerChainHandFrame finger_chain_hand_frame(const BarrettHandModel& hand, int finger,
                                             double spread_rad, double proximal_rad,
                                             double distal_extra_rad = 0);

/// All three fingers and the palm in the object frame.
HandGeometry forward_kinematics(const BarrettHandModel& hand, const HandPose& pose);

/// The three fingertip (pad) positions, object frame.
std::array<geometry::Vec3, 3> fingertips(const BarrettHandModel& hand, const HandPose& pose);

/// A segment with a radius: the points within radius_m of segment [a, b].
struct Capsule {
  geometry::Vec3 a_m, b_m;
  double radius_m = 0;
};

/// Link shapes: per finger the knuckle, proximal and distal links (9 capsules, finger-major).
std::vector<Capsule> link_capsules(const BarrettHandModel& hand, const HandGeometry& geometry);

/// The fingertip pad of a finger as a box: centre, axes (along the distal link, the pad normal,
/// across), half extents. Its outer face is the pad surface at D3 from the distal axis.
struct PadBox {
  geometry::Vec3 centre_m;
  Eigen::Matrix3d axes;
  geometry::Vec3 half_m;
};
PadBox finger_pad(const BarrettHandModel& hand, const FingerChain& finger);
/// Depth of `point` inside the pad box (> 0 inside) and the pad's outward direction there.
double pad_depth_m(const PadBox& pad, const geometry::Vec3& point_m);

/// Penetration depth of `point` into a capsule (radius - distance to the segment, > 0 inside).
double capsule_depth_m(const Capsule& capsule, const geometry::Vec3& point_m);

/// Depth of `point` inside the palm cylinder (radius palm_radius_m, from the wrist to the palm
/// surface along the approach axis); > 0 inside, the smallest distance to leave it.
double palm_depth_m(const BarrettHandModel& hand, const HandGeometry& geometry,
                    const geometry::Vec3& point_m);

struct CollisionReport {
  int penetrating_points = 0;  // cloud points deeper than the tolerance in any link or the palm
  double max_depth_m = 0;      // deepest penetration (0 if none)
};

/// Which cloud points the hand's links, pads and palm penetrate by more than `tolerance_m`.
CollisionReport hand_collisions(const BarrettHandModel& hand, const HandGeometry& geometry,
                                std::span<const geometry::Vec3> cloud_m, double tolerance_m);

/// Smallest and largest fingertip triangle area (m^2) over a grid of joint configurations whose
/// fingertips stay at least two link radii apart: a_min and a_max of Eq. 5; and the longest
/// distance between two fingertips over the same grid (TripletCostOptions::max_side_m).
struct AreaRange {
  double min_m2 = 0, max_m2 = 0;
  double max_side_m = 0;
};
AreaRange fingertip_area_range(const BarrettHandModel& hand, int steps = 12);

}  // namespace prehend::robot
