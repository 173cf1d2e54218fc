// Joint centres of the upper body from the ANSUR dimensions (include/prehend/body/skeleton.h).
#include "prehend/body/skeleton.h"

namespace prehend::body {

ArmLinks arm_links(const Person& person) {
  ArmLinks links;
  links.upper_arm_m = person.upper_arm_m;
  links.forearm_m = person.forearm_m;
  links.wrist_to_palm_m = person.forearm_to_grip_m - person.forearm_m;
  return links;
}

geometry::Vec3 shoulder_joint_m(const Person& person, Side side) {
  return {lateral_sign(side) * shoulder_span_m(person) / 2,
          person.shoulder_height_m - kShoulderJointBelowAcromion_m, 0.0};
}

double elbow_height_m(const Person& person) {
  return person.shoulder_height_m - kShoulderJointBelowAcromion_m - person.upper_arm_m;
}

double carry_height_m(const Person& person) {
  return 0.5 * (knuckle_height_m(person) + elbow_height_m(person));
}

}  // namespace prehend::body
