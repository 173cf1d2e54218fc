// Hands described by data (data/hands/*.urdf): the loader reads the cited dimensions, the BH8
// forward kinematics gives the hand-computed fingertips, malformed files are InputErrors.
#include "prehend/robot/hand_model.h"

#include "prehend/error.h"
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <regex>

namespace prehend::robot {

using geometry::Vec3;
namespace {

using prehend::test::slurp;
using prehend::test::TempDir;

constexpr double kDeg = std::numbers::pi / 180;

void expect_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR((a - b).norm(), 0, tol) << a.transpose() << " vs " << b.transpose();
}

TEST(HandFile, Bh8ReadsTheCitedDimensions) {
  const HandModel h = load_hand("bh8-280");
  ASSERT_EQ(h.kind, HandKind::kBarrett);
  EXPECT_EQ(h.name, "bh8-280");
  EXPECT_EQ(h.fingers(), 3);
  const BarrettHandModel& b = h.barrett;
  EXPECT_NEAR(b.aw_m, 0.025, 1e-12);
  EXPECT_NEAR(b.a1_m, 0.050, 1e-12);
  EXPECT_NEAR(b.a2_m, 0.070, 1e-12);
  EXPECT_NEAR(b.a3_m, 0.050, 1e-12);
  EXPECT_NEAR(b.d3_m, 0.0095, 1e-12);
  EXPECT_NEAR(b.dw_m, 0.0754, 1e-12);
  EXPECT_NEAR(b.phi2_rad, -2.46 * kDeg, 1e-7);
  EXPECT_NEAR(b.phi3_rad, 42.46 * kDeg, 1e-7);
  EXPECT_NEAR(b.distal_ratio, 1.0 / 3.0, 1e-9);
  EXPECT_NEAR(b.spread_max_rad, 180 * kDeg, 1e-7);
  EXPECT_NEAR(b.proximal_max_rad, 140 * kDeg, 1e-7);
  EXPECT_NEAR(b.palm_surface_m, 0.0787, 1e-12);
  // The compiled defaults are the file's values (one source of truth, checked here).
  const BarrettHandModel d;
  for (auto [a, c] : {std::pair{b.aw_m, d.aw_m}, {b.a1_m, d.a1_m}, {b.a2_m, d.a2_m}, {b.a3_m, d.a3_m},
                      {b.d3_m, d.d3_m}, {b.dw_m, d.dw_m}, {b.phi2_rad, d.phi2_rad},
                      {b.phi3_rad, d.phi3_rad}, {b.distal_ratio, d.distal_ratio},
                      {b.spread_max_rad, d.spread_max_rad}, {b.proximal_max_rad, d.proximal_max_rad},
                      {b.palm_surface_m, d.palm_surface_m}, {b.palm_radius_m, d.palm_radius_m},
                      {b.link_radius_m, d.link_radius_m}, {b.proximal_effort_nm, d.proximal_effort_nm}})
    EXPECT_NEAR(a, c, 1e-7);
}

// Fingertips by hand from the cited figures (Aw 25, A1 50, A2 70, A3 50, D3 9.5, Dw 75.4 mm,
// Phi2 -2.46 deg, Phi3 42.46 deg, distal = proximal / 3). In the finger's plane (u radial from
// the spread axis, h above the knuckle plane z = Dw), with a2 = q + Phi2 the proximal link's
// angle and a3 = q + q/3 + Phi2 + Phi3 the distal link's:
//   u = A1 + A2 cos a2 + A3 cos a3 - D3 sin a3,   h = A2 sin a2 + A3 sin a3 + D3 cos a3.
TEST(HandFile, Bh8FingertipsAtThreeJointSettings) {
  const BarrettHandModel hand = load_hand("bh8-280").barrett;
  // (1) spread 0, proximal 0: a2 = -2.46, a3 = 40 deg.
  //   u = 0.05 + 0.07 (0.9990784) + 0.05 (0.7660444) - 0.0095 (0.6427876)
  //     = 0.05 + 0.0699355 + 0.0383022 - 0.0061065 = 0.1521312
  //   h = 0.07 (-0.0429219) + 0.05 (0.6427876) + 0.0095 (0.7660444)
  //     = -0.0030045 + 0.0321394 + 0.0072774 = 0.0364123
  //   F3 along +y from (0, 0, Dw); F1, F2 along -y from x = -+0.025.
  {
    const auto t = fingertips(hand, HandPose{});
    expect_near(t[2], Vec3(0, 0.1521312, 0.0754 + 0.0364123), 2e-7);
    expect_near(t[0], Vec3(-0.025, -0.1521312, 0.0754 + 0.0364123), 2e-7);
    expect_near(t[1], Vec3(0.025, -0.1521312, 0.0754 + 0.0364123), 2e-7);
  }
  // (2) spread 90, proximal 60 deg: a2 = 57.54, a3 = 60 + 20 - 2.46 + 42.46 = 120 deg.
  //   u = 0.05 + 0.07 (0.5367107) + 0.05 (-0.5) - 0.0095 (0.8660254)
  //     = 0.05 + 0.0375697 - 0.025 - 0.0082272 = 0.0543425
  //   h = 0.07 (0.8437663) + 0.05 (0.8660254) + 0.0095 (-0.5)
  //     = 0.0590636 + 0.0433013 - 0.00475 = 0.0976149
  //   F1's link 1 points along -x (-90 - 90 deg), F2's along +x (90 - 90), F3's along +y.
  {
    HandPose p;
    p.joints.spread_rad = 90 * kDeg;
    p.joints.proximal_rad = {60 * kDeg, 60 * kDeg, 60 * kDeg};
    const auto t = fingertips(hand, p);
    expect_near(t[0], Vec3(-0.025 - 0.0543425, 0, 0.0754 + 0.0976149), 2e-7);
    expect_near(t[1], Vec3(0.025 + 0.0543425, 0, 0.0754 + 0.0976149), 2e-7);
    expect_near(t[2], Vec3(0, 0.0543425, 0.0754 + 0.0976149), 2e-7);
  }
  // (3) spread 180, proximal 140 deg: a2 = 137.54, a3 = 140 + 46.6667 + 40 = 226.6667 deg.
  //   u = 0.05 + 0.07 (-0.7377488) + 0.05 (-0.6862416) - 0.0095 (-0.7273736)
  //     = 0.05 - 0.0516424 - 0.0343121 + 0.0069100 = -0.0290444
  //   h = 0.07 (0.6750753) + 0.05 (-0.7273736) + 0.0095 (-0.6862416)
  //     = 0.0472553 - 0.0363687 - 0.0065193 = 0.0043673
  //   The tips curl back over the palm: F1, F2 (link 1 now along +y) and F3 all at y = -0.0290444.
  {
    HandPose p;
    p.joints.spread_rad = 180 * kDeg;
    p.joints.proximal_rad = {140 * kDeg, 140 * kDeg, 140 * kDeg};
    const auto t = fingertips(hand, p);
    expect_near(t[0], Vec3(-0.025, -0.0290444, 0.0754 + 0.0043673), 2e-7);
    expect_near(t[1], Vec3(0.025, -0.0290444, 0.0754 + 0.0043673), 2e-7);
    expect_near(t[2], Vec3(0, -0.0290444, 0.0754 + 0.0043673), 2e-7);
  }
}

TEST(HandFile, FrankaHandReadsTheCitedDimensions) {
  const HandModel h = load_hand("franka-hand");
  ASSERT_EQ(h.kind, HandKind::kParallelJaw);
  EXPECT_EQ(h.fingers(), 2);
  EXPECT_NEAR(h.jaw.finger_joint_m, 0.0584, 1e-12);
  EXPECT_NEAR(h.jaw.pad_centre_m, 0.1034, 1e-12);
  EXPECT_NEAR(h.jaw.max_half_opening_m, 0.04, 1e-12);
  EXPECT_NEAR(h.jaw.finger_effort_n, 20, 1e-12);
  EXPECT_NEAR(h.jaw.finger_velocity_mps, 0.2, 1e-12);  // franka_description (session 8)
  EXPECT_NEAR(h.jaw.pad_half_m.z(), 0.010, 1e-12);
}

TEST(HandFile, LoadsAFileByPath) {
  const HandModel h = load_hand(hands_directory() + "/bh8-280.urdf");
  EXPECT_EQ(h.kind, HandKind::kBarrett);
}

class HandFileErrors : public ::testing::Test {
 protected:
  TempDir dir{"prehend_hand_file_"};
  std::string bh8() { return slurp(hands_directory() + "/bh8-280.urdf"); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string p = dir.path(name);
    std::ofstream(p) << text;
    return p;
  }
  void expect_error(const std::string& hand, const std::string& mentions) {
    try {
      (void)load_hand(hand);
      ADD_FAILURE() << hand << " loaded";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(mentions), std::string::npos) << e.what();
    }
  }
};

