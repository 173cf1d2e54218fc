// The exact diameter of a point set by branch and bound over a grid of cells: a lower bound L
// from a double farthest-point sweep, then every pair of non-empty cells whose bounding boxes
// can hold two points farther apart than L is checked point by point, the most promising pair
// first; pairs that cannot beat the current L are never opened. The answer is the true maximum
// (every pair of points is either checked or proven not to exceed L).
#include "prehend/features/shot.h"

#include <algorithm>
#include <cmath>

namespace prehend::features {

namespace {

using geometry::Vec3;

struct Cell {
  geometry::BoundingBox box;
  std::vector<std::uint32_t> members;
};

// The largest distance between a point of box a and a point of box b, squared.
double max_sq_dist(const geometry::BoundingBox& a, const geometry::BoundingBox& b) {
  double s = 0.0;
  for (int d = 0; d < 3; ++d) {
    const double span = std::max(a.max[d] - b.min[d], b.max[d] - a.min[d]);
    s += span * span;
  }
  return s;
}

std::size_t farthest_from(const std::vector<Vec3>& points, const Vec3& q, double& sq) {
  std::size_t best = 0;
  sq = -1.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double s = (points[i] - q).squaredNorm();
    if (s > sq) {
      sq = s;
      best = i;
    }
  }
  return best;
}

}  // namespace

double diameter(const std::vector<Vec3>& points) {
  if (points.size() < 2) return 0.0;
  // Lower bound: two farthest-point sweeps.
  double best_sq = 0.0;
  const std::size_t a = farthest_from(points, points[0], best_sq);
  farthest_from(points, points[a], best_sq);

  const geometry::BoundingBox box = geometry::bounding_box(points);
  const Vec3 size = box.size();
  const double extent = std::max({size.x(), size.y(), size.z()});
  if (!(extent > 0.0)) return 0.0;
  // About cbrt(n / 16) cells a side on the longest axis, cubic cells, at most 24.
  const int per_side = std::clamp(static_cast<int>(std::cbrt(points.size() / 16.0)), 1, 24);
  const double cell_m = extent / per_side;
  int dims[3];
  for (int d = 0; d < 3; ++d) dims[d] = std::max(1, static_cast<int>(std::ceil(size[d] / cell_m)));
  std::vector<Cell> grid(static_cast<std::size_t>(dims[0]) * dims[1] * dims[2]);
  for (std::size_t i = 0; i < points.size(); ++i) {
    int c[3];
    for (int d = 0; d < 3; ++d)
      c[d] = std::clamp(static_cast<int>((points[i][d] - box.min[d]) / cell_m), 0, dims[d] - 1);
    Cell& cell = grid[(static_cast<std::size_t>(c[0]) * dims[1] + c[1]) * dims[2] + c[2]];
    cell.box.extend(points[i]);
    cell.members.push_back(static_cast<std::uint32_t>(i));
  }
  std::vector<const Cell*> cells;
  for (const Cell& c : grid)
    if (!c.members.empty()) cells.push_back(&c);

  struct Pair {
    double bound_sq;
    std::uint32_t i, j;
  };
  std::vector<Pair> pairs;
  for (std::uint32_t i = 0; i < cells.size(); ++i)
    for (std::uint32_t j = i; j < cells.size(); ++j) {
      const double bound = max_sq_dist(cells[i]->box, cells[j]->box);
      if (bound > best_sq) pairs.push_back({bound, i, j});
    }
  std::sort(pairs.begin(), pairs.end(),
            [](const Pair& x, const Pair& y) { return x.bound_sq > y.bound_sq; });
  for (const Pair& pair : pairs) {
    if (pair.bound_sq <= best_sq) break;  // sorted: no later pair can do better
    const Cell& ci = *cells[pair.i];
    const Cell& cj = *cells[pair.j];
    for (std::uint32_t p : ci.members) {
      const Vec3& x = points[p];
      for (std::uint32_t q : cj.members) best_sq = std::max(best_sq, (x - points[q]).squaredNorm());
    }
  }
  return std::sqrt(best_sq);
}

}  // namespace prehend::features
