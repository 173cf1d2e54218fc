// A model as read from a file: a triangle mesh or a point cloud, in metres, in the input's
// own frame, with the unit it came in and what the reader noticed.
#pragma once

#include "prehend/geometry/mesh.h"
#include "prehend/geometry/repair.h"

#include <optional>
#include <string>
#include <vector>

namespace prehend::io {

enum class ModelKind { Mesh, PointCloud };

struct Model {
  std::string path;                 // the file it came from
  std::string format;               // "stl", "obj", "ply", "off", "gltf", "step", "iges", "brep", "pcd", "xyz"
  ModelKind kind = ModelKind::Mesh;
  geometry::TriangleMesh mesh;      // kind == Mesh: metres, input frame, repaired
  geometry::PointCloud cloud;       // kind == PointCloud: metres, input frame
  std::string unit = "m";           // the input's length unit: "m", "mm", "cm", "in", "ft", ...
  double metres_per_unit = 1.0;     // multiply input coordinates by this to get metres
  bool unit_from_file = false;      // true when the file itself carried the unit (STEP, IGES)
  std::size_t solids = 0;           // CAD: number of solids (an assembly keeps them all)
  std::optional<geometry::RepairReport> repair;  // meshes: what repair found
  std::vector<std::string> warnings;  // odd but usable input: one sentence each
};

}  // namespace prehend::io
