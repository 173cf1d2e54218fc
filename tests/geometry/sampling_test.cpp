#include "prehend/geometry/sampling.h"

#include "prehend/error.h"
#include "prehend/geometry/knn.h"
#include "prehend/geometry/primitives.h"
#include "test_util.h"

#include <gtest/gtest.h>

namespace prehend::geometry {
namespace {

// 30 separate, randomly placed and rotated triangles with areas k^2 / 2 (k = 1..30, a 900:1
// ratio) plus four zero-area ones (a repeated corner, collinear corners), which must never be
// chosen.
TriangleMesh unequal_triangles() {
  Random rng(99);
  TriangleMesh mesh;
  for (int k = 1; k <= 30; ++k) {
    const Eigen::Matrix3d R = test::random_rotation(rng);
    const Vec3 t(rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-50, 50));
    const auto base = static_cast<std::int32_t>(mesh.num_vertices());
    mesh.vertices.push_back(t);
    mesh.vertices.push_back(t + R * Vec3(k, 0, 0));
    mesh.vertices.push_back(t + R * Vec3(0.3 * k, k, 0));
    mesh.triangles.push_back({base, base + 1, base + 2});
    if (k % 10 == 0) mesh.triangles.push_back({base, base + 1, base + 1});
  }
  const auto base = static_cast<std::int32_t>(mesh.num_vertices());
  mesh.vertices.push_back(Vec3(0, 0, 0));
  mesh.vertices.push_back(Vec3(1, 0, 0));
  mesh.vertices.push_back(Vec3(2, 0, 0));
  mesh.triangles.push_back({base, base + 1, base + 2});
  return mesh;
}

// Barycentric coordinates of p in triangle t and its distance from the triangle's plane.
struct OnFace {
  Eigen::Vector3d barycentric;
  double plane_distance;
};
OnFace locate(const TriangleMesh& mesh, std::int32_t face, const Vec3& p) {
  const Triangle& t = mesh.triangles[face];
  const Vec3 a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
  const Vec3 n = (b - a).cross(c - a);
  const double area2 = n.squaredNorm();
  // p - a = beta (b - a) + gamma (c - a) + h n / |n|; cross with (c - a) or (b - a) and dot n.
  const double beta = (p - a).cross(c - a).dot(n) / area2;
  const double gamma = (b - a).cross(p - a).dot(n) / area2;
  return {Eigen::Vector3d(1 - beta - gamma, beta, gamma),
          std::abs((p - a).dot(n) / std::sqrt(area2))};
}

void expect_on_surface(const TriangleMesh& mesh, const SurfaceSamples& s, double scale) {
  ASSERT_EQ(s.normals.size(), s.size());
  ASSERT_EQ(s.face_ids.size(), s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    ASSERT_GE(s.face_ids[i], 0);
    ASSERT_LT(static_cast<std::size_t>(s.face_ids[i]), mesh.num_triangles());
    const OnFace on = locate(mesh, s.face_ids[i], s.points[i]);
    EXPECT_LT(on.plane_distance, 1e-12 * scale) << i;
    EXPECT_GE(on.barycentric.minCoeff(), -1e-12) << i;
    EXPECT_NEAR(s.normals[i].norm(), 1.0, 1e-12);
    EXPECT_LT((s.normals[i] - triangle_normal(mesh, s.face_ids[i])).norm(), 1e-15);
  }
}

std::vector<double> counts_per_face(const TriangleMesh& mesh, const SurfaceSamples& s) {
  std::vector<double> counts(mesh.num_triangles(), 0.0);
  for (std::int32_t f : s.face_ids) counts[f] += 1;
  return counts;
}

// Pearson's chi-square of observed face counts against area-proportional expectations, over the
// faces with area; returns {statistic, degrees of freedom}.
std::pair<double, double> chi_square_by_area(const TriangleMesh& mesh, const SurfaceSamples& s) {
  const std::vector<double> counts = counts_per_face(mesh, s);
  const double total_area = surface_area(mesh);
  double stat = 0.0, bins = 0.0;
  for (std::size_t f = 0; f < mesh.num_triangles(); ++f) {
    const double expected = static_cast<double>(s.size()) * triangle_area(mesh, f) / total_area;
    if (expected == 0.0) continue;
    stat += (counts[f] - expected) * (counts[f] - expected) / expected;
    bins += 1;
  }
  return {stat, bins - 1};
}

TEST(Sampling, UniformByAreaPassesChiSquare) {
  const TriangleMesh mesh = unequal_triangles();
  Random rng(1);
  const SurfaceSamples s = sample_surface(mesh, 200'000, {}, rng);
  ASSERT_EQ(s.size(), 200'000u);
  const std::vector<double> counts = counts_per_face(mesh, s);
  for (std::size_t f = 0; f < mesh.num_triangles(); ++f)
    if (triangle_area(mesh, f) == 0.0) {
      EXPECT_EQ(counts[f], 0.0) << "degenerate face " << f;
    }
  const auto [stat, dof] = chi_square_by_area(mesh, s);
  EXPECT_EQ(dof, 29.0);
  EXPECT_LT(stat, test::chi_square_quantile(dof, test::kZ999));
  expect_on_surface(mesh, s, 100.0);
}

// The same statistic rejects a sampler that picks faces uniformly (ignoring area): the test has
// the power to fail.
TEST(Sampling, ChiSquareRejectsFaceUniformSampling) {
  const TriangleMesh mesh = unequal_triangles();
  Random rng(1);
  SurfaceSamples s;
  std::vector<std::int32_t> with_area;
  for (std::size_t f = 0; f < mesh.num_triangles(); ++f)
    if (triangle_area(mesh, f) > 0) with_area.push_back(static_cast<std::int32_t>(f));
  for (int i = 0; i < 200'000; ++i) s.face_ids.push_back(with_area[rng.index(with_area.size())]);
  s.points.resize(s.face_ids.size());
  const auto [stat, dof] = chi_square_by_area(mesh, s);
  EXPECT_GT(stat, test::chi_square_quantile(dof, test::kZ999));
}

// Uniform inside a triangle: the four medial sub-triangles (each a quarter of the area) get a
// quarter of the points each.
TEST(Sampling, UniformInsideATriangle) {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(1, 3, 0)};
  mesh.triangles = {{0, 1, 2}};
  Random rng(8);
  const SurfaceSamples s = sample_surface(mesh, 100'000, {}, rng);
  std::array<double, 4> counts{};
  for (const Vec3& p : s.points) {
    const Eigen::Vector3d b = locate(mesh, 0, p).barycentric;
    const int corner = b[0] > 0.5 ? 0 : b[1] > 0.5 ? 1 : b[2] > 0.5 ? 2 : 3;
    counts[corner] += 1;
  }
  double stat = 0.0;
  for (double c : counts) stat += (c - 25'000) * (c - 25'000) / 25'000;
  EXPECT_LT(stat, test::chi_square_quantile(3, test::kZ999));
}

TEST(Sampling, SameSeedSameSamplesOtherSeedDiffers) {
  const TriangleMesh mesh = make_torus(0.4, 0.1, 32, 16);
  for (bool blue : {false, true}) {
    Random a(42), b(42), c(43);
    const SampleOptions options{.blue_noise = blue};
    const SurfaceSamples sa = sample_surface(mesh, 500, options, a);
    const SurfaceSamples sb = sample_surface(mesh, 500, options, b);
    const SurfaceSamples sc = sample_surface(mesh, 500, options, c);
    EXPECT_EQ(sa.points, sb.points);
    EXPECT_EQ(sa.normals, sb.normals);
    EXPECT_EQ(sa.face_ids, sb.face_ids);
    ASSERT_EQ(sc.size(), sa.size());
    std::size_t same = 0;
    for (std::size_t i = 0; i < sa.size(); ++i) same += sa.points[i] == sc.points[i];
    EXPECT_LT(same, 5u);
  }
}

struct Spacing {
  double min = 0, mean = 0, cv = 0;  // of nearest-neighbour distances
};
Spacing nearest_neighbour_spacing(const std::vector<Vec3>& points) {
  const PointKdTree tree(points);
  std::vector<double> d;
  for (const Vec3& p : points) d.push_back(std::sqrt(tree.knn(p, 2)[1].sq_dist));
  Spacing s;
  s.min = *std::min_element(d.begin(), d.end());
  for (double x : d) s.mean += x / d.size();
  double var = 0;
  for (double x : d) var += (x - s.mean) * (x - s.mean) / d.size();
  s.cv = std::sqrt(var) / s.mean;
  return s;
}

// Blue noise spreads points: much larger nearest-neighbour distances (mean and minimum) with
// far less spread than independent uniform samples, still on the surface and, per face of a
// box with 2:4:8 face areas, still in proportion to area.
TEST(Sampling, BlueNoiseIsSpreadOnSurfaceAndAreaUniform) {
  const TriangleMesh mesh = make_subdivided_box(Vec3(1, 2, 4), 4);
  Random rng(5);
  const std::size_t n = 4000;
  const SurfaceSamples uniform = sample_surface(mesh, n, {}, rng);
  const SurfaceSamples blue = sample_surface(mesh, n, {.blue_noise = true}, rng);
  ASSERT_EQ(blue.size(), n);
  const Spacing su = nearest_neighbour_spacing(uniform.points);
  const Spacing sb = nearest_neighbour_spacing(blue.points);
  std::printf(
      "nearest-neighbour spacing: uniform mean %.4f min %.5f cv %.3f; blue mean %.4f min "
      "%.5f cv %.3f\n",
      su.mean, su.min, su.cv, sb.mean, sb.min, sb.cv);
  EXPECT_GT(sb.mean, 1.4 * su.mean);
  EXPECT_GT(sb.min, 10.0 * su.min);
  EXPECT_LT(sb.cv, 0.5 * su.cv);
  expect_on_surface(mesh, blue, 4.0);

  // Per box face (by normal): the share of samples within 3% (absolute) of the share of area.
  std::array<double, 6> count{}, area{};
  for (std::size_t f = 0; f < mesh.num_triangles(); ++f) {
    const Vec3 nrm = triangle_normal(mesh, f);
    int axis;
    nrm.cwiseAbs().maxCoeff(&axis);
    area[2 * axis + (nrm[axis] > 0)] += triangle_area(mesh, f) / surface_area(mesh);
  }
  for (std::size_t i = 0; i < n; ++i) {
    int axis;
    blue.normals[i].cwiseAbs().maxCoeff(&axis);
    count[2 * axis + (blue.normals[i][axis] > 0)] += 1.0 / n;
  }
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(count[k], area[k], 0.03) << "box face " << k;
}

TEST(Sampling, EdgeCases) {
  Random rng(1);
  const TriangleMesh box = make_box(Vec3::Ones());
  EXPECT_EQ(sample_surface(box, 0, {}, rng).size(), 0u);
  TriangleMesh flat;
  flat.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  flat.triangles = {{0, 1, 2}};
  EXPECT_THROW(sample_surface(flat, 10, {}, rng), InputError);
  EXPECT_THROW(sample_surface(TriangleMesh{}, 10, {}, rng), InputError);
  EXPECT_THROW(sample_surface(box, 10, {.blue_noise = true, .oversampling = 0.5}, rng), InputError);
  // Fewer candidates than asked for cannot happen: oversampling 1 returns the uniform samples.
  EXPECT_EQ(sample_surface(box, 10, {.blue_noise = true, .oversampling = 1.0}, rng).size(), 10u);
}

}  // namespace
}  // namespace prehend::geometry
