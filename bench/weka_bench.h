// WEKA 3.6 beside our classifiers in the benchmarks (bench/learn_bench.cpp,
// bench/predict_bench.cpp): the counterpart of each registered classifier, and WEKA's own
// training time and scoring rate from a model it trained and saved once.
#pragma once

#include "support/weka.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace prehend::bench {

/// Our classifier name -> WEKA class and options (WEKA 3.6 defaults, the settings the
/// cross-check tests use).
inline const std::map<std::string, std::pair<std::string, std::vector<std::string>>>& weka_counterparts() {
  static const std::map<std::string, std::pair<std::string, std::vector<std::string>>> m = {
      {"random-forest", {"weka.classifiers.trees.RandomForest", {"-I", "100", "-K", "0", "-S", "1"}}},
      {"knn", {"weka.classifiers.lazy.IBk", {"-K", "1"}}},
      {"j48", {"weka.classifiers.trees.J48", {"-C", "0.25", "-M", "2"}}},
      {"nbtree", {"weka.classifiers.trees.NBTree", {}}},
      {"bayes-net", {"weka.classifiers.bayes.BayesNet", {}}},
      {"smo", {"weka.classifiers.functions.SMO", {"-M"}}},
      {"mlp", {"weka.classifiers.functions.MultilayerPerceptron", {"-L", "0.3", "-M", "0.2", "-N", "500"}}},
      // WEKA 3.6 has no XGBoost; the nearest kind is additive logistic regression (LogitBoost)
      // with as many depth-6 regression trees.
      {"xgboost", {"weka.classifiers.meta.LogitBoost",
                   {"-I", "100", "-W", "weka.classifiers.trees.REPTree", "--", "-L", "6"}}},
  };
  return m;
}

struct WekaFigures {
  double train_seconds = 0.0;  // WEKA's "Time taken to build model"
  double rows_per_s = 0.0;     // scoring from the saved model
};

/// Trains WEKA's counterpart of `kind` on `train_arff` once and saves it (-d), then times scoring
/// from the saved model (-l ... -p 0 -distribution) on `score_arff` (`score_rows` rows) and on
/// `one_arff` (one row): the difference is the per-row cost (ARFF parsing and the printed
/// prediction included; JVM start and model loading cancel). Best of two runs each. Nothing when
/// WEKA is missing, has no counterpart, or fails.
/// `options`, when given, replace the counterpart's default options (a model trained with other
/// settings than ours' defaults, such as the bundled booster).
inline std::optional<WekaFigures> weka_figures(const std::string& kind, const std::string& train_arff,
                                               const std::string& score_arff, double score_rows,
                                               const std::string& one_arff,
                                               const std::filesystem::path& dir,
                                               const std::vector<std::string>* options = nullptr) {
  const auto w = weka_counterparts().find(kind);
  if (w == weka_counterparts().end() || !test::weka::available()) return std::nullopt;
  const std::string model = (dir / (kind + std::to_string(options ? options->size() : 0) + ".model")).string();
  const std::vector<std::string>& weka_options = options ? *options : w->second.second;
  // WEKA's own options first: everything after a "--" belongs to a meta classifier's base.
  std::vector<std::string> train_args = {"-t", train_arff, "-d", model, "-no-cv"};
  train_args.insert(train_args.end(), weka_options.begin(), weka_options.end());
  // A failing WEKA run is said on stderr, so that a missing figure has a reason.
  auto failed = [&](const test::weka::RunResult& r) {
    std::fprintf(stderr, "WEKA %s failed (exit %d): %s\n", w->second.first.c_str(), r.exit_code,
                 r.err.substr(0, r.err.find('\n')).c_str());
    return std::nullopt;
  };
  const test::weka::RunResult trained = test::weka::run(w->second.first, train_args, dir);
  if (trained.exit_code != 0) return failed(trained);
  WekaFigures f;
  if (const auto at = trained.out.find("Time taken to build model:"); at != std::string::npos)
    f.train_seconds = std::stod(trained.out.substr(at + 26));
  auto score_seconds = [&](const std::string& arff) {
    double best = 1e300;
    for (int rep = 0; rep < 2; ++rep) {
      const auto r = test::weka::run(w->second.first, {"-l", model, "-T", arff, "-p", "0", "-distribution"}, dir);
      if (r.exit_code != 0) {
        failed(r);
        return -1.0;
      }
      best = std::min(best, r.wall_seconds);
    }
    return best;
  };
  const double big = score_seconds(score_arff), one = score_seconds(one_arff);
  if (big < 0 || one < 0 || big <= one) return std::nullopt;
  f.rows_per_s = (score_rows - 1) / (big - one);
  return f;
}

}  // namespace prehend::bench
