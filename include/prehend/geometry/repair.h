// Turning a triangle soup into a clean indexed mesh: welding, degenerate faces, closedness,
// manifoldness and consistent outward orientation.
#pragma once

#include "prehend/geometry/mesh.h"

#include <cstddef>

namespace prehend::geometry {

struct RepairOptions {
  double weld_tolerance_rel = 1e-7;  // vertices closer than this x bbox diagonal are merged
  bool orient_outward = true;  // make winding consistent per shell and outward for closed shells
};

/// What repair found and did. Counts are of the input unless noted.
struct RepairReport {
  std::size_t input_vertices = 0;
  std::size_t input_triangles = 0;
  std::size_t welded_vertices = 0;       // vertices merged into another
  std::size_t unreferenced_removed = 0;  // vertices no kept triangle uses, removed
  std::size_t invalid_removed = 0;       // triangles with an index out of range or a NaN corner
  std::size_t degenerate_removed = 0;    // zero-area or repeated-index triangles removed
  std::size_t duplicate_removed = 0;     // triangles with the same vertex set as another, removed
  std::size_t flipped = 0;               // triangles whose winding was reversed
  // Of the result:
  std::size_t shells = 0;              // edge-connected components
  std::size_t closed_shells = 0;       // shells with no boundary and no non-manifold edge
  std::size_t boundary_edges = 0;      // edges with one triangle
  std::size_t non_manifold_edges = 0;  // edges with more than two triangles
  std::size_t inconsistent_edges = 0;  // manifold edges whose two triangles disagree in winding
  bool closed = false;                 // no boundary and no non-manifold edges
  bool manifold = false;               // no non-manifold edges
};

/// Cleans `mesh` in place: drops invalid triangles, welds vertices (greedy, in index order, to
/// the nearest earlier kept vertex within the tolerance; expected O(n) on a hash grid), drops
/// degenerate and duplicate triangles and unreferenced vertices, then orients: consistent winding
/// per patch of manifold edges (an open patch keeps its majority winding), closed shells outward
/// (positive volume), and a closed shell inside an odd number of other closed shells (a cavity)
/// inward. Triangle order is kept; vertices keep their input order.
///   [in,out] mesh  any triangle soup or indexed mesh
RepairReport repair(TriangleMesh& mesh, const RepairOptions& options = {});

}  // namespace prehend::geometry
