// Closest points on a triangle mesh: validates a client's point and gives the surface normal
// there (the mesh's, never the client's). A k-d tree over triangle centroids finds the
// candidate triangles; each candidate is tested exactly.
#pragma once

#include "prehend/geometry/knn.h"
#include "prehend/geometry/mesh.h"

#include <optional>

namespace prehend::serve {

struct SurfacePoint {
  geometry::Vec3 point_m;    // closest point on the surface
  geometry::Vec3 normal;     // unit outward normal there (face normal; averaged on shared edges)
  double dist_m = 0.0;       // distance from the query to point_m
  std::size_t triangle = 0;  // the triangle it lies on
};

class SurfaceLookup {
 public:
  /// `mesh` in the frame the queries come in (the canonical frame). Keeps its own copy.
  explicit SurfaceLookup(geometry::TriangleMesh mesh);
  /// The closest surface point within `max_dist_m` of `query`, or nullopt when there is none.
  [[nodiscard]] std::optional<SurfacePoint> closest(const geometry::Vec3& query,
                                                    double max_dist_m) const;
  const geometry::TriangleMesh& mesh() const { return mesh_; }

 private:
  geometry::TriangleMesh mesh_;
  geometry::PointKdTree centroids_;
  double max_radius_m_ = 0.0;  // largest centroid-to-vertex distance of any triangle
};

/// The point of triangle (a, b, c) closest to p (Ericson, Real-Time Collision Detection 5.1.5).
geometry::Vec3 closest_point_on_triangle(const geometry::Vec3& p, const geometry::Vec3& a,
                                         const geometry::Vec3& b, const geometry::Vec3& c);

}  // namespace prehend::serve
