#include "prehend/geometry/random.h"

#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>

namespace prehend::geometry {
namespace {

TEST(Random, SameSeedSameSequenceOtherSeedDiffers) {
  Random a(1), b(1), c(2);
  int same = 0;
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform();
    EXPECT_EQ(x, b.uniform());
    same += x == c.uniform();
  }
  EXPECT_EQ(same, 0);
  EXPECT_EQ(a.index(1000), b.index(1000));
  EXPECT_EQ(a.normal(), b.normal());
}

// std::mt19937_64's 10000th output for the default seed is fixed by the C++ standard
// ([rand.predef]); our draws are built from it, so this pins cross-platform reproducibility.
TEST(Random, EngineIsTheStandardMersenneTwister) {
  Random r(5489u);
  std::uint64_t x = 0;
  for (int i = 0; i < 10000; ++i) x = r.bits();
  EXPECT_EQ(x, 9981545732273789042ull);
}

TEST(Random, UniformRange) {
  Random r(3);
  for (int i = 0; i < 10000; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    const double v = r.uniform(-2.0, 5.0);
    ASSERT_GE(v, -2.0);
    ASSERT_LT(v, 5.0);
  }
}

// index(n) is uniform on [0, n): chi-square over the n bins, for n small, odd, and a large
// n = 3 * 2^62 where a plain modulo would give the first 2^62 values twice the probability
// (tested through the top quarter of the range).
TEST(Random, IndexIsUniform) {
  Random r(12);
  for (std::uint64_t n : {1ull, 2ull, 7ull, 100ull}) {
    std::vector<double> counts(n, 0.0);
    const int draws = 20000 * static_cast<int>(n);
    for (int i = 0; i < draws; ++i) {
      const std::uint64_t k = r.index(n);
      ASSERT_LT(k, n);
      counts[k] += 1;
    }
    if (n == 1) continue;
    double stat = 0;
    for (double c : counts) stat += (c - 20000) * (c - 20000) / 20000;
    EXPECT_LT(stat, test::chi_square_quantile(static_cast<double>(n - 1), test::kZ999)) << n;
  }
  const std::uint64_t n = 3ull << 62;
  std::array<double, 3> thirds{};
  for (int i = 0; i < 30000; ++i) thirds[r.index(n) / (1ull << 62)] += 1;
  double stat = 0;
  for (double c : thirds) stat += (c - 10000) * (c - 10000) / 10000;
  EXPECT_LT(stat, test::chi_square_quantile(2, test::kZ999));
}

// Standard normal: mean 0, variance 1, P(|x| < 1) = 0.6827, within a few standard errors.
TEST(Random, NormalMoments) {
  Random r(9);
  const int n = 200000;
  double sum = 0, sq = 0, within = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sq += x * x;
    within += std::abs(x) < 1.0;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(sq / n - mean * mean, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(within / n, 0.682689, 5.0 * std::sqrt(0.6827 * 0.3173 / n));
}

}  // namespace
}  // namespace prehend::geometry
