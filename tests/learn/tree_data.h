// Test data for the J48, NBTree and Bayes Net tests: a deterministic SYNTHETIC binary problem
// with six numeric features (shaped loosely like seed 000's f1..f6: one strong feature, an
// interaction, a periodic effect, two noise columns, 8 % label noise), and an ARFF writer whose
// numbers WEKA reads back bit for bit (17 significant digits).
#pragma once

#include "prehend/geometry/random.h"
#include "prehend/learn/classifier.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <cstdio>
#include <fstream>
#include <string>

namespace prehend::test {

inline learn::Dataset synthetic_grasps(int rows, std::uint64_t seed) {
  geometry::Random rng(seed);
  learn::Dataset d;
  d.X.resize(rows, 6);
  d.y.resize(rows);
  d.feature_names = {"f1", "f2", "f3", "f4", "f5", "f6"};
  for (int r = 0; r < rows; ++r) {
    const double f1 = rng.uniform(0.0, 1.0);
    const double f2 = rng.uniform(0.0, 1.0);
    const double f3 = rng.normal() * 0.3 + 0.5;
    const double f4 = rng.uniform(0.0, 1.0);
    const double f5 = std::pow(rng.uniform(), 1.5);
    const double f6 = rng.normal();
    const double score = 7.0 * (0.35 - f5) + 6.0 * (f1 - 0.5) * (f2 - 0.5) + 1.5 * std::sin(6.0 * f3) +
                         0.8 * (f4 > 0.7 ? 1.0 : -0.3);
    const double p = 1.0 / (1.0 + std::exp(-2.0 * score));
    int label = rng.uniform() < p ? 1 : 0;
    if (rng.uniform() < 0.08) label = 1 - label;
    d.X.row(r) << f1, f2, f3, f4, f5, f6;
    d.y[r] = label;
  }
  return d;
}

/// Writes `d` as ARFF: numeric f1..f6, then `class {0,1}` last.
inline void write_test_arff(const std::string& path, const learn::Dataset& d) {
  std::ofstream out(path);
  out << "@relation synthetic_grasps\n";
  for (Eigen::Index c = 0; c < d.X.cols(); ++c)  // unnamed columns are f1, f2, ...
    out << "@attribute "
        << (static_cast<std::size_t>(c) < d.feature_names.size() ? d.feature_names[c]
                                                                  : "f" + std::to_string(c + 1))
        << " numeric\n";
  out << "@attribute class {0,1}\n@data\n";
  char buf[64];
  for (Eigen::Index r = 0; r < d.X.rows(); ++r) {
    for (Eigen::Index c = 0; c < d.X.cols(); ++c) {
      std::snprintf(buf, sizeof buf, "%.17g,", d.X(r, c));
      out << buf;
    }
    out << d.y[r] << '\n';
  }
}

/// Precision, recall and F1 of class 1 at threshold 0.5 (WEKA predicts the larger probability;
/// at exactly 0.5 it predicts class 0, as here).
struct ClassScores {
  double precision = 0, recall = 0, f1 = 0;
};
inline ClassScores scores_of_good(const std::vector<double>& p, const std::vector<int>& y) {
  double tp = 0, fp = 0, fn = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool pred = p[i] > 0.5;
    tp += pred && y[i] == 1;
    fp += pred && y[i] == 0;
    fn += !pred && y[i] == 1;
  }
  ClassScores s;
  s.precision = tp + fp > 0 ? tp / (tp + fp) : 0;
  s.recall = tp + fn > 0 ? tp / (tp + fn) : 0;
  s.f1 = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0;
  return s;
}

/// ROC AUC of scores `p` for labels `y` (ties count one half), by ranks.
inline double auc_of(const std::vector<double>& p, const std::vector<int>& y) {
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  double rank_sum = 0, positives = 0;
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j < order.size() && p[order[j]] == p[order[i]]) ++j;
    const double mid_rank = (i + j + 1) / 2.0;  // ranks i+1 .. j
    for (std::size_t k = i; k < j; ++k)
      if (y[order[k]] == 1) {
        rank_sum += mid_rank;
        positives += 1;
      }
    i = j;
  }
  const double negatives = static_cast<double>(p.size()) - positives;
  return (rank_sum - positives * (positives + 1) / 2) / (positives * negatives);
}

}  // namespace prehend::test
