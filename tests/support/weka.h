// A small runner for WEKA 3.6 (Debian's `weka` package, the seed's own toolkit), for tests and
// benchmarks that cross-check our classifiers against WEKA's on the same ARFF files:
//   weka::evaluate(...)      -> per-class TP/FP rate, precision, recall, F1, ROC area, the
//                               confusion matrix and the build time of the test-set evaluation
//                               (`-t train.arff -T test.arff -i`), plus the raw output (J48's
//                               tree size is parsed from it);
//   weka::probabilities(...) -> P(class "1") for every test row (`-p 0 -distribution`).
// The ARFF class attribute must be the last one and nominal {0,1} (data::write_arff writes it so).
// One JVM start costs about 0.5 s: callers should keep the number of calls modest.
#pragma once

#include "support/test_support.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace prehend::test::weka {

inline const char* kWekaJar = "/usr/share/java/weka.jar";

/// True when java and weka.jar are installed (scripts/install-deps installs both).
inline bool available() {
  return std::filesystem::exists(kWekaJar) && std::system("java -version >/dev/null 2>&1") == 0;
}

/// One row of WEKA's "Detailed Accuracy By Class" table; NaN where WEKA prints "?".
struct ClassStats {
  double tp_rate = std::numeric_limits<double>::quiet_NaN();
  double fp_rate = std::numeric_limits<double>::quiet_NaN();
  double precision = std::numeric_limits<double>::quiet_NaN();
  double recall = std::numeric_limits<double>::quiet_NaN();
  double f_measure = std::numeric_limits<double>::quiet_NaN();
  double roc_area = std::numeric_limits<double>::quiet_NaN();
};

struct Evaluation {
  ClassStats class0, class1;          // on the test set
  long long confusion[2][2] = {};     // [actual][predicted], test set
  double build_seconds = 0.0;         // WEKA's "Time taken to build model"
  double wall_seconds = 0.0;          // the whole java run, JVM start included
  std::optional<int> tree_size;       // "Size of the tree" (J48, REPTree ...), when printed
  std::optional<int> leaves;          // "Number of Leaves"
  std::string output;                 // WEKA's stdout
};

struct RunResult {
  int exit_code = -1;
  std::string out, err;
  double wall_seconds = 0.0;
};

/// Runs `java -Xmx1g -cp weka.jar <classifier> <args...>` through run_command (a timeout,
/// output captured through files in `scratch_dir`), timing the whole run.
inline RunResult run(const std::string& classifier, const std::vector<std::string>& args,
                     const std::filesystem::path& scratch_dir, int timeout_seconds = 600) {
  std::vector<std::string> full = {"java", "-Xmx1g", "-cp", kWekaJar, classifier};
  full.insert(full.end(), args.begin(), args.end());
  const auto t0 = std::chrono::steady_clock::now();
  CommandResult r = run_command(full, scratch_dir, timeout_seconds);
  RunResult result;
  result.exit_code = r.exit_code;
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.out = std::move(r.out);
  result.err = std::move(r.err);
  return result;
}

namespace detail {

inline double number(const std::string& token) {
  if (token == "?" || token.empty()) return std::numeric_limits<double>::quiet_NaN();
  return std::stod(token);
}

inline std::string section_after(const std::string& text, const std::string& marker) {
  const auto at = text.find(marker);
  if (at == std::string::npos) return {};
  return text.substr(at + marker.size());
}

inline std::optional<int> int_after(const std::string& text, const std::string& label) {
  const auto at = text.find(label);
  if (at == std::string::npos) return std::nullopt;
  std::istringstream in(text.substr(at + label.size()));
  int v = 0;
  if (!(in >> v)) return std::nullopt;
  return v;
}

}  // namespace detail

