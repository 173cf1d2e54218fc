// Closed, outward-oriented tessellated solids, for tests and benchmarks. Every one is welded
// (shared vertices) and has positive signed volume.
#pragma once

#include "prehend/geometry/mesh.h"

namespace prehend::geometry {

/// Axis-aligned box.
///   [in] size_m  side lengths along x, y, z
///   [in] center_m  centre of the box
TriangleMesh make_box(const Vec3& size_m, const Vec3& center_m = Vec3::Zero());

/// Box whose every face is split into an n x n grid of quads (2 n^2 triangles a face).
TriangleMesh make_subdivided_box(const Vec3& size_m, int n, const Vec3& center_m = Vec3::Zero());

/// UV sphere centred at the origin, vertices on the sphere (an inscribed polyhedron).
///   [in] segments  vertices around each latitude ring (>= 3)
///   [in] rings     latitude bands from pole to pole (>= 2)
TriangleMesh make_uv_sphere(double radius_m, int segments, int rings);

/// Capped cylinder along z, centred at the origin, inscribed regular `segments`-gon section.
TriangleMesh make_cylinder(double radius_m, double height_m, int segments);

/// Torus around z centred at the origin: tube centre circle of radius `major_radius_m`, tube
/// radius `minor_radius_m`; vertices on the torus.
TriangleMesh make_torus(double major_radius_m, double minor_radius_m, int segments_major,
                        int segments_minor);

/// A box with a box-shaped cavity: two nested shells, the inner one oriented inward (negative
/// volume), so the solid's volume is outer - inner.
TriangleMesh make_hollow_box(const Vec3& outer_size_m, const Vec3& inner_size_m,
                             const Vec3& center_m = Vec3::Zero());

/// Appends `other` to `mesh` (indices shifted). With `reverse`, `other`'s winding is flipped.
void append(TriangleMesh& mesh, const TriangleMesh& other, bool reverse = false);

}  // namespace prehend::geometry
