// Real models nobody here made load: every closed model of Debian's occt-misc and libcgal-demo
// data gives a positive volume and a centroid inside its bounding box. The files are fetched by
// the fetch_test_models fixture (scripts/fetch-test-models) into PREHEND_TEST_CACHE.
#include "prehend/error.h"
#include "prehend/geometry/mass_properties.h"
#include "prehend/io/read_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace prehend;

namespace {

struct Tally {
  int files = 0, closed = 0, open = 0, clouds = 0, unreadable = 0;
};

std::vector<fs::path> files_in(const fs::path& dir, const std::set<std::string>& extensions) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file() && extensions.count(entry.path().extension().string()))
      out.push_back(entry.path());
  std::sort(out.begin(), out.end());
  return out;
}

// Loads each file; closed models must have volume > 0 and the centroid inside the box. Files in
// `may_fail` hold no surface (an edge, a wire) and must fail with an InputError, not crash.
Tally check_all(const std::vector<fs::path>& files, const std::set<std::string>& may_fail) {
  Tally tally;
  for (const fs::path& path : files) {
    ++tally.files;
    const auto start = std::chrono::steady_clock::now();
    try {
      const io::Model model = io::read_model(path.string());
      if (model.kind == io::ModelKind::PointCloud) {  // a PLY of points among the meshes
        ++tally.clouds;
        EXPECT_GT(model.cloud.size(), 0u) << path;
        continue;
      }
      EXPECT_TRUE(model.repair.has_value()) << path;
      if (!model.repair) continue;
      const bool closed = model.repair->closed;
      const auto mp = geometry::mass_properties(model.mesh, closed);
      const auto box = geometry::bounding_box(model.mesh.vertices);
      if (closed) {
        ++tally.closed;
        EXPECT_GT(mp.volume_m3, 0.0) << path;
        EXPECT_TRUE(box.contains(mp.centroid_m, 1e-9 * box.diagonal()))
            << path << " centroid " << mp.centroid_m.transpose();
      } else {
        ++tally.open;
        EXPECT_FALSE(model.warnings.empty()) << path << ": an open mesh must warn";
        EXPECT_TRUE(box.contains(mp.centroid_m, 1e-9 * box.diagonal())) << path;
      }
      EXPECT_FALSE(may_fail.count(path.filename().string())) << path << " now loads: update the list";
    } catch (const InputError& e) {
      ++tally.unreadable;
      EXPECT_TRUE(may_fail.count(path.filename().string())) << "unexpected: " << e.what();
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (seconds > 5.0) std::cout << "slow: " << path.filename() << " " << seconds << " s\n";
  }
  return tally;
}

const fs::path cache = PREHEND_TEST_CACHE;

}  // namespace

TEST(RealModels, OcctMiscSampleParts) {
  const fs::path data = cache / "occt-misc/usr/share/opencascade/data";
  ASSERT_TRUE(fs::is_directory(data)) << "run scripts/fetch-test-models";
  std::vector<fs::path> files;
  for (const char* sub : {"occ", "step", "iges", "stl"}) {
    auto more = files_in(data / sub, {".brep", ".step", ".stp", ".iges", ".igs", ".stl"});
    files.insert(files.end(), more.begin(), more.end());
  }
  // These hold only edges or wires: nothing to grasp, so a clear error is the right answer.
  const std::set<std::string> no_surface = {"edge.brep", "asahi.brep"};
  const Tally t = check_all(files, no_surface);
  std::cout << "occt-misc: " << t.files << " files, " << t.closed << " closed, " << t.open
            << " open, " << t.unreadable << " without surface\n";
  EXPECT_GE(t.closed, 10) << "too few closed parts: the test would prove little";
}

TEST(RealModels, CgalDemoMeshes) {
  const fs::path meshes = cache / "cgal/data/meshes";
  ASSERT_TRUE(fs::is_directory(meshes)) << "run scripts/fetch-test-models";
  const auto files = files_in(meshes, {".off", ".stl", ".ply", ".obj"});
  const Tally t = check_all(files, {});
  std::cout << "cgal: " << t.files << " files, " << t.closed << " closed, " << t.open << " open, "
            << t.clouds << " point clouds, " << t.unreadable << " unreadable\n";
  EXPECT_GE(t.closed, 50) << "too few closed meshes: the test would prove little";
}
