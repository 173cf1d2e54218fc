// Classifiers: training time and scoring throughput (rows/s, 1 and 2 threads) for every
// registered classifier, and WEKA 3.6's on the same SYNTHETIC data in the same run, as ratios
// (issue 5). Data: tests/learn/tree_data.h, 2400 training rows, 6 features.
// WEKA's training time is its own "Time taken to build model"; its scoring time is the wall
// time of `-p 0` from its saved model on 200 000 test rows minus that on one row (so the JVM
// start and model loading cancel; bench/weka_bench.h). Figures: docs/benchmarks.md.
#include "learn/tree_data.h"
#include "prehend/learn/classifier.h"
#include "support/weka.h"
#include "weka_bench.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <map>

namespace {

using namespace prehend;

const learn::Dataset& train_data() {
  static const learn::Dataset d = test::synthetic_grasps(2400, 11);
  return d;
}
const learn::Dataset& score_data() {
  static const learn::Dataset d = test::synthetic_grasps(200000, 12);
  return d;
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Ours: one fit (the state's iterations) and scoring of 200 000 rows on 1 and 2 threads, and
// WEKA's figures for the same classifier when it has one.
void BM_Classifier(benchmark::State& state, const std::string& name) {
  const learn::Dataset& train = train_data();
  const learn::Dataset& score = score_data();
  double fit_s = 0;
  std::unique_ptr<learn::Classifier> c;
  for (auto _ : state) {
    c = learn::make_classifier(name);
    const auto t0 = std::chrono::steady_clock::now();
    c->fit(train.X, train.y);
    fit_s = seconds(t0);
  }
  double rows_per_s[3] = {0, 0, 0};
  for (unsigned threads : {1u, 2u}) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(c->predict_proba(score.X, threads));
    rows_per_s[threads] = static_cast<double>(score.X.rows()) / seconds(t0);
  }
  state.counters["train_s"] = fit_s;
  state.counters["rows/s_1t"] = rows_per_s[1];
  state.counters["rows/s_2t"] = rows_per_s[2];
  static test::TempDir* dir = nullptr;
  if (!dir) {
    dir = new test::TempDir("prehend_learn_bench_");
    test::write_test_arff(dir->path("train.arff"), train);
    test::write_test_arff(dir->path("score.arff"), score);
    learn::Dataset one = score;
    one.X = score.X.topRows(1);
    one.y.resize(1);
    test::write_test_arff(dir->path("one.arff"), one);
  }
  const auto w = bench::weka_figures(name, dir->path("train.arff"), dir->path("score.arff"),
                                     static_cast<double>(score.X.rows()), dir->path("one.arff"),
                                     dir->dir());
  if (!w) return;
  state.counters["weka_train_s"] = w->train_seconds;
  state.counters["weka_rows/s"] = w->rows_per_s;
  state.counters["train_x_faster"] = w->train_seconds / std::max(1e-6, fit_s);
  state.counters["score_x_faster_1t"] = rows_per_s[1] / w->rows_per_s;
  state.counters["score_x_faster_2t"] = rows_per_s[2] / w->rows_per_s;
}

const int registered = [] {
  for (const std::string& name : learn::classifier_names())
    benchmark::RegisterBenchmark(("BM_Classifier/" + name).c_str(),
                                 [name](benchmark::State& s) { BM_Classifier(s, name); })
        ->Iterations(1)
        ->Unit(benchmark::kSecond);
  return 0;
}();

}  // namespace
