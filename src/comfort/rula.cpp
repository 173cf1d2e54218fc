// RULA scores and tables (include/prehend/comfort/rula.h). The tables are ERGONOMICS.md's,
// entry for entry; tests/comfort/rula_test.cpp compares them with docs/comfort.md.
#include "prehend/comfort/rula.h"

#include "prehend/error.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace prehend::comfort {
namespace {

// [upper arm][lower arm][wrist][twist]
constexpr int kTableA[6][3][4][2] = {
    {{{1, 2}, {2, 2}, {2, 3}, {3, 3}}, {{2, 2}, {2, 2}, {3, 3}, {3, 3}}, {{2, 3}, {3, 3}, {3, 3}, {4, 4}}},
    {{{2, 3}, {3, 3}, {3, 4}, {4, 4}}, {{3, 3}, {3, 3}, {3, 4}, {4, 4}}, {{3, 4}, {4, 4}, {4, 4}, {5, 5}}},
    {{{3, 3}, {4, 4}, {4, 4}, {5, 5}}, {{3, 4}, {4, 4}, {4, 4}, {5, 5}}, {{4, 4}, {4, 4}, {4, 5}, {5, 5}}},
    {{{4, 4}, {4, 4}, {4, 5}, {5, 5}}, {{4, 4}, {4, 4}, {4, 5}, {5, 5}}, {{4, 4}, {4, 5}, {5, 5}, {6, 6}}},
    {{{5, 5}, {5, 5}, {5, 6}, {6, 7}}, {{5, 6}, {6, 6}, {6, 7}, {7, 7}}, {{6, 6}, {6, 7}, {7, 7}, {7, 8}}},
    {{{7, 7}, {7, 7}, {7, 8}, {8, 9}}, {{8, 8}, {8, 8}, {8, 9}, {9, 9}}, {{9, 9}, {9, 9}, {9, 9}, {9, 9}}},
};
// [neck][trunk][legs]
constexpr int kTableB[6][6][2] = {
    {{1, 3}, {2, 3}, {3, 4}, {5, 5}, {6, 6}, {7, 7}},
    {{2, 3}, {2, 3}, {4, 5}, {5, 5}, {6, 7}, {7, 7}},
    {{3, 3}, {3, 4}, {4, 5}, {5, 6}, {6, 7}, {7, 7}},
    {{5, 5}, {5, 6}, {6, 7}, {7, 7}, {7, 7}, {8, 8}},
    {{7, 7}, {7, 7}, {7, 8}, {8, 8}, {8, 8}, {8, 8}},
    {{8, 8}, {8, 8}, {8, 8}, {8, 9}, {9, 9}, {9, 9}},
};
// [score C 1..8][score D 1..7]
constexpr int kTableC[8][7] = {
    {1, 2, 3, 3, 4, 5, 5}, {2, 2, 3, 4, 4, 5, 5}, {3, 3, 3, 4, 4, 5, 6}, {3, 3, 3, 4, 5, 6, 6},
    {4, 4, 4, 5, 6, 7, 7}, {4, 4, 5, 6, 6, 7, 7}, {5, 5, 6, 6, 7, 7, 7}, {5, 5, 6, 7, 7, 7, 7},
};

void check_range(int value, int lo, int hi, const char* what) {
  PREHEND_CHECK(value >= lo && value <= hi, std::string(what) + " score " + std::to_string(value) +
                                                " outside " + std::to_string(lo) + ".." + std::to_string(hi));
}

}  // namespace

int rula_upper_arm_score(double flexion_deg, bool shoulder_raised, bool abducted, bool supported) {
  int s = flexion_deg < -20 ? 2 : flexion_deg <= 20 ? 1 : flexion_deg <= 45 ? 2 : flexion_deg < 90 ? 3 : 4;
  s += int(shoulder_raised) + int(abducted) - int(supported);
  return std::max(1, s);
}

int rula_lower_arm_score(double elbow_flexion_deg, bool across_midline_or_out) {
  const int s = (elbow_flexion_deg >= 60 && elbow_flexion_deg <= 100) ? 1 : 2;
  return s + int(across_midline_or_out);
}

