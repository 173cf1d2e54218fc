// RULA, the Rapid Upper Limb Assessment (McAtamney & Corlett 1993, Applied Ergonomics
// 24(2):91-99), with the full tables A, B and C of ERGONOMICS.md (copied into docs/comfort.md,
// which a test parses and compares with the code). Band edges: docs/comfort.md, "RULA".
#pragma once

namespace prehend::comfort {

// ---- the body-part scores (group A: arm and wrist; group B: neck, trunk, legs) -------------
/// Upper arm, 1..6: 1 for 20 deg extension to 20 flexion, 2 for > 20 extension or 20-45
/// flexion, 3 for 45-90, 4 for >= 90; +1 raised shoulder, +1 abducted, -1 supported (min 1).
int rula_upper_arm_score(double flexion_deg, bool shoulder_raised, bool abducted, bool supported);
/// Lower arm, 1..3: 1 for 60-100 deg elbow flexion, else 2; +1 across the midline or out to the side.
int rula_lower_arm_score(double elbow_flexion_deg, bool across_midline_or_out);
/// Wrist, 1..4: 1 within `neutral_deg` of neutral, 2 up to 15 deg flexion or extension, 3 beyond;
/// +1 deviated.
int rula_wrist_score(double flexion_deg, bool deviated, double neutral_deg = 5.0);
/// Wrist twist, 1..2: 1 in the mid range, 2 near the end of the range.
int rula_wrist_twist_score(bool near_end_of_range);
/// Neck, 1..6: 1 for 0-10 deg flexion, 2 for 10-20, 3 for >= 20, 4 in extension (< 0); +1
/// twisted, +1 side-bent.
int rula_neck_score(double flexion_deg, bool twisted, bool side_bent);
/// Trunk, 1..6: 1 upright (|flexion| <= neutral_deg) or well supported, 2 up to 20 deg, 3 for
/// 20-60, 4 for >= 60; +1 twisted, +1 side-bent.
int rula_trunk_score(double flexion_deg, bool twisted, bool side_bent, bool well_supported = false,
                     double neutral_deg = 5.0);
/// Legs, 1..2: 1 supported and balanced, else 2.
int rula_legs_score(bool supported_and_balanced);
/// Muscle use, 0..1: +1 static (> 1 min) or repeated (> 4 per minute).
int rula_muscle_score(bool static_or_repeated);
/// Force/load, 0..3: 0 below 2 kg, 1 for 2-10 kg intermittent, 2 for 2-10 kg static or repeated
/// or > 10 kg intermittent, 3 for > 10 kg static or repeated, or shock.
int rula_force_score(double load_kg, bool static_or_repeated, bool shock = false);

// ---- the tables -----------------------------------------------------------------------------
/// Table A: upper arm 1..6, lower arm 1..3, wrist 1..4, twist 1..2 -> posture score A.
int rula_table_a(int upper_arm, int lower_arm, int wrist, int twist);
/// Table B: neck 1..6, trunk 1..6, legs 1..2 -> posture score B.
int rula_table_b(int neck, int trunk, int legs);
/// Table C: score C (A + muscle + force, 8 and above read as 8) and score D (B + muscle +
/// force, 7 and above read as 7) -> grand score 1..7.
int rula_table_c(int score_c, int score_d);
/// Action level 1..4 of a grand score: 1-2 acceptable, 3-4 investigate, 5-6 change soon, 7 now.
int rula_action_level(int grand_score);

/// Everything RULA needs for one side of the body.
struct RulaInput {
  double upper_arm_flexion_deg = 0;
  bool shoulder_raised = false;
  bool upper_arm_abducted = false;
  bool arm_supported = false;
  double elbow_flexion_deg = 90;
  bool across_midline_or_out = false;
  double wrist_flexion_deg = 0;  // + flexion, - extension
  bool wrist_deviated = false;
  bool twist_near_end = false;
  double neck_flexion_deg = 5;   // - extension
  bool neck_twisted = false, neck_side_bent = false;
  double trunk_flexion_deg = 0;
  bool trunk_twisted = false, trunk_side_bent = false;
  bool legs_supported = true;
  bool static_or_repeated = false;  // muscle use, also read by the force score
  double load_kg = 0;
  bool shock = false;
};

/// Every intermediate score, for the report.
struct RulaResult {
  int upper_arm = 1, lower_arm = 1, wrist = 1, twist = 1;
  int score_a = 1;  // table A
  int neck = 1, trunk = 1, legs = 1;
  int score_b = 1;  // table B
  int muscle = 0, force = 0;
  int score_c = 1;  // A + muscle + force
  int score_d = 1;  // B + muscle + force
  int grand = 1;    // table C
  int action_level = 1;
};

/// The full RULA worksheet for one side.
RulaResult rula(const RulaInput& input, double wrist_neutral_deg = 5.0);

}  // namespace prehend::comfort
