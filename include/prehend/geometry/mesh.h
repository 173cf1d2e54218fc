// Triangle meshes and point clouds: the geometry types every module passes around.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products on Vec3 everywhere

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace prehend::geometry {

using Vec3 = Eigen::Vector3d;
/// Vertex indices, counter-clockwise seen from outside.
using Triangle = std::array<std::int32_t, 3>;

/// An indexed triangle mesh. Positions in metres unless a function says otherwise.
struct TriangleMesh {
  std::vector<Vec3> vertices;       // #V positions
  std::vector<Triangle> triangles;  // #F vertex index triples

  std::size_t num_vertices() const { return vertices.size(); }
  std::size_t num_triangles() const { return triangles.size(); }
  bool empty() const { return triangles.empty(); }
};

/// A point cloud, optionally with unit normals (normals.size() is 0 or points.size()).
struct PointCloud {
  std::vector<Vec3> points;   // #P positions
  std::vector<Vec3> normals;  // #P unit normals, or empty when the source had none

  std::size_t size() const { return points.size(); }
  bool has_normals() const { return !normals.empty() && normals.size() == points.size(); }
};

/// Axis-aligned bounding box; empty() until a point is added.
struct BoundingBox {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());

  void extend(const Vec3& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  bool empty() const { return !(min.array() <= max.array()).all(); }
  Vec3 size() const { return empty() ? Vec3::Zero() : Vec3(max - min); }
  double diagonal() const { return size().norm(); }
  /// True when p lies inside the box grown by `tolerance` on every side.
  bool contains(const Vec3& p, double tolerance = 0.0) const {
    return ((p.array() >= min.array() - tolerance) && (p.array() <= max.array() + tolerance)).all();
  }
};

BoundingBox bounding_box(const std::vector<Vec3>& points);

/// Area of triangle t of `mesh` (m^2).
double triangle_area(const TriangleMesh& mesh, std::size_t t);
/// Unit normal of triangle t by its winding, or zero for a degenerate triangle.
Vec3 triangle_normal(const TriangleMesh& mesh, std::size_t t);
/// Total surface area (m^2).
double surface_area(const TriangleMesh& mesh);

}  // namespace prehend::geometry