TEST_F(HandFileErrors, UnknownNameMissingJointAndMalformedFiles) {
  expect_error("bh9-999", "unknown hand 'bh9-999'");
  expect_error(dir.path("nowhere.urdf"), "cannot open");
  expect_error(write("junk.urdf", "<robot name='x'><link name='a'/><joint"), "not a valid URDF");
  // The distal joint of finger 2 removed: its link then has no parent, so drop both.
  std::string text = bh8();
  const std::regex distal2("<joint name=\"f2_distal\"[\\s\\S]*?</joint>");
  ASSERT_TRUE(std::regex_search(text, distal2));
  std::string no_joint = std::regex_replace(text, distal2, "");
  no_joint = std::regex_replace(no_joint, std::regex("<link name=\"f2_distal\">[\\s\\S]*?</link>"), "");
  no_joint = std::regex_replace(no_joint, std::regex("<joint name=\"f2_tip\"[\\s\\S]*?</joint>"), "");
  no_joint = std::regex_replace(no_joint, std::regex("<link name=\"f2_tip\">[\\s\\S]*?</link>"), "");
  expect_error(write("no_distal.urdf", no_joint), "joint 'f2_distal' missing");
  // A finger that differs from the others.
  std::string longer = text;
  const auto at = longer.find("<origin xyz=\"0.07 0 0\"", longer.find("f3_distal"));
  ASSERT_NE(at, std::string::npos);
  longer.replace(at, 22, "<origin xyz=\"0.08 0 0\"");
  expect_error(write("uneven.urdf", longer), "finger 3 differs");
  expect_error(write("other.urdf", "<robot name='arm'><link name='a'/></robot>"), "neither");
  // Session 8: the simulator closes the gripper at the file's finger speed, so it must be positive.
  std::string stopped = slurp(hands_directory() + "/franka-hand.urdf");
  const auto v = stopped.find("velocity=\"0.2\"", stopped.find("<joint name=\"left_finger\""));
  ASSERT_NE(v, std::string::npos);
  stopped.replace(v, 14, "velocity=\"0\"");
  expect_error(write("stopped.urdf", stopped), "joint 'left_finger': velocity must be positive");
  // Session 9 (fuzz_hand, tests/fuzz/crashes/hand/): TinyXML, under liburdfdom, read past the end
  // of its buffer on malformed UTF-8, so the text is checked before it is parsed. A comment with a
  // stray continuation byte and one with a lead byte cut off at the end of the file; a name in
  // well-formed UTF-8 still loads.
  std::string stray = text;
  stray.insert(stray.find("<robot"), "<!-- \x9d -->\n");
  expect_error(write("stray.urdf", stray), "is not UTF-8");
  expect_error(write("cut.urdf", text + "<!-- \xe2\x80"), "byte " + std::to_string(text.size() + 5) + " is not UTF-8");
  expect_error(write("nul.urdf", text + std::string(1, '\0')), "a NUL byte");
  std::string named = text;
  named.insert(named.find("<robot"), "<!-- Barrett\xe2\x80\x99s BH8 -->\n");
  EXPECT_EQ(load_hand(write("named.urdf", named)).kind, HandKind::kBarrett);
}

}  // namespace
}  // namespace prehend::robot
