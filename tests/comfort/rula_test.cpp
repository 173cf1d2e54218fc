// RULA against the published tables (as copied into docs/comfort.md) and worked examples
// computed by hand from them.
#include "prehend/comfort/rula.h"
#include "prehend/error.h"

#include "support/test_support.h"

#include <gtest/gtest.h>

#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace prehend::comfort {
namespace {

// The three fenced tables of docs/comfort.md's RULA section, in order A, B, C.
std::vector<std::string> doc_tables() {
  const std::string doc = test::slurp(std::string(PREHEND_SOURCE_DIR) + "/docs/comfort.md");
  std::vector<std::string> blocks;
  const std::regex fence("```rula\\n([\\s\\S]*?)```");
  for (std::sregex_iterator it(doc.begin(), doc.end(), fence), end; it != end; ++it)
    blocks.push_back((*it)[1].str());
  return blocks;
}

// "1 2|2 2|..." -> numbers in order.
std::vector<int> numbers(const std::string& text) {
  std::vector<int> out;
  for (char c : text)
    if (c >= '0' && c <= '9') out.push_back(c - '0');
  return out;
}

TEST(Rula, TableAMatchesThePublishedTableEntryForEntry) {
  const auto tables = doc_tables();
  ASSERT_EQ(tables.size(), 3u) << "docs/comfort.md must hold tables A, B, C in ```rula fences";
  std::istringstream lines(tables[0]);
  std::string line;
  int ua = 0, checked = 0;
  const std::regex row("UA(\\d) LA1:(.*)LA2:(.*)LA3:(.*)");
  while (std::getline(lines, line)) {
    std::smatch m;
    if (!std::regex_search(line, m, row)) continue;
    ++ua;
    ASSERT_EQ(std::stoi(m[1].str()), ua);
    for (int la = 1; la <= 3; ++la) {
      const std::vector<int> v = numbers(m[la + 1].str());
      ASSERT_EQ(v.size(), 8u);
      for (int w = 1; w <= 4; ++w)
        for (int t = 1; t <= 2; ++t, ++checked)
          EXPECT_EQ(rula_table_a(ua, la, w, t), v[(w - 1) * 2 + (t - 1)]) << ua << la << w << t;
    }
  }
  EXPECT_EQ(checked, 6 * 3 * 4 * 2);
}

TEST(Rula, TableBMatchesThePublishedTableEntryForEntry) {
  const auto tables = doc_tables();
  ASSERT_EQ(tables.size(), 3u);
  const std::regex cell("N(\\d):([ 0-9|]+)");
  int checked = 0;
  for (std::sregex_iterator it(tables[1].begin(), tables[1].end(), cell), end; it != end; ++it) {
    const int neck = std::stoi((*it)[1].str());
    const std::vector<int> v = numbers((*it)[2].str());
    ASSERT_EQ(v.size(), 12u) << neck;
    for (int trunk = 1; trunk <= 6; ++trunk)
      for (int legs = 1; legs <= 2; ++legs, ++checked)
        EXPECT_EQ(rula_table_b(neck, trunk, legs), v[(trunk - 1) * 2 + legs - 1]) << neck << trunk << legs;
  }
  EXPECT_EQ(checked, 6 * 6 * 2);
}

TEST(Rula, TableCMatchesThePublishedTableAndSaturates) {
  const auto tables = doc_tables();
  ASSERT_EQ(tables.size(), 3u);
  const std::regex cell("(\\d): ((?:\\d ){6}\\d)");
  int checked = 0;
  for (std::sregex_iterator it(tables[2].begin(), tables[2].end(), cell), end; it != end; ++it) {
    const int c = std::stoi((*it)[1].str());
    const std::vector<int> v = numbers((*it)[2].str());
    ASSERT_EQ(v.size(), 7u) << c;
    for (int d = 1; d <= 7; ++d, ++checked) EXPECT_EQ(rula_table_c(c, d), v[d - 1]) << c << d;
  }
  EXPECT_EQ(checked, 8 * 7);
  EXPECT_EQ(rula_table_c(11, 9), rula_table_c(8, 7));  // 8+ and 7+ read as 8 and 7
  EXPECT_EQ(rula_table_c(12, 2), rula_table_c(8, 2));
  EXPECT_THROW(rula_table_a(7, 1, 1, 1), InternalError);
  EXPECT_THROW(rula_table_b(1, 0, 1), InternalError);
}

TEST(Rula, BodyPartBandsAtTheirEdges) {
  EXPECT_EQ(rula_upper_arm_score(-21, false, false, false), 2);
  EXPECT_EQ(rula_upper_arm_score(-20, false, false, false), 1);
  EXPECT_EQ(rula_upper_arm_score(20, false, false, false), 1);
  EXPECT_EQ(rula_upper_arm_score(21, false, false, false), 2);
  EXPECT_EQ(rula_upper_arm_score(45, false, false, false), 2);
  EXPECT_EQ(rula_upper_arm_score(46, false, false, false), 3);
  EXPECT_EQ(rula_upper_arm_score(89, false, false, false), 3);
  EXPECT_EQ(rula_upper_arm_score(90, false, false, false), 4);
  EXPECT_EQ(rula_upper_arm_score(100, true, true, false), 6);
  EXPECT_EQ(rula_upper_arm_score(0, false, false, true), 1);  // never below 1
  EXPECT_EQ(rula_upper_arm_score(30, false, true, true), 2);
  EXPECT_EQ(rula_lower_arm_score(59, false), 2);
  EXPECT_EQ(rula_lower_arm_score(60, false), 1);
  EXPECT_EQ(rula_lower_arm_score(100, false), 1);
  EXPECT_EQ(rula_lower_arm_score(101, true), 3);
  EXPECT_EQ(rula_wrist_score(3, false), 1);
  EXPECT_EQ(rula_wrist_score(-15, false), 2);
  EXPECT_EQ(rula_wrist_score(16, true), 4);
  EXPECT_EQ(rula_wrist_twist_score(true), 2);
  EXPECT_EQ(rula_neck_score(-5, false, false), 4);
  EXPECT_EQ(rula_neck_score(9, false, false), 1);
  EXPECT_EQ(rula_neck_score(10, false, false), 2);
  EXPECT_EQ(rula_neck_score(20, true, true), 5);
  EXPECT_EQ(rula_trunk_score(0, false, false), 1);
  EXPECT_EQ(rula_trunk_score(15, false, false), 2);
  EXPECT_EQ(rula_trunk_score(20, false, false), 3);
  EXPECT_EQ(rula_trunk_score(60, true, true), 6);
  EXPECT_EQ(rula_trunk_score(40, false, false, true), 1);
  EXPECT_EQ(rula_legs_score(false), 2);
  EXPECT_EQ(rula_force_score(1.9, true), 0);
  EXPECT_EQ(rula_force_score(2, false), 1);
  EXPECT_EQ(rula_force_score(10, true), 2);
  EXPECT_EQ(rula_force_score(10.5, false), 2);
  EXPECT_EQ(rula_force_score(10.5, true), 3);
  EXPECT_EQ(rula_force_score(0, false, true), 3);
  EXPECT_EQ(rula_muscle_score(true), 1);
}

// Worked example 1, by hand: upper arm 30 deg flexed (2) and abducted (+1) = 3; elbow 110 (2)
// across the midline (+1) = 3; wrist 10 deg (2) deviated (+1) = 3; twist near the end (2).
// Table A[3][3][3][2] = 5. Muscle +1 (static), force 5 kg static = 2: C = 8. Neck 15 (2)
// twisted (+1) = 3; trunk 30 (3) side-bent (+1) = 4; legs unsupported (2). Table B[3][4][2] = 6;
// D = 6 + 1 + 2 = 9 -> 7. Table C[8][7] = 7: action level 4.
TEST(Rula, WorkedExampleChangeNow) {
  RulaInput in;
  in.upper_arm_flexion_deg = 30;
  in.upper_arm_abducted = true;
  in.elbow_flexion_deg = 110;
  in.across_midline_or_out = true;
  in.wrist_flexion_deg = 10;
  in.wrist_deviated = true;
  in.twist_near_end = true;
  in.neck_flexion_deg = 15;
  in.neck_twisted = true;
  in.trunk_flexion_deg = 30;
  in.trunk_side_bent = true;
  in.legs_supported = false;
  in.static_or_repeated = true;
  in.load_kg = 5;
  const RulaResult r = rula(in);
  EXPECT_EQ(r.upper_arm, 3);
  EXPECT_EQ(r.lower_arm, 3);
  EXPECT_EQ(r.wrist, 3);
  EXPECT_EQ(r.twist, 2);
  EXPECT_EQ(r.score_a, 5);
  EXPECT_EQ(r.neck, 3);
  EXPECT_EQ(r.trunk, 4);
  EXPECT_EQ(r.legs, 2);
  EXPECT_EQ(r.score_b, 6);
  EXPECT_EQ(r.muscle, 1);
  EXPECT_EQ(r.force, 2);
  EXPECT_EQ(r.score_c, 8);
  EXPECT_EQ(r.score_d, 9);
  EXPECT_EQ(r.grand, 7);
  EXPECT_EQ(r.action_level, 4);
}

// Worked example 2: upper arm 50 deg (3), elbow 40 (2), wrist 10 deg (2), twist mid (1):
// Table A[3][2][2][1] = 4. Neck 25 (3), trunk 10 (2), legs supported (1): Table B[3][2][1] = 3.
// Muscle 0, force 3 kg intermittent = 1: C = 5, D = 4. Table C[5][4] = 5: action level 3.
TEST(Rula, WorkedExampleChangeSoon) {
  RulaInput in;
  in.upper_arm_flexion_deg = 50;
  in.elbow_flexion_deg = 40;
  in.wrist_flexion_deg = -10;
  in.neck_flexion_deg = 25;
  in.trunk_flexion_deg = 10;
  in.load_kg = 3;
  const RulaResult r = rula(in);
  EXPECT_EQ(r.score_a, 4);
  EXPECT_EQ(r.score_b, 3);
  EXPECT_EQ(r.score_c, 5);
  EXPECT_EQ(r.score_d, 4);
  EXPECT_EQ(r.grand, 5);
  EXPECT_EQ(r.action_level, 3);
}

// Worked example 3: everything relaxed, 1 kg: A = 1, B = Table B[1][1][1] = 1, C = D = 1,
// grand 1 (acceptable). With 12 kg held statically: force 3, muscle 1: C = D = 5 -> Table
// C[5][5] = 6.
TEST(Rula, WorkedExampleAcceptableThenHeavy) {
  RulaInput in;
  in.upper_arm_flexion_deg = 10;
  in.elbow_flexion_deg = 80;
  in.neck_flexion_deg = 5;
  in.load_kg = 1;
  RulaResult r = rula(in);
  EXPECT_EQ(r.score_a, 1);
  EXPECT_EQ(r.score_b, 1);
  EXPECT_EQ(r.grand, 1);
  EXPECT_EQ(r.action_level, 1);
  in.load_kg = 12;
  in.static_or_repeated = true;
  r = rula(in);
  EXPECT_EQ(r.score_c, 5);
  EXPECT_EQ(r.score_d, 5);
  EXPECT_EQ(r.grand, 6);
}

}  // namespace
}  // namespace prehend::comfort
