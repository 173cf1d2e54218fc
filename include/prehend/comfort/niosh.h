// The revised NIOSH lifting equation (Waters, Putz-Anderson, Garg & Fine 1993, Ergonomics
// 36(7):749-776): RWL = 23 kg x HM x VM x DM x AM x FM x CM, lifting index LI = load / RWL.
#pragma once

namespace prehend::comfort {

enum class Coupling { Good, Fair, Poor };

/// One lift. Distances in centimetres, as the equation is written.
struct NioshInput {
  double load_kg = 0;
  double horizontal_cm = 25;     // H: ankles' midpoint to the hands' midpoint, horizontally
  double vertical_cm = 75;       // V: the hands' height above the floor
  double travel_cm = 25;         // D: vertical travel of the lift (DM = 1 up to 25 cm)
  double asymmetry_deg = 0;      // A: angle of the hands' midpoint off the mid-sagittal plane
  double frequency_multiplier = 1.0;  // FM from Waters' table; 1.0 = <= 0.2 lifts/min, <= 1 h
  Coupling coupling = Coupling::Fair;
};

struct NioshResult {
  double hm = 0, vm = 0, dm = 0, am = 0, fm = 0, cm = 0;
  double rwl_kg = 0;          // recommended weight limit
  double lifting_index = 0;   // load / RWL; +infinity when RWL is 0 and the load is not
};

/// HM = 25 / H (1 for H <= 25, 0 for H > 63); VM = 1 - 0.003 |V - 75| (0 for V > 175 or
/// V < 0); DM = 0.82 + 4.5 / D (1 for D <= 25, 0 for D > 175); AM = 1 - 0.0032 A (0 for A >
/// 135); CM good 1, fair 0.95 below V = 75 cm else 1, poor 0.90.
NioshResult niosh_lifting_index(const NioshInput& input);

}  // namespace prehend::comfort
