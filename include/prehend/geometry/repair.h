// Turning a triangle soup into a clean indexed mesh: welding, degenerate faces, closedness,
// manifoldness and consistent outward orientation.
#pragma once

#include "prehend/geometry/mesh.h"

#include <cstddef>

namespace prehend::geometry {

struct RepairOptions {
  double weld_tolerance_rel = 1e-7;  // vertices closer than this x bbox diagonal are merged
  bool orient_outward = true;        // make winding consistent per shell and outward for closed shells
};

/// What repair found and did. Counts are of the input unless noted.
struct RepairReport {
  std::size_t input_vertices = 0;
  std::size_t input_triangles = 0;
  std::size_t welded_vertices = 0;        // vertices merged into another
  std::size_t degenerate_removed = 0;     // zero-area or repeated-index triangles removed
  std::size_t duplicate_removed = 0;      // triangles with the same vertex set as another, removed
  std::size_t flipped = 0;                // triangles whose winding was reversed
  std::size_t shells = 0;                 // edge-connected components of the result
  std::size_t boundary_edges = 0;         // edges with one triangle
  std::size_t non_manifold_edges = 0;     // edges with more than two triangles
  std::size_t inconsistent_edges = 0;     // manifold edges whose two triangles disagree in winding (after repair)
  bool closed = false;                    // no boundary and no non-manifold edges
  bool manifold = false;                  // no non-manifold edges
};

/// Welds, removes degenerate and duplicate faces, and orients `mesh` in place.
/// For closed shells the orientation is made outward (positive volume), with nested shells
/// (cavities) oriented inward by their nesting depth.
RepairReport repair(TriangleMesh& mesh, const RepairOptions& options = {});

}  // namespace prehend::geometry
