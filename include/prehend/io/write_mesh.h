// Writing meshes and clouds back out (for tests, benchmarks, the synthetic catalogue).
#pragma once

#include "prehend/geometry/mesh.h"

#include <string>

namespace prehend::io {

/// Binary STL of `mesh`, coordinates as given (metres unless the caller scaled them), facet
/// normals from the winding. Throws InputError naming `path` when it cannot be written.
void write_stl_binary(const geometry::TriangleMesh& mesh, const std::string& path);
/// ASCII STL, `solid name` ... `endsolid name`.
void write_stl_ascii(const geometry::TriangleMesh& mesh, const std::string& path,
                     const std::string& name = "prehend");

}  // namespace prehend::io
