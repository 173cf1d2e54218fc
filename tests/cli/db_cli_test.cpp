// prehend db ... end to end through the executable: init, add-model, import, filter, export,
// stats, the error paths (malformed CSV, a file that is not a database), and WEKA 3.6 reading
// the exported ARFF.
#include <gtest/gtest.h>

#include "support/test_support.h"
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using Result = prehend::test::CommandResult;
using prehend::test::slurp;

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

class DbCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("prehend_db_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  Result run(const std::string& command_line) const {
    return prehend::test::run_command({"sh", "-c", command_line}, dir_);
  }
  Result prehend(const std::string& args) const { return run(quote(PREHEND_BIN) + " " + args); }

  // A 10 cm cube in millimetres, OFF: closed, centroid (50, 50, 50) mm.
  std::string write_cube() const {
    const std::string p = path("cube.off");
    std::ofstream(p) << "OFF\n8 12 0\n0 0 0\n100 0 0\n100 100 0\n0 100 0\n0 0 100\n100 0 100\n"
                        "100 100 100\n0 100 100\n3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n"
                        "3 0 5 4\n3 2 3 7\n3 2 7 6\n3 1 2 6\n3 1 6 5\n3 0 4 7\n3 0 7 3\n";
    return p;
  }

  // Labels that a classifier can learn: good pairs squeeze the cube from the sides at equal
  // height, bad ones touch the top face. One label is made in 0.2 s (careless).
  std::string write_labels(int n) const {
    std::ostringstream csv;
    csv << "model,annotator,right_x,right_y,right_z,right_nx,right_ny,right_nz,left_x,left_y,"
           "left_z,left_nx,left_ny,left_nz,label,seconds\n";
    for (int i = 0; i < n; ++i) {
      const double t = 0.01 + 0.08 * ((i * 37) % 100) / 100.0;
      const double s = 3.0 + (i % 7);
      if (i % 2 == 0)
        csv << "cube,ann" << i % 4 << ",0.1," << t << ",0.05,1,0,0,0," << t << ",0.05,-1,0,0,1,"
            << s << "\n";
      else
        csv << "cube,ann" << i % 4 << "," << t << ",0.1,0.02,0,1,0," << 0.1 - t
            << ",0.1,0.08,0,1,0,0," << (i == 5 ? 0.2 : s) << "\n";
    }
    const std::string p = path("labels.csv");
    std::ofstream(p) << csv.str();
    return p;
  }

  fs::path dir_;
};

