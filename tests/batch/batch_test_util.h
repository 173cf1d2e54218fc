// Shared by the batch tests: a catalogue of synthetic parts (boxes, cylinders and tori of
// several sizes written as binary STL, seeded), two malformed files, the twohand tests' rule
// classifier saved as a model file, and JSON without its timings.
#pragma once

#include "prehend/geometry/primitives.h"
#include "prehend/geometry/random.h"
#include "prehend/io/write_mesh.h"
#include "twohand/twohand_test_util.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace prehend::batch::test {

using geometry::Vec3;

/// Writes `count` synthetic parts part_00.stl ... into `dir` (metres; 0.2 .. 0.9 m across).
inline std::vector<std::string> write_parts(const std::filesystem::path& dir, int count,
                                            std::uint64_t seed = 3) {
  std::filesystem::create_directories(dir);
  geometry::Random rng(seed);
  std::vector<std::string> paths;
  for (int i = 0; i < count; ++i) {
    geometry::TriangleMesh mesh;
    switch (i % 3) {
      case 0:
        mesh = geometry::make_subdivided_box(
            Vec3(rng.uniform(0.25, 0.9), rng.uniform(0.15, 0.5), rng.uniform(0.15, 0.5)), 2);
        break;
      case 1: mesh = geometry::make_cylinder(rng.uniform(0.1, 0.25), rng.uniform(0.2, 0.7), 24); break;
      default: mesh = geometry::make_torus(rng.uniform(0.2, 0.35), rng.uniform(0.04, 0.08), 24, 12);
    }
    char name[32];
    std::snprintf(name, sizeof name, "part_%02d.stl", i);
    const std::string path = (dir / name).string();
    io::write_stl_binary(mesh, path);
    paths.push_back(path);
  }
  return paths;
}

/// Two files no reader can use: text that is not STL, and a binary STL whose header promises
/// 1000 triangles it does not hold.
inline std::vector<std::string> write_malformed(const std::filesystem::path& dir) {
  const std::string garbage = (dir / "garbage.stl").string();
  std::ofstream(garbage) << "this is not a mesh\n\x01\x02 at all\n";
  const std::string truncated = (dir / "truncated.stl").string();
  {
    std::ofstream out(truncated, std::ios::binary);
    const std::string header(80, 'x');
    out.write(header.data(), 80);
    const std::uint32_t n = 1000;
    out.write(reinterpret_cast<const char*>(&n), 4);
    const std::string some(50 * 3, '\0');  // three triangles of the promised thousand
    out.write(some.data(), static_cast<std::streamsize>(some.size()));
  }
  return {garbage, truncated};
}

/// The result without what differs between two runs of the same job (wall times).
inline nlohmann::json without_timings(nlohmann::json j) {
  j.erase("seconds");
  j.erase("timings");
  return j;
}

/// The rows of a CSV file written by write_summary_csv (RFC 4180 quotes; no newlines in fields).
inline std::vector<std::vector<std::string>> read_summary(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::string field;
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted) {
        if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
          field += '"';
          ++i;
        } else if (c == '"') {
          quoted = false;
        } else {
          field += c;
        }
      } else if (c == '"') {
        quoted = true;
      } else if (c == ',') {
        fields.push_back(field);
        field.clear();
      } else {
        field += c;
      }
    }
    fields.push_back(field);
    rows.push_back(fields);
  }
  return rows;
}

}  // namespace prehend::batch::test
