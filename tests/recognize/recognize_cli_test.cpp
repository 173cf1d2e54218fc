// prehend train-recognizer / categorize / segment / evaluate-recognition as a user runs them:
// a small catalogue folder (STL + .labels + manifest, the layout of prehend synth objects) built
// from primitives, and malformed inputs that must give one stderr line and exit code 2.
#include "prehend/geometry/primitives.h"
#include "prehend/io/write_mesh.h"
#include "support/test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>

namespace prehend {
namespace {

using test::run_command;

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// Writes `name`.stl and `name`.labels: a box, with a bar handle above it when `handle`.
nlohmann::json write_object(const std::filesystem::path& dir, const std::string& name, double scale, bool handle) {
  geometry::TriangleMesh mesh = geometry::make_box(Eigen::Vector3d(0.3, 0.2, 0.2) * scale);
  std::vector<std::string> labels(mesh.num_triangles(), "body");
  if (handle) {
    const geometry::TriangleMesh bar = geometry::make_box(Eigen::Vector3d(0.25, 0.03, 0.03) * scale,
                                                          Eigen::Vector3d(0, 0.14 * scale, 0));
    const auto base = static_cast<std::int32_t>(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), bar.vertices.begin(), bar.vertices.end());
    for (auto t : bar.triangles) {
      for (auto& i : t) i += base;
      mesh.triangles.push_back(t);
      labels.push_back("handle");
    }
  }
  io::write_stl_binary(mesh, (dir / (name + ".stl")).string());
  std::ofstream out(dir / (name + ".labels"));
  for (const auto& l : labels) out << l << '\n';
  return {{"name", name}, {"family", handle ? "toolbox" : "crate"}, {"stl", name + ".stl"}, {"labels", name + ".labels"}};
}

class RecognizeCli : public ::testing::Test {
 protected:
  void SetUp() override {
    nlohmann::json objects = nlohmann::json::array();
    int i = 0;
    for (double s : {0.8, 1.0, 1.2, 1.4})
      for (bool h : {false, true}) objects.push_back(write_object(dir_.dir(), "obj" + std::to_string(i++), s, h));
    std::ofstream(dir_.path("manifest.json")) << nlohmann::json{{"synthetic", true}, {"objects", objects}}.dump();
  }
  test::TempDir dir_{"prehend-recognize-cli"};
};

TEST_F(RecognizeCli, TrainCategorizeSegmentEvaluate) {
  const std::string rec = dir_.path("rec.json");
  auto r = run_command({PREHEND_BIN, "train-recognizer", "--objects", dir_.dir().string(), "--out", rec,
                        "--interest-points", "200", "--points", "2000", "--k", "1"},
                       dir_.dir());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("trained on 8 objects, 1 categories with graspable parts"), std::string::npos) << r.out;

  // An unseen toolbox (scale 1.1) from its STL.
  write_object(dir_.dir(), "new", 1.1, true);
  r = run_command({PREHEND_BIN, "categorize", dir_.path("new.stl"), "--recognizer", rec, "--json", dir_.path("c.json"),
                   "--points", "2000"},
                  dir_.dir());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto cat = nlohmann::json::parse(test::slurp(dir_.path("c.json")));
  EXPECT_EQ(cat["category"], "toolbox") << r.out;

  r = run_command({PREHEND_BIN, "segment", dir_.path("new.stl"), "--recognizer", rec, "--out", dir_.path("seg.ply"),
                   "--json", dir_.path("seg.json"), "--points", "2000"},
                  dir_.dir());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto seg = nlohmann::json::parse(test::slurp(dir_.path("seg.json")));
  EXPECT_GT(seg["graspable_points"].get<int>(), 0);
  EXPECT_LT(seg["graspable_points"].get<int>(), seg["interest_points"].get<int>());
  const std::string ply = test::slurp(dir_.path("seg.ply"));
  EXPECT_EQ(ply.rfind("ply\nformat ascii 1.0\n", 0), 0u);
  EXPECT_NE(ply.find("property uchar red"), std::string::npos);

