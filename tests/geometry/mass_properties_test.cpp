#include "prehend/geometry/mass_properties.h"

#include "prehend/geometry/primitives.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <numbers>

namespace prehend::geometry {
namespace {

using test::relative_error;
constexpr double kPi = std::numbers::pi;

Eigen::Matrix3d diagonal(double xx, double yy, double zz) {
  return Eigen::Vector3d(xx, yy, zz).asDiagonal();
}

// Box a x b x c, unit density: V = abc, I_xx = V (b^2 + c^2) / 12 (and cyclic).
TEST(MassProperties, BoxMatchesAnalytic) {
  const Vec3 size(0.3, 0.5, 1.1), center(2.0, -1.0, 0.5);
  for (int n : {1, 4}) {
    const MassProperties mp = mass_properties(make_subdivided_box(size, n, center), true);
    const double v = size.prod();
    EXPECT_TRUE(mp.closed);
    EXPECT_LT(relative_error(mp.volume_m3, v), 1e-12);
    EXPECT_LT(relative_error(mp.area_m2, 2 * (0.3 * 0.5 + 0.5 * 1.1 + 0.3 * 1.1)), 1e-12);
    EXPECT_LT((mp.centroid_m - center).norm(), 1e-12);
    const Eigen::Matrix3d inertia =
        diagonal(v * (0.25 + 1.21) / 12, v * (0.09 + 1.21) / 12, v * (0.09 + 0.25) / 12);
    EXPECT_LT(relative_error(mp.inertia_about_centroid, inertia), 1e-12);
  }
}

// Cylinder along z: V = pi r^2 h, I_zz = V r^2 / 2, I_xx = I_yy = V (3 r^2 + h^2) / 12.
TEST(MassProperties, CylinderMatchesAnalytic) {
  const double r = 0.2, h = 0.7;
  const MassProperties mp = mass_properties(make_cylinder(r, h, 256), true);
  const double v = kPi * r * r * h;
  EXPECT_LT(relative_error(mp.volume_m3, v), 1e-3);
  EXPECT_LT(mp.centroid_m.norm(), 1e-12);
  const double ixx = v * (3 * r * r + h * h) / 12;
  EXPECT_LT(relative_error(mp.inertia_about_centroid, diagonal(ixx, ixx, v * r * r / 2)), 1e-3);
}

// The tessellated cylinder is a prism over a regular n-gon of circumradius r, whose properties
// are known exactly: area A = n r^2 sin(t) / 2 and polar moment J = n r^4 sin(t) (2 + cos t) / 12
// with t = 2 pi / n (n triangles (0, a, b) with int |x|^2 dA = A_i (|a|^2 + |b|^2 + a.b) / 6);
// V = A h, I_zz = J h, I_xx = I_yy = J h / 2 + A h^3 / 12. This checks the formulas to rounding.
TEST(MassProperties, PrismMatchesExactPolyhedralValues) {
  const double r = 0.2, h = 0.7;
  for (int n : {3, 7, 64}) {
    const MassProperties mp = mass_properties(make_cylinder(r, h, n), true);
    const double t = 2 * kPi / n;
    const double area = n * r * r * std::sin(t) / 2;
    const double polar = n * std::pow(r, 4) * std::sin(t) * (2 + std::cos(t)) / 12;
    EXPECT_LT(relative_error(mp.volume_m3, area * h), 1e-12) << n;
    EXPECT_LT(mp.centroid_m.norm(), 1e-12) << n;
    const double ixx = polar * h / 2 + area * h * h * h / 12;
    EXPECT_LT(relative_error(mp.inertia_about_centroid, diagonal(ixx, ixx, polar * h)), 1e-12) << n;
  }
}

// Sphere: V = 4/3 pi r^3, I = 2/5 V r^2 on the diagonal.
TEST(MassProperties, SphereMatchesAnalytic) {
  const double r = 0.35;
  const MassProperties mp = mass_properties(make_uv_sphere(r, 256, 128), true);
  const double v = 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_LT(relative_error(mp.volume_m3, v), 1e-3);
  EXPECT_LT(relative_error(mp.area_m2, 4 * kPi * r * r), 1e-3);
  EXPECT_LT(mp.centroid_m.norm(), 1e-12);
  const double i = 0.4 * v * r * r;
  EXPECT_LT(relative_error(mp.inertia_about_centroid, diagonal(i, i, i)), 1e-3);
}

// Torus around z: V = 2 pi^2 R r^2, I_zz = V (R^2 + 3/4 r^2), I_xx = I_yy = V (R^2/2 + 5/8 r^2).
TEST(MassProperties, TorusMatchesAnalytic) {
  const double big = 0.4, small = 0.1;
  const MassProperties mp = mass_properties(make_torus(big, small, 256, 128), true);
  const double v = 2 * kPi * kPi * big * small * small;
  EXPECT_LT(relative_error(mp.volume_m3, v), 1e-3);
  EXPECT_LT(relative_error(mp.area_m2, 4 * kPi * kPi * big * small), 1e-3);
  EXPECT_LT(mp.centroid_m.norm(), 1e-12);
  const double ixx = v * (big * big / 2 + 5.0 / 8.0 * small * small);
  const double izz = v * (big * big + 0.75 * small * small);
  EXPECT_LT(relative_error(mp.inertia_about_centroid, diagonal(ixx, ixx, izz)), 1e-3);
}

// A rigid motion p -> R p + t moves the centroid to R c + t and turns the inertia into R I R^T;
// volume and area do not change.
TEST(MassProperties, MovedAndRotatedCopy) {
  Random rng(7);
  TriangleMesh mesh = make_subdivided_box(Vec3(0.2, 0.5, 0.9), 3, Vec3(0.1, 0.2, -0.3));
  TriangleMesh torus = make_torus(0.3, 0.05, 48, 24);
  for (Vec3& p : torus.vertices) p += Vec3(1.0, 0.5, 0.0);
  append(mesh, torus);  // two disjoint shells: an asymmetric solid
  const MassProperties before = mass_properties(mesh, true);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Matrix3d R = test::random_rotation(rng);
    const Vec3 t(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10));
    TriangleMesh moved = mesh;
    for (Vec3& p : moved.vertices) p = R * p + t;
    const MassProperties after = mass_properties(moved, true);
    EXPECT_LT(relative_error(after.volume_m3, before.volume_m3), 1e-10);
    EXPECT_LT(relative_error(after.area_m2, before.area_m2), 1e-10);
    EXPECT_LT((after.centroid_m - (R * before.centroid_m + t)).norm(), 1e-10);
    const Eigen::Matrix3d rotated = R * before.inertia_about_centroid * R.transpose();
    EXPECT_LT(relative_error(after.inertia_about_centroid, rotated), 1e-9);
  }
}

