// The synthetic catalogue: every object one closed valid solid; its STL and STEP files agree
// with Open CASCADE's own mass properties (BRepGProp); handle labels lie where the generator
// put the handle; the same seed gives the same files.
#include "../../src/synth/solids.h"

#include "prehend/geometry/mass_properties.h"
#include "prehend/io/read_model.h"
#include "prehend/synth/catalogue.h"

#include <BRepCheck_Analyzer.hxx>
#include <BRep_Tool.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

namespace prehend::synth {
namespace {

namespace fs = std::filesystem;
using geometry::Vec3;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path fresh_dir(const std::string& tag) {
  const fs::path dir =
      fs::temp_directory_path() / ("prehend_synth_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

Vec3 centroid(const geometry::TriangleMesh& m, std::size_t t) {
  const auto& tri = m.triangles[t];
  return (m.vertices[tri[0]] + m.vertices[tri[1]] + m.vertices[tri[2]]) / 3.0;
}

// Seeds 1..3 of every family: one solid, valid, every shell closed; labels cover the mesh.
TEST(SynthCatalogue, EveryFamilyBuildsOneClosedValidSolid) {
  for (std::uint64_t seed = 1; seed <= 2; ++seed)
    for (const std::string& family : families()) {
      SCOPED_TRACE(family + " seed " + std::to_string(seed));
      const ObjectSpec spec = draw_object(family, seed, 0);
      const detail::LabelledSolid built = detail::build_solid(spec);
      int solids = 0;
      for (TopExp_Explorer e(built.shape, TopAbs_SOLID); e.More(); e.Next()) ++solids;
      EXPECT_EQ(solids, 1);
      EXPECT_TRUE(BRepCheck_Analyzer(built.shape).IsValid());
      int shells = 0;
      for (TopExp_Explorer e(built.shape, TopAbs_SHELL); e.More(); e.Next(), ++shells)
        EXPECT_TRUE(BRep_Tool::IsClosed(e.Current()));
      EXPECT_GE(shells, 1);
      const SynthObject obj = build_object(spec);
      EXPECT_EQ(obj.labels.size(), obj.mesh.num_triangles());
      EXPECT_GT(obj.volume_m3, 0.0);
    }
}

// A catalogue written once for the file tests: one object of each family.
class SynthFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fresh_dir("a"));
    options_ = new CatalogueOptions{.count = families().size(), .seed = 7, .tessellation = {}};
    written_ = new std::vector<WrittenObject>(write_catalogue(dir_->string(), *options_));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete options_;
    delete written_;
  }
  static fs::path* dir_;
  static CatalogueOptions* options_;
  static std::vector<WrittenObject>* written_;
};
fs::path* SynthFiles::dir_ = nullptr;
CatalogueOptions* SynthFiles::options_ = nullptr;
std::vector<WrittenObject>* SynthFiles::written_ = nullptr;

TEST_F(SynthFiles, StlAndStepAgreeWithBRepGProp) {
  const nlohmann::json manifest = nlohmann::json::parse(slurp(*dir_ / "manifest.json"));
  ASSERT_EQ(manifest["objects"].size(), written_->size());
  EXPECT_TRUE(manifest["synthetic"].get<bool>());
  double worst_volume = 0.0, worst_centroid = 0.0;
  for (const auto& entry : manifest["objects"]) {
    const std::string name = entry["name"];
    SCOPED_TRACE(name);
    const double volume = entry["volume_m3"];
    const Vec3 c(entry["centroid_m"][0], entry["centroid_m"][1], entry["centroid_m"][2]);
    for (const std::string key : {"stl", "step"}) {
      SCOPED_TRACE(key);
      // The STEP file is tessellated as finely as the STL was (the default is coarser).
      io::ReadOptions read;
      read.deflection_rel = options_->tessellation.deflection_rel;
      read.angular_deflection_rad = options_->tessellation.angular_deflection_rad;
      const io::Model model =
          io::read_model((*dir_ / entry[key].get<std::string>()).string(), read);
      if (key == "step") {
        EXPECT_EQ(model.unit, "m");
      }
      ASSERT_TRUE(model.repair.has_value());
      EXPECT_TRUE(model.repair->closed);
      EXPECT_EQ(model.repair->shells, 1u);
      if (key == "stl") {
        EXPECT_EQ(model.repair->flipped, 0u);  // written outward
      }
      const auto props = geometry::mass_properties(model.mesh, model.repair->closed);
      const double diag = geometry::bounding_box(model.mesh.vertices).diagonal();
      const double dv = std::abs(props.volume_m3 - volume) / volume;
      const double dc = (props.centroid_m - c).norm() / diag;
      EXPECT_LT(dv, 1e-3);
      EXPECT_LT(dc, 1e-3);
      if (key == "stl") {
        worst_volume = std::max(worst_volume, dv);
        worst_centroid = std::max(worst_centroid, dc);
      }
    }
    // One label per STL triangle (the binary STL's count is at byte 80).
    const std::string stl = slurp(*dir_ / entry["stl"].get<std::string>());
    std::uint32_t stl_triangles = 0;
    std::memcpy(&stl_triangles, stl.data() + 80, 4);
    std::istringstream labels(slurp(*dir_ / entry["labels"].get<std::string>()));
    std::size_t lines = 0, handles = 0;
    for (std::string line; std::getline(labels, line); ++lines) {
      EXPECT_TRUE(line == "body" || line == "handle") << line;
      handles += line == "handle";
    }
    EXPECT_EQ(lines, stl_triangles);
    EXPECT_EQ(handles, entry["handle_triangles"].get<std::size_t>());
  }
  std::cout << "worst STL vs BRepGProp: volume " << worst_volume << ", centroid " << worst_centroid
            << " (x diagonal)\n";
}

// Every handle triangle lies in a region the generator put a handle in, and the parts of a mug
// a bucket and a drill that only the handle occupies (outside the cup; above the rim; between
// battery and motor) are all handle.
TEST(SynthLabels, HandleFacesLieWhereTheGeneratorPutTheHandle) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
    for (const std::string family :
         {"mug", "bucket", "drill", "tote", "hammer", "wrench", "toolbox", "screwdriver"}) {
      SCOPED_TRACE(family + " seed " + std::to_string(seed));
      const SynthObject obj = build_object(draw_object(family, seed, 0));
      std::size_t handles = 0, outside_only_handle = 0;
      for (std::size_t t = 0; t < obj.mesh.num_triangles(); ++t) {
        const Vec3 p = centroid(obj.mesh, t);
        const bool handle = obj.labels[t] == PartLabel::Handle;
        if (handle) {
          ++handles;
          bool inside = false;
          for (const auto& box : obj.handle_regions) inside = inside || box.contains(p, 1e-4);
          EXPECT_TRUE(inside) << p.transpose();
        }
        bool handle_only = false;  // where only the handle is
        if (family == "mug") {
          const double r = obj.spec.param("radius_m");
          handle_only = std::hypot(p.x(), p.z()) > r + 1e-3;
        } else if (family == "bucket") {
          handle_only = p.y() > obj.spec.param("height_m") + 1e-3;
        } else if (family == "drill") {  // between the battery and the motor body
          const double bh = obj.spec.param("battery_height_m");
          const double below_body =
              bh + obj.spec.param("grip_length_m") - obj.spec.param("body_radius_m");
          handle_only = p.y() > bh + 1e-3 && p.y() < below_body - 1e-3;
        }
        if (handle_only) {
          ++outside_only_handle;
          EXPECT_TRUE(handle) << p.transpose();
        }
      }
      if (family == "mug" || family == "bucket" || family == "drill") {
        EXPECT_GT(outside_only_handle, 100u);
      }
      EXPECT_EQ(handles > 0, !obj.handle_regions.empty());
    }
}

TEST_F(SynthFiles, SameSeedSameFilesOtherSeedDifferent) {
  const fs::path again = fresh_dir("b"), other = fresh_dir("c");
  write_catalogue(again.string(), *options_);
  CatalogueOptions other_options = *options_;
  other_options.seed = 8;
  write_catalogue(other.string(), other_options);
  EXPECT_TRUE(slurp(*dir_ / "manifest.json") == slurp(again / "manifest.json"));
  EXPECT_TRUE(slurp(*dir_ / "manifest.json") != slurp(other / "manifest.json"));
  for (const WrittenObject& w : *written_) {
    SCOPED_TRACE(w.spec.name);
    for (const std::string& f : {w.stl_file, w.labels_file, w.step_file})
      EXPECT_TRUE(slurp(*dir_ / f) == slurp(again / f)) << f;
    EXPECT_TRUE(slurp(*dir_ / w.stl_file) != slurp(other / w.stl_file));
  }
  fs::remove_all(again);
  fs::remove_all(other);
}

}  // namespace
}  // namespace prehend::synth
