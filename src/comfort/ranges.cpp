// ISO 11064-4 comfort ranges and LUBA wrist bands (include/prehend/comfort/ranges.h).
#include "prehend/comfort/ranges.h"

#include <cmath>

namespace prehend::comfort {

std::vector<RangeCheck> iso_11064_ranges(const ArmAngles& g) {
  auto check = [](std::string joint, double value, double lo, double hi) {
    return RangeCheck{std::move(joint), value, lo, hi, value >= lo && value <= hi};
  };
  return {
      check("elbow included angle", 180.0 - g.elbow_flexion_deg, 70, 135),
      check("shoulder abduction", g.shoulder_abduction_deg, -20, 20),
      check("shoulder flexion", g.shoulder_flexion_deg, -20, 25),
      check("wrist flexion", std::max(0.0, g.wrist_flexion_deg), 0, 30),
      check("wrist extension", std::max(0.0, -g.wrist_flexion_deg), 0, 30),
  };
}

WristDiscomfort wrist_discomfort(double flexion_deg, double deviation_deg) {
  WristDiscomfort w;
  if (flexion_deg >= 0)
    w.flexion_extension = flexion_deg <= 20 ? 1 : flexion_deg <= 60 ? 2 : 5;
  else
    w.flexion_extension = -flexion_deg <= 20 ? 1 : -flexion_deg <= 45 ? 2 : 7;
  if (deviation_deg >= 0)
    w.deviation = deviation_deg <= 10 ? 1 : deviation_deg <= 30 ? 3 : 7;
  else
    w.deviation = -deviation_deg <= 10 ? 1 : -deviation_deg <= 20 ? 3 : 6;
  return w;
}

}  // namespace prehend::comfort
