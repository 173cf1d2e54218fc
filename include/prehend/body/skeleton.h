// Joint centres and link lengths of the upper body, for the arm kinematics of the comfort
// assessment (docs/comfort.md). The body frame has the canonical frame's axes and its origin on
// the floor at the ankles' midpoint:
//   +x = the person's RIGHT, +y = up (gravity -y), +z = BEHIND the person; the person faces -z.
// The person stands on the +z side of an object and looks at its front face (the canonical
// frame's front +z faces the person, as --front says), so the right palm p1 is on the object's
// +x side in a natural grasp. Lengths in metres.
#pragma once

#include "prehend/body/person.h"
#include "prehend/geometry/mesh.h"

namespace prehend::body {

enum class Side { Right, Left };

/// +1 for the right side, -1 for the left: the sign of x pointing away from the midline.
inline double lateral_sign(Side side) { return side == Side::Right ? 1.0 : -1.0; }
inline const char* side_name(Side side) { return side == Side::Right ? "right" : "left"; }

/// The direction the person faces, in the body (and canonical) frame.
inline geometry::Vec3 forward_direction() { return -geometry::Vec3::UnitZ(); }

/// Link lengths of one arm (metres), from the ANSUR surface landmarks.
struct ArmLinks {
  double upper_arm_m = 0.335;    // shoulder joint to elbow: acromion-radiale
  double forearm_m = 0.267;      // elbow to wrist: radiale-stylion
  double wrist_to_palm_m = 0.082;  // wrist to the palm centre: forearm-to-grip less forearm
  double palm_thickness_m = 0.02;  // wrist joint centre to the palm's skin, along the palm normal
};
ArmLinks arm_links(const Person& person);

/// The glenohumeral joint centre of `side` in the body frame: half the shoulder span out from the
/// midline, kShoulderJointBelowAcromion_m below the acromial height, in the frontal plane z = 0.
geometry::Vec3 shoulder_joint_m(const Person& person, Side side);

/// Standing elbow height, arms hanging: shoulder joint height less the upper arm.
double elbow_height_m(const Person& person);

/// Default height of the hands (their midpoint) when holding an object: halfway between knuckle
/// height and elbow height (the upper arms hang, the forearms about 60 deg flexed: RULA's
/// best lower-arm band, close to the NIOSH optimum V = 75 cm).
double carry_height_m(const Person& person);

}  // namespace prehend::body
