#include "prehend/geometry/mesh.h"

#include <Eigen/Geometry>

namespace prehend::geometry {

BoundingBox bounding_box(const std::vector<Vec3>& points) {
  BoundingBox box;
  for (const Vec3& p : points) box.extend(p);
  return box;
}

namespace {
Vec3 doubled_area_vector(const TriangleMesh& mesh, std::size_t t) {
  const Triangle& tri = mesh.triangles[t];
  const Vec3& a = mesh.vertices[tri[0]];
  return (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a);
}
}  // namespace

double triangle_area(const TriangleMesh& mesh, std::size_t t) {
  return 0.5 * doubled_area_vector(mesh, t).norm();
}

Vec3 triangle_normal(const TriangleMesh& mesh, std::size_t t) {
  const Vec3 n = doubled_area_vector(mesh, t);
  const double len = n.norm();
  return len > 0.0 ? Vec3(n / len) : Vec3::Zero();
}

double surface_area(const TriangleMesh& mesh) {
  double area = 0.0;
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) area += triangle_area(mesh, t);
  return area;
}

}  // namespace prehend::geometry
