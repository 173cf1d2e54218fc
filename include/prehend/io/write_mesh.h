// Writing meshes and clouds back out (for tests, benchmarks, the synthetic catalogue).
#pragma once

#include "prehend/geometry/mesh.h"

#include <cstdint>
#include <string>
#include <vector>

namespace prehend::io {

/// Binary STL of `mesh`, coordinates as given (metres unless the caller scaled them), facet
/// normals from the winding. Throws InputError naming `path` when it cannot be written.
void write_stl_binary(const geometry::TriangleMesh& mesh, const std::string& path);
/// ASCII STL, `solid name` ... `endsolid name`.
void write_stl_ascii(const geometry::TriangleMesh& mesh, const std::string& path,
                     const std::string& name = "prehend");

/// ASCII PLY of points with normals (when `cloud` has them) and an 8-bit RGB colour per point
/// (`rgb` holds 3 bytes per point). Throws InputError naming `path` when it cannot be written.
void write_ply_points(const geometry::PointCloud& cloud, const std::vector<std::uint8_t>& rgb,
                      const std::string& path);

}  // namespace prehend::io
