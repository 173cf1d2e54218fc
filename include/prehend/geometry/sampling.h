// Area-uniform surface samples with normals, optionally spread as blue noise.
#pragma once

#include "prehend/geometry/mesh.h"
#include "prehend/geometry/random.h"

#include <cstdint>
#include <vector>

namespace prehend::geometry {

struct SampleOptions {
  bool blue_noise = false;    // spread samples by weighted sample elimination (Poisson-disk style)
  double oversampling = 5.0;  // blue noise: candidates drawn per returned sample
};

struct SurfaceSamples {
  std::vector<Vec3> points;            // #S positions on the surface
  std::vector<Vec3> normals;           // #S unit normals of the faces the points lie on
  std::vector<std::int32_t> face_ids;  // #S index of the triangle each point lies on
  std::size_t size() const { return points.size(); }
};

/// Draws `count` points on `mesh`, each triangle chosen with probability proportional to its
/// area and the point uniform inside it. Degenerate triangles are never chosen. With blue_noise,
/// oversampling x count such points are drawn and thinned to `count` by weighted sample
/// elimination (Yuksel 2015), Euclidean distances, no progressive ordering. count 0 gives no
/// samples. Throws InputError when the mesh has no area or oversampling < 1.
SurfaceSamples sample_surface(const TriangleMesh& mesh, std::size_t count,
                              const SampleOptions& options, Random& rng);

}  // namespace prehend::geometry