/// Trains `classifier` (e.g. "weka.classifiers.trees.J48") with `options` on `train_arff` and
/// evaluates it on `test_arff`. Throws std::runtime_error when WEKA fails or prints something
/// this parser does not understand (the message holds WEKA's stderr).
inline Evaluation evaluate(const std::string& classifier, const std::vector<std::string>& options,
                           const std::string& train_arff, const std::string& test_arff,
                           const std::filesystem::path& scratch_dir) {
  std::vector<std::string> args = options;
  for (const char* a : {"-t", train_arff.c_str(), "-T", test_arff.c_str(), "-i"}) args.push_back(a);
  const RunResult r = run(classifier, args, scratch_dir);
  if (r.exit_code != 0)
    throw std::runtime_error("WEKA " + classifier + " failed (exit " +
                             std::to_string(r.exit_code) + "): " + r.err.substr(0, 2000));
  Evaluation e;
  e.output = r.out;
  e.wall_seconds = r.wall_seconds;
  e.tree_size = detail::int_after(r.out, "Size of the tree :");
  e.leaves = detail::int_after(r.out, "Number of Leaves  :");
  if (const auto at = r.out.find("Time taken to build model:"); at != std::string::npos)
    e.build_seconds = std::stod(r.out.substr(at + 26));
  const std::string test = detail::section_after(r.out, "=== Error on test data ===");
  const std::string detail_table = detail::section_after(test, "=== Detailed Accuracy By Class ===");
  if (detail_table.empty())
    throw std::runtime_error("WEKA " + classifier + ": no test-set class table in its output");
  std::istringstream lines(detail_table);
  int found = 0;
  for (std::string line; std::getline(lines, line) && found < 2;) {
    std::istringstream in(line);
    std::vector<std::string> tok;
    for (std::string t; in >> t;) tok.push_back(t);
    // TP FP Precision Recall F ROC Class
    if (tok.size() != 7 || (tok[6] != "0" && tok[6] != "1")) continue;
    ClassStats s;
    s.tp_rate = detail::number(tok[0]);
    s.fp_rate = detail::number(tok[1]);
    s.precision = detail::number(tok[2]);
    s.recall = detail::number(tok[3]);
    s.f_measure = detail::number(tok[4]);
    s.roc_area = detail::number(tok[5]);
    (tok[6] == "1" ? e.class1 : e.class0) = s;
    ++found;
  }
  if (found != 2) throw std::runtime_error("WEKA " + classifier + ": class table not understood");
  const std::string confusion = detail::section_after(test, "=== Confusion Matrix ===");
  std::istringstream cm(confusion);
  int rows = 0;
  for (std::string line; std::getline(cm, line) && rows < 2;) {
    if (line.find('|') == std::string::npos) continue;
    std::istringstream in(line);
    long long a = 0, b = 0;
    if (in >> a >> b) {
      e.confusion[rows][0] = a;
      e.confusion[rows][1] = b;
      ++rows;
    }
  }
  if (rows != 2) throw std::runtime_error("WEKA " + classifier + ": confusion matrix not understood");
  return e;
}

/// P(class "1") for every row of `test_arff`, in file order, from WEKA's `-p 0 -distribution`.
inline std::vector<double> probabilities(const std::string& classifier,
                                         const std::vector<std::string>& options,
                                         const std::string& train_arff,
                                         const std::string& test_arff,
                                         const std::filesystem::path& scratch_dir,
                                         double* wall_seconds = nullptr) {
  std::vector<std::string> args = options;
  for (const char* a : {"-t", train_arff.c_str(), "-T", test_arff.c_str(), "-p", "0", "-distribution"})
    args.push_back(a);
  const RunResult r = run(classifier, args, scratch_dir);
  if (r.exit_code != 0)
    throw std::runtime_error("WEKA " + classifier + " failed (exit " +
                             std::to_string(r.exit_code) + "): " + r.err.substr(0, 2000));
  if (wall_seconds) *wall_seconds = r.wall_seconds;
  std::vector<double> p1;
  std::istringstream lines(detail::section_after(r.out, "=== Predictions on test data ==="));
  for (std::string line; std::getline(lines, line);) {
    // " 3   1:0   2:1   +   0.086,*0.914 ": the distribution is the last token.
    std::istringstream in(line);
    std::vector<std::string> tok;
    for (std::string t; in >> t;) tok.push_back(t);
    if (tok.size() < 4 || tok[0] == "inst#") continue;
    std::string dist = tok.back();
    const auto comma = dist.find(',');
    if (comma == std::string::npos) continue;
    std::string second = dist.substr(comma + 1);
    if (!second.empty() && second[0] == '*') second.erase(0, 1);
    p1.push_back(std::stod(second));
  }
  return p1;
}

}  // namespace prehend::test::weka
