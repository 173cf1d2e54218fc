// The set-up the WEKA 3.6 cross-checks share (issue 5, weka_*_crosscheck_test.cpp).
// Their data: the bundled
// SYNTHETIC crowd (data/synthetic/crowd.db, docs/annotator.md: simulated annotators' labels on
// synthetic objects) exported by `prehend db export --format arff`, split by row 80/20 with a
// fixed seed into train.arff and test.arff. WEKA reads the two files; ours reads the same two
// files back with read_export_arff, so both sides see the same rows and the same numbers (the
// export writes shortest round-trip doubles, which std::from_chars reads back bit for bit).
#pragma once

#include "prehend/geometry/random.h"
#include "prehend/learn/classifier.h"
#include "prehend/learn/evaluate.h"
#include "support/test_support.h"
#include "support/weka.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace prehend::test {

/// The lines of an ARFF file as `prehend db export` writes it: everything up to and including
/// "@data", then one line per row.
struct ArffLines {
  std::string header;
  std::vector<std::string> rows;
};

inline ArffLines split_arff(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  ArffLines a;
  bool data = false;
  for (std::string line; std::getline(in, line);) {
    if (data) {
      if (!line.empty()) a.rows.push_back(line);
    } else {
      a.header += line + "\n";
      data = line == "@data";
    }
  }
  if (!data) throw std::runtime_error(path + ": no @data line");
  return a;
}

/// Reads an ARFF file of the export's shape (numeric f1..f6, then `class {0,1}`) into a Dataset.
/// Throws std::runtime_error on anything else.
inline learn::Dataset read_export_arff(const std::string& path) {
  const ArffLines a = split_arff(path);
  learn::Dataset d;
  std::istringstream header(a.header);
  for (std::string line; std::getline(header, line);) {
    if (line.rfind("@attribute ", 0) != 0) continue;
    std::istringstream in(line.substr(11));
    std::string name, type;
    in >> name >> type;
    if (name == "class") {
      if (type != "{0,1}") throw std::runtime_error(path + ": class is not {0,1}");
    } else {
      if (type != "numeric") throw std::runtime_error(path + ": " + name + " is not numeric");
      d.feature_names.push_back(name);
    }
  }
  const auto cols = static_cast<Eigen::Index>(d.feature_names.size());
  if (cols == 0) throw std::runtime_error(path + ": no numeric attributes");
  d.X.resize(static_cast<Eigen::Index>(a.rows.size()), cols);
  d.y.resize(a.rows.size());
  for (std::size_t r = 0; r < a.rows.size(); ++r) {
    const std::string& line = a.rows[r];
    const char* p = line.data();
    const char* end = line.data() + line.size();
    for (Eigen::Index c = 0; c < cols; ++c) {
      double v = 0;
      const auto res = std::from_chars(p, end, v);
      if (res.ec != std::errc() || res.ptr == end || *res.ptr != ',')
        throw std::runtime_error(path + ": bad number in row " + std::to_string(r + 1));
      d.X(static_cast<Eigen::Index>(r), c) = v;
      p = res.ptr + 1;
    }
    const std::string label(p, end);
    if (label != "0" && label != "1")
      throw std::runtime_error(path + ": bad class in row " + std::to_string(r + 1));
    d.y[r] = label == "1" ? 1 : 0;
  }
  return d;
}

struct CrowdSplit {
  std::string train_arff, test_arff;  // the files both sides read
  learn::Dataset train, test;         // ours, read back from those files
  std::size_t exported_rows = 0;      // rows of the whole export
};

/// Exports the bundled synthetic crowd (a copy of it in `dir`, so the bundled file is never
/// opened for writing) with the built `prehend db export --format arff`, splits its rows 80/20
/// with `learn::random_split` and geometry::Random(`seed`) (rows keep the export's order on
/// each side) and writes train.arff and test.arff into `dir`.
inline CrowdSplit export_crowd_split(const TempDir& dir, std::uint64_t seed) {
  const std::filesystem::path bundled =
      std::filesystem::path(PREHEND_SOURCE_DIR) / "data" / "synthetic" / "crowd.db";
  std::filesystem::copy_file(bundled, dir.path("crowd.db"),
                             std::filesystem::copy_options::overwrite_existing);
  const CommandResult r = run_command({PREHEND_BIN, "db", "export", "--format", "arff", "--out",
                                       dir.path("crowd.arff"), dir.path("crowd.db")},
                                      dir.dir());
  if (r.exit_code != 0)
    throw std::runtime_error("prehend db export failed (exit " + std::to_string(r.exit_code) +
                             "): " + r.err);
  const ArffLines all = split_arff(dir.path("crowd.arff"));
  geometry::Random rng(seed);
  const auto [train_rows, test_rows] = learn::random_split(all.rows.size(), 0.2, rng);
  CrowdSplit s;
  s.exported_rows = all.rows.size();
  s.train_arff = dir.path("train.arff");
  s.test_arff = dir.path("test.arff");
  auto write = [&](const std::string& path, const std::vector<std::size_t>& rows) {
    std::ofstream out(path);
    out << all.header;
    for (std::size_t i : rows) out << all.rows[i] << "\n";
    if (!out) throw std::runtime_error(path + ": cannot write");
  };
  write(s.train_arff, train_rows);
  write(s.test_arff, test_rows);
  s.train = read_export_arff(s.train_arff);
  s.test = read_export_arff(s.test_arff);
  return s;
}

/// The fixture of both cross-check suites: the crowd is exported and split once per process
/// (seed 1) into one scratch folder, and `compare` trains ours on train.arff's rows, runs WEKA on
/// the two files, prints both sides' class-1 scores and checks the F1 difference.
class WekaCrosscheck : public ::testing::Test {
 protected:
  static constexpr std::uint64_t kSplitSeed = 1;

  static const TempDir& scratch() {
    static const TempDir dir("weka_crosscheck_");
    return dir;
  }
  /// Throws (failing the calling test with the reason) when the export fails.
  static const CrowdSplit& crowd() {
    static const CrowdSplit split = export_crowd_split(scratch(), kSplitSeed);
    return split;
  }

  static weka::Evaluation compare(learn::Classifier& ours, const std::string& weka_class,
                                  const std::vector<std::string>& weka_options) {
    const CrowdSplit& d = crowd();
    ours.fit(d.train.X, d.train.y);
    const learn::BinaryMetrics m = learn::binary_metrics(d.test.y, ours.predict_proba(d.test.X));
    const weka::Evaluation w =
        weka::evaluate(weka_class, weka_options, d.train_arff, d.test_arff, scratch().dir());
    std::printf("[crosscheck] %s: ours P %.4f R %.4f F1 %.4f AUC %.4f | WEKA P %.4f R %.4f F1 %.4f "
                "AUC %.4f (crowd: %zu train, %zu test rows)\n",
                ours.name().c_str(), m.precision, m.recall, m.f1, m.auc, w.class1.precision,
                w.class1.recall, w.class1.f_measure, w.class1.roc_area,
                static_cast<std::size_t>(d.train.X.rows()), static_cast<std::size_t>(d.test.X.rows()));
    EXPECT_NEAR(m.f1, w.class1.f_measure, 0.03) << ours.name();
    return w;
  }
};

}  // namespace prehend::test
