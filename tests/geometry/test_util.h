// Helpers shared by the geometry tests.
#pragma once

#include "prehend/geometry/mesh.h"
#include "prehend/geometry/random.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace prehend::geometry::test {

/// A rotation drawn uniformly (a normalised Gaussian quaternion).
inline Eigen::Matrix3d random_rotation(Random& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized().toRotationMatrix();
}

/// Every triangle with its own three vertices (an STL-like soup).
inline TriangleMesh soup(const TriangleMesh& mesh) {
  TriangleMesh out;
  for (const Triangle& t : mesh.triangles) {
    const auto base = static_cast<std::int32_t>(out.vertices.size());
    for (int k = 0; k < 3; ++k) out.vertices.push_back(mesh.vertices[t[k]]);
    out.triangles.push_back({base, base + 1, base + 2});
  }
  return out;
}

/// The triangles as sets of corner positions turned into canonical cyclic order (smallest
/// position first, lexicographically), so two meshes with different vertex numbering compare.
using PositionTriangle = std::array<std::array<double, 3>, 3>;
inline std::vector<PositionTriangle> oriented_position_triangles(const TriangleMesh& mesh) {
  std::vector<PositionTriangle> out;
  for (const Triangle& t : mesh.triangles) {
    PositionTriangle pt;
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) pt[k][d] = mesh.vertices[t[k]][d];
    const auto first = std::min_element(pt.begin(), pt.end()) - pt.begin();
    std::rotate(pt.begin(), pt.begin() + first, pt.end());
    out.push_back(pt);
  }
  std::sort(out.begin(), out.end());
  return out;
}

inline double relative_error(double value, double reference) {
  return std::abs(value - reference) / std::abs(reference);
}

/// Largest entry-wise error relative to the largest entry of the reference.
inline double relative_error(const Eigen::Matrix3d& value, const Eigen::Matrix3d& reference) {
  return (value - reference).cwiseAbs().maxCoeff() / reference.cwiseAbs().maxCoeff();
}

/// The upper p-quantile of chi-square with k degrees of freedom by the Wilson-Hilferty
/// approximation: k (1 - 2/(9k) + z_p sqrt(2/(9k)))^3, z_p the standard normal quantile.
inline double chi_square_quantile(double k, double z_p) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z_p * std::sqrt(a), 3.0);
}
constexpr double kZ999 = 3.090232306167813;  // standard normal 0.999 quantile

}  // namespace prehend::geometry::test
