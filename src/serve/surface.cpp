#include "surface.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace prehend::serve {
namespace {

std::vector<geometry::Vec3> triangle_centroids(const geometry::TriangleMesh& mesh) {
  std::vector<geometry::Vec3> out;
  out.reserve(mesh.num_triangles());
  for (const auto& t : mesh.triangles)
    out.push_back((mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0);
  return out;
}

}  // namespace

geometry::Vec3 closest_point_on_triangle(const geometry::Vec3& p, const geometry::Vec3& a,
                                         const geometry::Vec3& b, const geometry::Vec3& c) {
  const geometry::Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const geometry::Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const geometry::Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0)) return a;  // degenerate triangle
  const double v = vb / denom, w = vc / denom;
  return a + ab * v + ac * w;
}

SurfaceLookup::SurfaceLookup(geometry::TriangleMesh mesh)
    : mesh_(std::move(mesh)), centroids_(triangle_centroids(mesh_)) {
  const auto& cs = centroids_.points();
  for (std::size_t t = 0; t < mesh_.num_triangles(); ++t)
    for (int k = 0; k < 3; ++k)
      max_radius_m_ =
          std::max(max_radius_m_, (mesh_.vertices[mesh_.triangles[t][k]] - cs[t]).norm());
}

std::optional<SurfacePoint> SurfaceLookup::closest(const geometry::Vec3& query,
                                                   double max_dist_m) const {
  if (!query.allFinite() || mesh_.empty()) return std::nullopt;
  // Any triangle within max_dist_m has its centroid within max_dist_m + its own radius.
  const double search_m = max_dist_m + max_radius_m_ * (1.0 + 1e-9) + 1e-12;
  std::optional<SurfacePoint> best;
  const double tie_m = std::max(1e-12, 1e-9 * max_radius_m_);
  geometry::Vec3 normal_sum = geometry::Vec3::Zero();
  for (const geometry::Neighbor& nb : centroids_.radius(query, search_m)) {
    const auto& t = mesh_.triangles[nb.index];
    const geometry::Vec3 q = closest_point_on_triangle(query, mesh_.vertices[t[0]],
                                                       mesh_.vertices[t[1]], mesh_.vertices[t[2]]);
    const double d = (q - query).norm();
    if (d > max_dist_m) continue;
    const geometry::Vec3 n = geometry::triangle_normal(mesh_, nb.index);
    if (n.isZero()) continue;  // a degenerate triangle has no normal to give
    if (!best || d < best->dist_m - tie_m) {
      best = SurfacePoint{q, n, d, nb.index};
      normal_sum = n;
    } else if (d <= best->dist_m + tie_m) {
      normal_sum += n;  // on an edge or a corner: the faces that share it
    }
  }
  if (best && normal_sum.norm() > 1e-12) best->normal = normal_sum.normalized();
  return best;
}

}  // namespace prehend::serve