  r = run_command({PREHEND_BIN, "evaluate-recognition", "--objects", dir_.dir().string(), "--families", "2",
                   "--per-family", "4", "--train", "3", "--trials", "2", "--interest-points", "150", "--points",
                   "1500", "--json", dir_.path("t1.json")},
                  dir_.dir());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto t1 = nlohmann::json::parse(test::slurp(dir_.path("t1.json")));
  EXPECT_EQ(t1["mknn"]["per_trial"].size(), 2u);
  EXPECT_TRUE(t1["synthetic"].get<bool>());
  EXPECT_EQ(t1["normals"], "mesh");

  // Table 1 as plan-hand sees objects: views all round, normals estimated from the points.
  r = run_command({PREHEND_BIN, "evaluate-recognition", "--objects", dir_.dir().string(), "--families", "2",
                   "--per-family", "4", "--train", "3", "--trials", "1", "--interest-points", "150", "--points",
                   "1500", "--partial", "--all-round", "--json", dir_.path("t1r.json")},
                  dir_.dir());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto t1r = nlohmann::json::parse(test::slurp(dir_.path("t1r.json")));
  EXPECT_TRUE(t1r["partial"].get<bool>());
  EXPECT_EQ(t1r["normals"], "estimated from the points");
  EXPECT_DOUBLE_EQ(t1r["view_azimuth_range_deg"].get<double>(), 180.0);

  // `--json -` is stdout, as in every other command (session 9: these three wrote a file named
  // "-" instead); stdout then holds the JSON alone.
  r = run_command({PREHEND_BIN, "categorize", dir_.path("new.stl"), "--recognizer", rec, "--json", "-", "--points",
                   "2000"},
                  dir_.dir());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["category"], "toolbox") << r.out;
  r = run_command({PREHEND_BIN, "segment", dir_.path("new.stl"), "--recognizer", rec, "--out", dir_.path("seg2.ply"),
                   "--json", "-", "--points", "2000"},
                  dir_.dir());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["graspable_points"], seg["graspable_points"]) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir_.path("-")));
  r = run_command({PREHEND_BIN, "segment", dir_.path("new.stl"), "--recognizer", rec, "--out", "-"}, dir_.dir());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot go to stdout"), std::string::npos) << r.err;
}

TEST_F(RecognizeCli, MalformedInputsAreOneLineErrors) {
  const std::string bad_json = dir_.path("bad.json");
  std::ofstream(bad_json) << "{\"format\": \"prehend-model\", \"format_vers";
  const std::string newer = dir_.path("newer.json");
  std::ofstream(newer) << R"({"format": "prehend-model", "format_version": 99, "kind": "seed001-recognizer"})";
  const std::string empty_dir = dir_.path("empty");
  std::filesystem::create_directories(empty_dir);
  const std::string broken_dir = dir_.path("broken");
  std::filesystem::create_directories(broken_dir);
  std::ofstream(std::filesystem::path(broken_dir) / "manifest.json") << "[1, 2";
  const std::string short_labels = dir_.path("short");
  std::filesystem::create_directories(short_labels);
  {
    auto entry = write_object(short_labels, "a", 1.0, true);
    std::ofstream(std::filesystem::path(short_labels) / "a.labels") << "body\n";
    std::ofstream(std::filesystem::path(short_labels) / "manifest.json") << nlohmann::json{{"objects", {entry}}}.dump();
  }
  const std::string stl = dir_.path("obj0.stl");
  const std::vector<std::vector<std::string>> cases = {
      {PREHEND_BIN, "train-recognizer", "--objects", empty_dir, "--out", dir_.path("x.json")},
      {PREHEND_BIN, "train-recognizer", "--objects", broken_dir, "--out", dir_.path("x.json")},
      {PREHEND_BIN, "train-recognizer", "--objects", short_labels, "--out", dir_.path("x.json")},
      {PREHEND_BIN, "train-recognizer", "--objects", dir_.dir().string(), "--out", dir_.path("x.json"), "--k", "0"},
      {PREHEND_BIN, "train-recognizer", "--objects", dir_.dir().string(), "--out", dir_.path("x.json"), "--views", "3"},
      {PREHEND_BIN, "categorize", stl, "--recognizer", bad_json},
      {PREHEND_BIN, "categorize", stl, "--recognizer", newer},
      {PREHEND_BIN, "categorize", stl, "--recognizer", dir_.path("missing.json")},
      {PREHEND_BIN, "segment", stl, "--recognizer", bad_json, "--out", dir_.path("s.ply")},
      {PREHEND_BIN, "evaluate-recognition", "--objects", dir_.dir().string(), "--train", "9"},
      {PREHEND_BIN, "evaluate-recognition", "--objects", dir_.dir().string(), "--all-round"},
  };
  for (const auto& argv : cases) {
    const auto r = run_command(argv, dir_.dir());
    EXPECT_EQ(r.exit_code, 2) << argv[1] << " " << argv[3] << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("prehend: ", 0), 0u) << r.err;
  }
}

