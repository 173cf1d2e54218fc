// Class-1 metrics, ROC AUC, reliability curves, and the splits the protocols use.
#include "prehend/error.h"
#include "prehend/learn/evaluate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>

namespace prehend::learn {

Confusion confusion_at(std::span<const int> y, std::span<const double> p, double threshold) {
  PREHEND_CHECK(y.size() == p.size(), "labels and probabilities differ in length");
  Confusion c;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const bool predicted = p[i] > threshold;
    if (y[i] == 1) (predicted ? c.tp : c.fn)++;
    else (predicted ? c.fp : c.tn)++;
  }
  return c;
}

double roc_auc(std::span<const int> y, std::span<const double> p) {
  PREHEND_CHECK(y.size() == p.size(), "labels and probabilities differ in length");
  std::vector<std::size_t> order(y.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  // Mid-ranks over ties; AUC = (R1 - n1 (n1 + 1) / 2) / (n1 n0).
  double rank_sum = 0;
  std::int64_t n1 = 0;
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j < order.size() && p[order[j]] == p[order[i]]) ++j;
    const double mid = 0.5 * (static_cast<double>(i + 1) + static_cast<double>(j));
    for (std::size_t k = i; k < j; ++k)
      if (y[order[k]] == 1) {
        rank_sum += mid;
        ++n1;
      }
    i = j;
  }
  const auto n0 = static_cast<std::int64_t>(y.size()) - n1;
  if (n1 == 0 || n0 == 0) return std::numeric_limits<double>::quiet_NaN();
  return (rank_sum - 0.5 * static_cast<double>(n1) * static_cast<double>(n1 + 1)) /
         (static_cast<double>(n1) * static_cast<double>(n0));
}

BinaryMetrics binary_metrics(std::span<const int> y, std::span<const double> p, double threshold) {
  BinaryMetrics m;
  m.confusion = confusion_at(y, p, threshold);
  const Confusion& c = m.confusion;
  m.rows = static_cast<std::int64_t>(y.size());
  m.precision = c.tp + c.fp > 0 ? static_cast<double>(c.tp) / static_cast<double>(c.tp + c.fp) : 0.0;
  m.recall = c.tp + c.fn > 0 ? static_cast<double>(c.tp) / static_cast<double>(c.tp + c.fn) : 0.0;
  m.f1 = m.precision + m.recall > 0 ? 2 * m.precision * m.recall / (m.precision + m.recall) : 0.0;
  m.accuracy = m.rows > 0 ? static_cast<double>(c.tp + c.tn) / static_cast<double>(m.rows) : 0.0;
  m.auc = roc_auc(y, p);
  return m;
}

std::vector<ReliabilityBin> reliability_curve(std::span<const int> y, std::span<const double> p,
                                              int bins) {
  PREHEND_CHECK(y.size() == p.size(), "labels and probabilities differ in length");
  PREHEND_CHECK(bins >= 1, "at least one bin");
  std::vector<ReliabilityBin> out(bins);
  std::vector<double> sum_p(bins, 0.0), ones(bins, 0.0);
  for (int b = 0; b < bins; ++b) {
    out[b].lo = static_cast<double>(b) / bins;
    out[b].hi = static_cast<double>(b + 1) / bins;
  }
  for (std::size_t i = 0; i < y.size(); ++i) {
    const int b = std::clamp(static_cast<int>(p[i] * bins), 0, bins - 1);
    out[b].count++;
    sum_p[b] += p[i];
    ones[b] += y[i];
  }
  for (int b = 0; b < bins; ++b)
    if (out[b].count > 0) {
      out[b].mean_predicted = sum_p[b] / static_cast<double>(out[b].count);
      out[b].observed = ones[b] / static_cast<double>(out[b].count);
    }
  return out;
}

Dataset subset(const Dataset& d, std::span<const std::size_t> rows) {
  Dataset out;
  out.feature_names = d.feature_names;
  out.X.resize(static_cast<Eigen::Index>(rows.size()), d.X.cols());
  out.y.reserve(rows.size());
  const bool groups = d.group.size() == d.y.size() && !d.group.empty();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    out.X.row(static_cast<Eigen::Index>(i)) = d.X.row(static_cast<Eigen::Index>(rows[i]));
    out.y.push_back(d.y[rows[i]]);
    if (groups) out.group.push_back(d.group[rows[i]]);
  }
  return out;
}

namespace {
template <class T>
void shuffle(std::vector<T>& v, geometry::Random& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.index(i)]);
}
}  // namespace

std::pair<std::vector<std::size_t>, std::vector<std::size_t>> random_split(std::size_t n,
                                                                           double test_fraction,
                                                                           geometry::Random& rng) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  shuffle(order, rng);
  const auto test_n = static_cast<std::size_t>(std::llround(test_fraction * static_cast<double>(n)));
  std::vector<std::size_t> test(order.begin(), order.begin() + std::min(test_n, n));
  std::vector<std::size_t> train(order.begin() + std::min(test_n, n), order.end());
  std::sort(train.begin(), train.end());
  std::sort(test.begin(), test.end());
  return {train, test};
}

std::pair<std::vector<std::size_t>, std::vector<std::size_t>> group_split(const Dataset& d,
                                                                          double test_fraction,
                                                                          geometry::Random& rng) {
  if (d.group.size() != d.y.size() || d.group.empty())
    throw InputError("by-object", "the rows carry no object (group) ids");
  std::vector<std::int64_t> groups(std::set<std::int64_t>(d.group.begin(), d.group.end()).size());
  {
    const std::set<std::int64_t> s(d.group.begin(), d.group.end());
    std::copy(s.begin(), s.end(), groups.begin());
  }
  if (groups.size() < 2) throw InputError("by-object", "needs labels on at least two objects");
  shuffle(groups, rng);
  const auto test_groups = std::clamp<std::size_t>(
      static_cast<std::size_t>(std::llround(test_fraction * static_cast<double>(groups.size()))), 1,
      groups.size() - 1);
  const std::set<std::int64_t> test_set(groups.begin(), groups.begin() + test_groups);
  std::pair<std::vector<std::size_t>, std::vector<std::size_t>> out;
  for (std::size_t i = 0; i < d.group.size(); ++i)
    (test_set.count(d.group[i]) ? out.second : out.first).push_back(i);
  return out;
}

std::vector<int> stratified_folds(std::span<const int> y, int folds, geometry::Random& rng) {
  PREHEND_CHECK(folds >= 2, "at least two folds");
  std::vector<int> fold(y.size(), 0);
  std::size_t offset = 0;  // class 1 is dealt on from where class 0 stopped
  for (int cls = 0; cls <= 1; ++cls) {
    std::vector<std::size_t> rows;
    for (std::size_t i = 0; i < y.size(); ++i)
      if (y[i] == cls) rows.push_back(i);
    shuffle(rows, rng);
    for (std::size_t k = 0; k < rows.size(); ++k)
      fold[rows[k]] = static_cast<int>((k + offset) % static_cast<std::size_t>(folds));
    offset = (rows.size() + offset) % static_cast<std::size_t>(folds);
  }
  return fold;
}

}  // namespace prehend::learn
