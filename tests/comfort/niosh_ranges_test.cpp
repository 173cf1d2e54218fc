// The NIOSH lifting equation against a case computed by hand, and the ISO / LUBA bands.
#include "prehend/comfort/niosh.h"
#include "prehend/comfort/ranges.h"

#include <gtest/gtest.h>

#include <cmath>

namespace prehend::comfort {
namespace {

// By hand: H = 40 cm -> HM = 25/40 = 0.625; V = 60 -> VM = 1 - 0.003 x 15 = 0.955; D = 50 ->
// DM = 0.82 + 4.5/50 = 0.91; A = 30 -> AM = 1 - 0.096 = 0.904; FM = 0.94 (given); fair
// coupling below 75 cm -> CM = 0.95. RWL = 23 x 0.625 x 0.955 x 0.91 x 0.904 x 0.94 x 0.95
// (the running products: 14.375 -> 13.728125 -> 12.49259375 -> 11.29330475 -> 10.61570646
// -> 10.08492114 kg). LI for 12 kg = 12 / 10.08492114 = 1.18990.
TEST(Niosh, HandComputedCase) {
  NioshInput in;
  in.load_kg = 12;
  in.horizontal_cm = 40;
  in.vertical_cm = 60;
  in.travel_cm = 50;
  in.asymmetry_deg = 30;
  in.frequency_multiplier = 0.94;
  in.coupling = Coupling::Fair;
  const NioshResult r = niosh_lifting_index(in);
  EXPECT_DOUBLE_EQ(r.hm, 0.625);
  EXPECT_NEAR(r.vm, 0.955, 1e-12);
  EXPECT_NEAR(r.dm, 0.91, 1e-12);
  EXPECT_NEAR(r.am, 0.904, 1e-12);
  EXPECT_NEAR(r.cm, 0.95, 1e-12);
  EXPECT_NEAR(r.rwl_kg, 10.08492114, 1e-6);
  EXPECT_NEAR(r.lifting_index, 1.18990, 1e-4);
}

TEST(Niosh, MultipliersAtTheirLimits) {
  NioshInput in;
  in.load_kg = 10;
  in.horizontal_cm = 20;  // closer than 25: HM 1
  in.vertical_cm = 75;
  in.travel_cm = 10;      // DM 1
  NioshResult r = niosh_lifting_index(in);
  EXPECT_EQ(r.hm, 1.0);
  EXPECT_EQ(r.vm, 1.0);
  EXPECT_EQ(r.dm, 1.0);
  EXPECT_EQ(r.cm, 1.0);  // fair at V >= 75
  EXPECT_NEAR(r.rwl_kg, 23.0, 1e-12);
  EXPECT_NEAR(r.lifting_index, 10.0 / 23.0, 1e-12);
  in.horizontal_cm = 64;  // beyond 63: HM 0, nothing may be lifted
  r = niosh_lifting_index(in);
  EXPECT_EQ(r.hm, 0.0);
  EXPECT_TRUE(std::isinf(r.lifting_index));
  in.horizontal_cm = 25;
  in.vertical_cm = 176;
  EXPECT_EQ(niosh_lifting_index(in).vm, 0.0);
  in.vertical_cm = 75;
  in.asymmetry_deg = 136;
  EXPECT_EQ(niosh_lifting_index(in).am, 0.0);
  in.asymmetry_deg = 0;
  in.coupling = Coupling::Poor;
  EXPECT_NEAR(niosh_lifting_index(in).cm, 0.90, 1e-12);
  in.load_kg = 0;
  in.horizontal_cm = 70;
  EXPECT_EQ(niosh_lifting_index(in).lifting_index, 0.0);
}

TEST(Ranges, Iso11064ChecksReadTheAnglesAsDocumented) {
  ArmAngles g;
  g.elbow_flexion_deg = 80;        // included 100: within 70..135
  g.shoulder_abduction_deg = 25;   // > 20: outside
  g.shoulder_flexion_deg = 10;
  g.wrist_flexion_deg = -35;       // extension 35 > 30
  const auto checks = iso_11064_ranges(g);
  ASSERT_EQ(checks.size(), 5u);
  EXPECT_EQ(checks[0].joint, "elbow included angle");
  EXPECT_NEAR(checks[0].value_deg, 100, 1e-12);
  EXPECT_TRUE(checks[0].within);
  EXPECT_FALSE(checks[1].within);
  EXPECT_TRUE(checks[2].within);
  EXPECT_TRUE(checks[3].within);   // no flexion
  EXPECT_FALSE(checks[4].within);
  g.elbow_flexion_deg = 0;         // straight arm: included 180 > 135
  EXPECT_FALSE(iso_11064_ranges(g)[0].within);
}

TEST(Ranges, LubaWristBands) {
  EXPECT_EQ(wrist_discomfort(20, 0).flexion_extension, 1);
  EXPECT_EQ(wrist_discomfort(21, 0).flexion_extension, 2);
  EXPECT_EQ(wrist_discomfort(61, 0).flexion_extension, 5);
  EXPECT_EQ(wrist_discomfort(-45, 0).flexion_extension, 2);
  EXPECT_EQ(wrist_discomfort(-46, 0).flexion_extension, 7);
  EXPECT_EQ(wrist_discomfort(0, 10).deviation, 1);
  EXPECT_EQ(wrist_discomfort(0, 30).deviation, 3);
  EXPECT_EQ(wrist_discomfort(0, 31).deviation, 7);
  EXPECT_EQ(wrist_discomfort(0, -20).deviation, 3);
  EXPECT_EQ(wrist_discomfort(0, -21).deviation, 6);
  EXPECT_EQ(wrist_discomfort(-50, 25).total(), 10);
}

}  // namespace
}  // namespace prehend::comfort
