#include "prehend/geometry/sampling.h"

#include "prehend/error.h"
#include "prehend/geometry/knn.h"

#include <algorithm>
#include <cmath>
#include <queue>

namespace prehend::geometry {

namespace {

// Area-uniform samples: the triangle by binary search in the cumulative areas, the point by the
// square-root trick (Osada et al., "Shape distributions", ACM TOG 21(4), 2002, Eq. 1):
// p = (1 - sqrt(u1)) a + sqrt(u1) (1 - u2) b + sqrt(u1) u2 c.
SurfaceSamples uniform_samples(const TriangleMesh& mesh, std::size_t count, Random& rng) {
  std::vector<double> cumulative(mesh.num_triangles());
  double total = 0.0;
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const double area = triangle_area(mesh, t);
    if (std::isfinite(area)) total += area;  // non-finite areas count as zero: never chosen
    cumulative[t] = total;
  }
  if (!(total > 0.0) || !std::isfinite(total))
    throw InputError("mesh", "the surface has no area to sample points on");

  SurfaceSamples out;
  out.points.reserve(count);
  out.normals.reserve(count);
  out.face_ids.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double target = rng.uniform() * total;
    // The first triangle whose cumulative area exceeds the target: zero-area triangles have the
    // same cumulative value as their predecessor and are never the first.
    auto it = std::upper_bound(cumulative.begin(), cumulative.end(), target);
    if (it == cumulative.end()) it = std::lower_bound(cumulative.begin(), cumulative.end(), total);
    const auto t = static_cast<std::size_t>(it - cumulative.begin());
    const Triangle& tri = mesh.triangles[t];
    const double r1 = std::sqrt(rng.uniform());
    const double u2 = rng.uniform();
    out.points.push_back((1.0 - r1) * mesh.vertices[tri[0]] +
                         r1 * (1.0 - u2) * mesh.vertices[tri[1]] + r1 * u2 * mesh.vertices[tri[2]]);
    out.normals.push_back(triangle_normal(mesh, t));
    out.face_ids.push_back(static_cast<std::int32_t>(t));
  }
  return out;
}

// Weighted sample elimination: C. Yuksel, "Sample Elimination for Generating Poisson Disk Sample
// Sets", Computer Graphics Forum 34(2), 2015. Candidates weigh each other by
// w_ij = (1 - d^_ij / (2 r_max))^alpha (Eq. 1, alpha = 8) for neighbours closer than 2 r_max, with
// d^_ij = max(d_ij, 2 r_min) (weight limiting, Sec. 3.3, r_min = r_max beta (1 - (N/M)^gamma),
// beta = 0.65, gamma = 1.5); the heaviest candidate is removed and its neighbours' weights drop,
// until N remain. r_max for a 2-D domain of area A is sqrt(A / (2 sqrt(3) N)) (Eq. 5).
SurfaceSamples eliminate(SurfaceSamples candidates, std::size_t count, double area) {
  const std::size_t m = candidates.size();
  if (count >= m) return candidates;
  constexpr double kBeta = 0.65, kGamma = 1.5;  // alpha = 8 is in weight()
  const double r_max = std::sqrt(area / (2.0 * std::sqrt(3.0) * static_cast<double>(count)));
  const double r_min =
      r_max * kBeta * (1.0 - std::pow(static_cast<double>(count) / static_cast<double>(m), kGamma));
  const double d_max = 2.0 * r_max;
  const double d_min = 2.0 * r_min;
  auto weight = [&](double sq_dist) {
    const double d = std::clamp(std::sqrt(sq_dist), d_min, d_max);
    const double x2 = (1.0 - d / d_max) * (1.0 - d / d_max), x4 = x2 * x2;
    return x4 * x4;  // alpha = 8
  };

  const PointKdTree tree(candidates.points);
  std::vector<std::vector<Neighbor>> neighbors(m);
  std::vector<double> w(m, 0.0);
  for (std::size_t i = 0; i < m; ++i) {
    neighbors[i] = tree.radius(candidates.points[i], d_max);
    for (const Neighbor& n : neighbors[i])
      if (n.index != i) w[i] += weight(n.sq_dist);
  }

  // A max-heap with lazy deletion: stale entries (weight no longer current) are skipped.
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry> heap;
  for (std::size_t i = 0; i < m; ++i) heap.emplace(w[i], static_cast<std::uint32_t>(i));
  std::vector<char> removed(m, 0);
  std::size_t remaining = m;
  while (remaining > count) {
    const auto [wt, j] = heap.top();
    heap.pop();
    if (removed[j] || wt != w[j]) continue;
    removed[j] = 1;
    --remaining;
    for (const Neighbor& n : neighbors[j]) {
      if (n.index == j || removed[n.index]) continue;
      w[n.index] -= weight(n.sq_dist);
      heap.emplace(w[n.index], n.index);
    }
  }

  SurfaceSamples out;
  out.points.reserve(count);
  out.normals.reserve(count);
  out.face_ids.reserve(count);
  for (std::size_t i = 0; i < m; ++i) {
    if (removed[i]) continue;
    out.points.push_back(candidates.points[i]);
    out.normals.push_back(candidates.normals[i]);
    out.face_ids.push_back(candidates.face_ids[i]);
  }
  return out;
}

}  // namespace

SurfaceSamples sample_surface(const TriangleMesh& mesh, std::size_t count,
                              const SampleOptions& options, Random& rng) {
  if (count == 0) return {};
  if (!options.blue_noise) return uniform_samples(mesh, count, rng);
  if (!(options.oversampling >= 1.0) || !std::isfinite(options.oversampling))
    throw InputError("oversampling", "must be a finite number >= 1");
  const auto candidates =
      static_cast<std::size_t>(std::ceil(options.oversampling * static_cast<double>(count)));
  return eliminate(uniform_samples(mesh, candidates, rng), count, surface_area(mesh));
}

}  // namespace prehend::geometry
