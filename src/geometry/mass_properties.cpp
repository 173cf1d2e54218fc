#include "prehend/geometry/mass_properties.h"

#include <Eigen/Geometry>

#include <cmath>

namespace prehend::geometry {

namespace {

// Surface properties: area and area-weighted centroid of the triangles.
void surface_properties(const TriangleMesh& mesh, const Vec3& ref, MassProperties& out) {
  double area = 0.0;
  Vec3 moment = Vec3::Zero();
  for (const Triangle& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] - ref;
    const Vec3 b = mesh.vertices[t[1]] - ref;
    const Vec3 c = mesh.vertices[t[2]] - ref;
    const double area_t = 0.5 * (b - a).cross(c - a).norm();
    area += area_t;
    moment += area_t * (a + b + c) / 3.0;
  }
  out.area_m2 = area;
  out.centroid_m = area > 0.0 ? Vec3(ref + moment / area) : ref;
}

}  // namespace

// Divergence theorem over the tetrahedra (ref, a, b, c), one per triangle, with the reference
// point at the bounding-box centre so that a part far from the origin keeps its precision.
// For a tetrahedron with one vertex at the origin and the others a, b, c (columns of A):
//   volume            V = det(A) / 6 = a . (b x c) / 6
//   first moment      int x dV = V (a + b + c) / 4
//   second moment     int x x^T dV = V / 20 (a a^T + b b^T + c c^T + s s^T),  s = a + b + c
// (the canonical-tetrahedron covariance det(A) A C' A^T with C' = (I + 1 1^T) / 120: J. Blow and
// A. Binstock, "How to find the inertia tensor (or other mass properties) of a 3D solid body
// represented by a triangle mesh", 2004; F. Tonon, J. Math. Stat. 1(1), 2004). The solid's
// second moment about the centroid is C = sum - V c c^T and the inertia tensor is tr(C) I - C.
MassProperties mass_properties(const TriangleMesh& mesh, bool closed) {
  MassProperties out;
  if (mesh.triangles.empty()) return out;
  const BoundingBox box = bounding_box(mesh.vertices);
  const Vec3 ref = 0.5 * (box.min + box.max);
  surface_properties(mesh, ref, out);
  if (!closed) return out;

  double volume6 = 0.0;                                 // 6 V
  Vec3 moment24 = Vec3::Zero();                         // 24 int x dV
  Eigen::Matrix3d second120 = Eigen::Matrix3d::Zero();  // 120 int x x^T dV
  for (const Triangle& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] - ref;
    const Vec3 b = mesh.vertices[t[1]] - ref;
    const Vec3 c = mesh.vertices[t[2]] - ref;
    const double det = a.dot(b.cross(c));
    const Vec3 s = a + b + c;
    volume6 += det;
    moment24 += det * s;
    second120 +=
        det * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  const double volume = volume6 / 6.0;
  // A closed mesh with no volume (a flat double-sided sheet, say) has no solid centroid.
  const double scale = box.diagonal();
  if (!(std::abs(volume) > 1e-15 * scale * scale * scale)) return out;

  out.closed = true;
  out.volume_m3 = volume;
  const Vec3 c_rel = moment24 / (4.0 * volume6);
  out.centroid_m = ref + c_rel;
  const Eigen::Matrix3d second = second120 / 120.0 - volume * c_rel * c_rel.transpose();
  out.inertia_about_centroid = second.trace() * Eigen::Matrix3d::Identity() - second;
  return out;
}

}  // namespace prehend::geometry