// Issue 16's bad input, through the commands that read a recogniser: a cloud with no graspable
// component (a plain box, recognised as 'crate', the category whose training objects have no
// handle) and a recogniser file trained on another descriptor each give exit 2 and one line.
TEST_F(RecognizeCli, NoGraspableComponentAndAnotherDescriptorAreOneLineErrors) {
  const std::string rec = dir_.path("rec.json");
  // Trained on depth views all round, as plan-hand --recognizer sees the object.
  auto r = run_command({PREHEND_BIN, "train-recognizer", "--objects", dir_.dir().string(), "--out", rec,
                        "--interest-points", "200", "--points", "2000", "--k", "1", "--partial", "--views", "4"},
                       dir_.dir());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string text = test::slurp(rec);
  const auto at = text.find("seed001-modified-shot-v1");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 24, "pcl-shot-352-v1");
  const std::string other = dir_.path("other-descriptor.json");
  std::ofstream(other) << text;
  write_object(dir_.dir(), "plain", 1.1, false);
  write_object(dir_.dir(), "new", 1.1, true);
  const std::string plain = dir_.path("plain.stl");
  struct Case {
    std::vector<std::string> argv;
    std::string mentions;
  };
  const std::vector<Case> cases = {
      {{PREHEND_BIN, "plan-hand", plain, "--recognizer", rec}, "'crate', a category with no graspable component"},
      {{PREHEND_BIN, "plan-hand", plain, "--recognizer", other}, "descriptor \"pcl-shot-352-v1\""},
      {{PREHEND_BIN, "categorize", plain, "--recognizer", other}, "descriptor \"pcl-shot-352-v1\""},
      {{PREHEND_BIN, "segment", plain, "--recognizer", other, "--out", dir_.path("s.ply")}, "descriptor"},
  };
  // segment --view: plan-hand's recognition step alone, on the depth camera's partial view.
  r = run_command({PREHEND_BIN, "segment", dir_.path("new.stl"), "--recognizer", rec, "--view", "0", "0.57", "0.82",
                   "--out", dir_.path("v.ply"), "--json", dir_.path("v.json")},
                  dir_.dir());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto v = nlohmann::json::parse(test::slurp(dir_.path("v.json")));
  EXPECT_EQ(v["cloud"], "depth view, normals estimated");
  EXPECT_GE(v["cloud_points"].get<int>(), 20);
  EXPECT_NE(v["cloud_points"].get<int>(), 5000);  // not the --points samples of the whole surface
  r = run_command({PREHEND_BIN, "segment", dir_.path("v.ply"), "--recognizer", rec, "--view", "0", "1", "0",
                   "--out", dir_.path("w.ply")},
                  dir_.dir());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--view: needs a mesh"), std::string::npos) << r.err;
  for (const auto& c : cases) {
    r = run_command(c.argv, dir_.dir());
    EXPECT_EQ(r.exit_code, 2) << c.argv[1] << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.mentions), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace prehend
