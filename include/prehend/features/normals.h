// Point normals for clouds that come without them (prehend describe): PCA over the k nearest
// neighbours, oriented away from the cloud's centroid.
#pragma once

#include "prehend/geometry/mesh.h"

#include <vector>

namespace prehend::features {

struct NormalOptions {
  int neighbours = 16;   // k nearest points (the point itself included) fitted by a plane, >= 3
  unsigned threads = 0;  // 0: all cores (geometry::parallel_for)
};

/// #P unit normals: the eigenvector of the smallest eigenvalue of the k-neighbour covariance
/// (about the neighbours' mean), turned so that n . (p - centroid) >= 0. That orientation is
/// right for star-shaped objects seen whole; concave pockets may point inward (docs/shot.md).
/// A point whose neighbours are all coincident gets the direction away from the centroid (or +z).
/// Throws InputError for fewer than 3 points or neighbours < 3.
std::vector<geometry::Vec3> estimate_normals(const std::vector<geometry::Vec3>& points,
                                             const NormalOptions& options = {});

}  // namespace prehend::features