// A 1 cm cube 1000 km from the origin keeps its centroid to a micrometre fraction and its inertia
// to 1e-6 (accumulating about the origin would lose everything to cancellation).
TEST(MassProperties, FarFromOriginKeepsPrecision) {
  const Vec3 center(1e6, -2e6, 3e6);
  const double side = 0.01;
  const MassProperties mp =
      mass_properties(make_subdivided_box(Vec3::Constant(side), 2, center), true);
  const double v = side * side * side;
  EXPECT_LT(relative_error(mp.volume_m3, v), 1e-6);
  EXPECT_LT((mp.centroid_m - center).norm(), 1e-8);
  const double i = v * 2 * side * side / 12;
  EXPECT_LT(relative_error(mp.inertia_about_centroid, diagonal(i, i, i)), 1e-6);
}

// A unit box without its +z face: area 5, surface centroid z = (1 x -0.5) / 5 = -0.1.
TEST(MassProperties, OpenMeshGivesSurfaceCentroid) {
  TriangleMesh mesh = make_box(Vec3::Ones());
  std::erase_if(mesh.triangles, [&](const Triangle& t) {
    return mesh.vertices[t[0]].z() > 0 && mesh.vertices[t[1]].z() > 0 &&
           mesh.vertices[t[2]].z() > 0;
  });
  ASSERT_EQ(mesh.num_triangles(), 10u);
  const MassProperties mp = mass_properties(mesh, false);
  EXPECT_FALSE(mp.closed);
  EXPECT_EQ(mp.volume_m3, 0.0);
  EXPECT_NEAR(mp.area_m2, 5.0, 1e-12);
  EXPECT_LT((mp.centroid_m - Vec3(0, 0, -0.1)).norm(), 1e-12);
  EXPECT_TRUE(mp.inertia_about_centroid.isZero());
}

TEST(MassProperties, EmptyMesh) {
  const MassProperties mp = mass_properties(TriangleMesh{}, true);
  EXPECT_FALSE(mp.closed);
  EXPECT_EQ(mp.area_m2, 0.0);
}

}  // namespace
}  // namespace prehend::geometry
