// Joint angles against published comfort figures (ERGONOMICS.md): the ISO 11064-4:2004 comfort
// ranges (as quoted in NUREG-0700 Rev. 3) and the wrist discomfort bands of Kee & Karwowski's
// LUBA. Degrees; the angle definitions are those of comfort/arm.h.
#pragma once

#include "prehend/comfort/arm.h"

#include <string>
#include <vector>

namespace prehend::comfort {

/// One joint angle and the range it should lie in.
struct RangeCheck {
  std::string joint;  // "elbow", "shoulder abduction", ...
  double value_deg = 0;
  double min_deg = 0, max_deg = 0;
  bool within = false;
};

/// The five ISO 11064-4 checks of one arm: elbow included angle (180 - flexion) in 70..135,
/// shoulder abduction in -20..20, shoulder flexion in -20..25, wrist flexion 0..30, wrist
/// extension 0..30 (docs/comfort.md says why the signs read so).
std::vector<RangeCheck> iso_11064_ranges(const ArmAngles& angles);

/// LUBA wrist discomfort: flexion 0-20 -> 1, 20-60 -> 2, > 60 -> 5; extension 0-20 -> 1,
/// 20-45 -> 2, > 45 -> 7; radial deviation 0-10 -> 1, 10-30 -> 3, > 30 -> 7; ulnar 0-10 -> 1,
/// 10-20 -> 3, > 20 -> 6.
struct WristDiscomfort {
  int flexion_extension = 1;
  int deviation = 1;
  int total() const { return flexion_extension + deviation; }
};
WristDiscomfort wrist_discomfort(double wrist_flexion_deg, double wrist_deviation_deg);

}  // namespace prehend::comfort
