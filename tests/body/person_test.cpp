#include "prehend/body/person.h"

#include "prehend/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace prehend::body {
namespace {

TEST(Person, PercentilesReproduceTheAnsurTable) {
  const Person m50 = person_at_percentile(Sex::Male, 50);
  EXPECT_NEAR(m50.stature_m, 1.755, 1e-9);
  EXPECT_NEAR(m50.shoulder_breadth_m, 0.415, 1e-9);
  const Person f5 = person_at_percentile(Sex::Female, 5);
  EXPECT_NEAR(f5.stature_m, 1.626 - (1.740 - 1.525) / 2, 1e-6);  // symmetric: P50 -/+ half the P5..P95 span
  EXPECT_NEAR(f5.upper_arm_m, 0.2825, 1e-4);
  const Person m95 = person_at_percentile(Sex::Male, 95);
  EXPECT_NEAR(m95.forearm_to_grip_m, 0.349 + (0.379 - 0.320) / 2, 1e-6);
  EXPECT_NEAR(reach_m(m50), 0.335 + 0.349, 1e-12);
}

TEST(Person, NamesParseAndBadNamesAreInputErrors) {
  EXPECT_NEAR(person_from_name("female-p50").stature_m, 1.626, 1e-9);
  EXPECT_EQ(person_from_name("male-p95").sex, Sex::Male);
  for (const char* bad : {"", "male", "male-p", "male-p0", "male-p100", "alien-p50", "male-p5x"})
    EXPECT_THROW(person_from_name(bad), InputError) << bad;
  EXPECT_THROW(person_at_percentile(Sex::Male, 0), InputError);
}

TEST(Person, PopulationMatchesTheTableAndIsSeeded) {
  geometry::Random rng(7), again(7);
  std::vector<double> men;
  for (int i = 0; i < 20000; ++i) {
    const Person p = draw_person(rng);
    const Person q = draw_person(again);
    ASSERT_EQ(p.stature_m, q.stature_m);
    if (p.sex == Sex::Male) men.push_back(p.stature_m);
    ASSERT_GT(p.shoulder_height_m, p.wrist_height_m);
  }
  double mean = 0;
  for (double s : men) mean += s;
  mean /= men.size();
  EXPECT_NEAR(mean, 1.755, 0.003);
  EXPECT_NEAR(men.size() / 20000.0, 0.5, 0.02);
}

}  // namespace
}  // namespace prehend::body
