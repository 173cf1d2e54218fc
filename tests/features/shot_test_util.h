// Synthetic test clouds for the SHOT tests (also used by tests/pcl): a bumpy ellipsoid with
// exact normals, so that neighbourhoods are not symmetric and the LRF eigenvalues stay apart.
#pragma once

#include "prehend/geometry/mesh.h"
#include "prehend/geometry/random.h"

#include <cmath>
#include <numbers>

namespace prehend::test {

/// Position on the bumpy ellipsoid (semi-axes 0.5, 0.35, 0.2 m) at polar angle theta, azimuth
/// phi; a smooth radial bump keeps the shape asymmetric.
inline geometry::Vec3 bumpy_point(double theta, double phi) {
  const double bump = 1.0 + 0.12 * std::sin(3.0 * phi) * std::sin(theta) * std::sin(theta) +
                      0.08 * std::cos(2.0 * theta);
  return geometry::Vec3(0.5 * std::sin(theta) * std::cos(phi),
                        0.35 * std::sin(theta) * std::sin(phi), 0.2 * std::cos(theta)) *
         bump;
}

/// `n` points of the bumpy ellipsoid (directions uniform on the sphere, so the density is not
/// uniform: that is fine for SHOT) with outward unit normals from the parametrisation. With
/// `float_exact`, points and normals are rounded to float, so that a float library sees the very
/// same values.
inline geometry::PointCloud bumpy_cloud(std::size_t n, std::uint64_t seed,
                                        bool float_exact = false) {
  geometry::Random rng(seed);
  geometry::PointCloud cloud;
  cloud.points.reserve(n);
  cloud.normals.reserve(n);
  while (cloud.points.size() < n) {
    const double theta = std::acos(rng.uniform(-1.0, 1.0));
    const double phi = rng.uniform(0.0, 2.0 * std::numbers::pi);
    if (std::sin(theta) < 1e-3) continue;  // the parametrisation's poles have no normal
    const double h = 1e-6;
    const geometry::Vec3 p = bumpy_point(theta, phi);
    const geometry::Vec3 dt = (bumpy_point(theta + h, phi) - bumpy_point(theta - h, phi)) / (2 * h);
    const geometry::Vec3 dp = (bumpy_point(theta, phi + h) - bumpy_point(theta, phi - h)) / (2 * h);
    geometry::Vec3 normal = dt.cross(dp).normalized();
    if (normal.dot(p) < 0) normal = -normal;
    if (float_exact) {
      cloud.points.push_back(p.cast<float>().cast<double>());
      cloud.normals.push_back(normal.cast<float>().cast<double>());
    } else {
      cloud.points.push_back(p);
      cloud.normals.push_back(normal);
    }
  }
  return cloud;
}

}  // namespace prehend::test