int rula_wrist_score(double flexion_deg, bool deviated, double neutral_deg) {
  const double a = std::abs(flexion_deg);
  const int s = a <= neutral_deg ? 1 : a <= 15 ? 2 : 3;
  return s + int(deviated);
}

int rula_wrist_twist_score(bool near_end_of_range) { return near_end_of_range ? 2 : 1; }

int rula_neck_score(double flexion_deg, bool twisted, bool side_bent) {
  const int s = flexion_deg < 0 ? 4 : flexion_deg < 10 ? 1 : flexion_deg < 20 ? 2 : 3;
  return s + int(twisted) + int(side_bent);
}

int rula_trunk_score(double flexion_deg, bool twisted, bool side_bent, bool well_supported,
                     double neutral_deg) {
  const double a = std::abs(flexion_deg);
  const int s = (well_supported || a <= neutral_deg) ? 1 : a < 20 ? 2 : a < 60 ? 3 : 4;
  return s + int(twisted) + int(side_bent);
}

int rula_legs_score(bool supported_and_balanced) { return supported_and_balanced ? 1 : 2; }

int rula_muscle_score(bool static_or_repeated) { return static_or_repeated ? 1 : 0; }

int rula_force_score(double load_kg, bool static_or_repeated, bool shock) {
  if (shock) return 3;
  if (load_kg < 2) return 0;
  if (load_kg <= 10) return static_or_repeated ? 2 : 1;
  return static_or_repeated ? 3 : 2;
}

int rula_table_a(int upper_arm, int lower_arm, int wrist, int twist) {
  check_range(upper_arm, 1, 6, "upper arm");
  check_range(lower_arm, 1, 3, "lower arm");
  check_range(wrist, 1, 4, "wrist");
  check_range(twist, 1, 2, "wrist twist");
  return kTableA[upper_arm - 1][lower_arm - 1][wrist - 1][twist - 1];
}

int rula_table_b(int neck, int trunk, int legs) {
  check_range(neck, 1, 6, "neck");
  check_range(trunk, 1, 6, "trunk");
  check_range(legs, 1, 2, "legs");
  return kTableB[neck - 1][trunk - 1][legs - 1];
}

int rula_table_c(int score_c, int score_d) {
  check_range(score_c, 1, 1000, "C");
  check_range(score_d, 1, 1000, "D");
  return kTableC[std::min(score_c, 8) - 1][std::min(score_d, 7) - 1];
}

int rula_action_level(int grand_score) {
  return grand_score <= 2 ? 1 : grand_score <= 4 ? 2 : grand_score <= 6 ? 3 : 4;
}

RulaResult rula(const RulaInput& in, double wrist_neutral_deg) {
  RulaResult r;
  r.upper_arm = std::min(6, rula_upper_arm_score(in.upper_arm_flexion_deg, in.shoulder_raised,
                                                  in.upper_arm_abducted, in.arm_supported));
  r.lower_arm = rula_lower_arm_score(in.elbow_flexion_deg, in.across_midline_or_out);
  r.wrist = rula_wrist_score(in.wrist_flexion_deg, in.wrist_deviated, wrist_neutral_deg);
  r.twist = rula_wrist_twist_score(in.twist_near_end);
  r.score_a = rula_table_a(r.upper_arm, r.lower_arm, r.wrist, r.twist);
  r.neck = rula_neck_score(in.neck_flexion_deg, in.neck_twisted, in.neck_side_bent);
  r.trunk = rula_trunk_score(in.trunk_flexion_deg, in.trunk_twisted, in.trunk_side_bent);
  r.legs = rula_legs_score(in.legs_supported);
  r.score_b = rula_table_b(r.neck, r.trunk, r.legs);
  r.muscle = rula_muscle_score(in.static_or_repeated);
  r.force = rula_force_score(in.load_kg, in.static_or_repeated, in.shock);
  r.score_c = r.score_a + r.muscle + r.force;
  r.score_d = r.score_b + r.muscle + r.force;
  r.grand = rula_table_c(r.score_c, r.score_d);
  r.action_level = rula_action_level(r.grand);
  return r;
}

}  // namespace prehend::comfort