TEST_F(DbCli, InitImportFilterExportStats) {
  const std::string db = path("g.db");
  Result r = prehend("db init " + quote(db));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("schema version"), std::string::npos);
  r = prehend("db add-model " + quote(db) + " " + quote(write_cube()) + " --unit mm --family box");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = prehend("db add-model " + quote(db) + " " + quote(path("cube.off")) + " --unit mm");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("already in"), std::string::npos) << "same content hash: not added twice";

  const std::string labels = write_labels(40);
  r = prehend("db import " + quote(db) + " " + quote(labels));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("40 imported"), std::string::npos) << r.out;
  r = prehend("db import " + quote(db) + " " + quote(labels));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("0 imported, 40 already present"), std::string::npos) << r.out;

  r = prehend("db filter " + quote(db) + " --diligence 10");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("1 marked careless"), std::string::npos) << r.out;

  r = prehend("db stats " + quote(db) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json st = nlohmann::json::parse(r.out);
  EXPECT_EQ(st["models"], 1);
  EXPECT_EQ(st["annotators"], 4);
  EXPECT_EQ(st["labels"]["good"], 20);
  EXPECT_EQ(st["labels"]["bad"], 19);
  EXPECT_EQ(st["labels"]["flagged"], 1);
  EXPECT_EQ(st["per_model"][0]["name"], "cube");
  EXPECT_EQ(st["per_annotator"].size(), 4u);
  ASSERT_TRUE(st.contains("agreement"));
  r = prehend("db stats " + quote(db));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("agreement"), std::string::npos);

  // CSV export skips the careless label unless asked; ARFF too.
  r = prehend("db export " + quote(db) + " --format csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1 + 39);
  EXPECT_EQ(r.out.rfind("id,model,annotator,right_x", 0), 0u);
  r = prehend("db export " + quote(db) + " --format csv --include-flagged --out " +
              quote(path("all.csv")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string all = slurp(path("all.csv"));
  EXPECT_EQ(std::count(all.begin(), all.end(), '\n'), 1 + 40);
  r = prehend("db export " + quote(db) + " --format arff --out " + quote(path("out.arff")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string arff = slurp(path("out.arff"));
  EXPECT_NE(arff.find("@attribute class {0,1}"), std::string::npos);
  EXPECT_NE(arff.find("@attribute f6 numeric"), std::string::npos);

  // The exported CSV (with derived columns) imports into a fresh database.
  const std::string db2 = path("g2.db");
  ASSERT_EQ(prehend("db init " + quote(db2)).exit_code, 0);
  ASSERT_EQ(
      prehend("db add-model " + quote(db2) + " " + quote(path("cube.off")) + " --unit mm").exit_code, 0);
  r = prehend("db import " + quote(db2) + " " + quote(path("all.csv")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("40 imported"), std::string::npos) << r.out;
}

TEST_F(DbCli, MalformedCsvImportsNothing) {
  const std::string db = path("g.db");
  ASSERT_EQ(prehend("db init " + quote(db)).exit_code, 0);
  ASSERT_EQ(prehend("db add-model " + quote(db) + " " + quote(write_cube()) + " --unit mm").exit_code,
            0);
  std::string text = slurp(write_labels(10));
  text += "cube,ann1,0.1,0.05,0.05,1,0,0,0,0.05,0.05,-1,0,0,yes,4\n";  // line 12
  const std::string bad = path("bad.csv");
  std::ofstream(bad) << text;
  Result r = prehend("db import " + quote(db) + " " + quote(bad));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "prehend: " + bad + ":12: label must be 0 or 1, got 'yes'\n");
  r = prehend("db stats " + quote(db) + " --json");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(r.out)["labels"]["total"], 0);
  EXPECT_EQ(nlohmann::json::parse(r.out)["annotators"], 0);
  // A missing CSV file, and an unknown model.
  r = prehend("db import " + quote(db) + " " + quote(path("none.csv")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("none.csv: cannot open"), std::string::npos) << r.err;
}

TEST_F(DbCli, RefusesFilesThatAreNotDatabases) {
  const std::string text = path("notes.db");
  std::ofstream(text) << "certainly not SQLite; just a text file that someone named .db, long "
                         "enough to fill the first bytes of a header ................\n";
  for (const std::string sub : {"stats", "filter --diligence 10", "export --format csv", "init"}) {
    const Result r = prehend("db " + sub + " " + quote(text));
    EXPECT_EQ(r.exit_code, 2) << sub;
    EXPECT_EQ(r.err.rfind("prehend: " + text + ": not an SQLite database", 0), 0u)
        << sub << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line";
  }
  const Result missing = prehend("db stats " + quote(path("missing.db")));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_FALSE(fs::exists(path("missing.db"))) << "stats must not create a database";
  EXPECT_EQ(prehend("db filter " + quote(text) + " --diligence 0").exit_code, 2);
  EXPECT_EQ(prehend("db export " + quote(text) + " --format xml").exit_code, 2);
}

// WEKA 3.6 (Debian's weka, the toolkit of seed 000) trains J48 on the exported ARFF.
TEST_F(DbCli, WekaReadsExportedArff) {
  ASSERT_TRUE(fs::exists("/usr/share/java/weka.jar")) << "scripts/install-deps installs weka";
  const std::string db = path("g.db");
  ASSERT_EQ(prehend("db init " + quote(db)).exit_code, 0);
  ASSERT_EQ(prehend("db add-model " + quote(db) + " " + quote(write_cube()) + " --unit mm").exit_code,
            0);
  ASSERT_EQ(prehend("db import " + quote(db) + " " + quote(write_labels(60))).exit_code, 0);
  ASSERT_EQ(
      prehend("db export " + quote(db) + " --format arff --out " + quote(path("out.arff"))).exit_code,
      0);
  const Result r = run("java -cp /usr/share/java/weka.jar weka.classifiers.trees.J48 -t " +
                       quote(path("out.arff")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Correctly Classified Instances"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Total Number of Instances               60"), std::string::npos) << r.out;
}

}  // namespace
