#include "prehend/robot/triplet_search.h"

#include "prehend/error.h"
#include "prehend/geometry/knn.h"
#include "prehend/geometry/parallel.h"
#include "prehend/geometry/random.h"

#include <algorithm>
#include <limits>
#include <string>

namespace prehend::robot {
namespace {

void require_points(std::span<const Contact> points) {
  if (points.size() < 3)
    throw InputError("graspable points",
                     "need at least 3 points for a contact triplet, got " +
                         std::to_string(points.size()));
}

// Makes the three indices distinct by redrawing repeated slots uniformly.
void make_distinct(TripletIndex& t, std::uint64_t n, geometry::Random& rng) {
  while (t[1] == t[0]) t[1] = static_cast<std::uint32_t>(rng.index(n));
  while (t[2] == t[0] || t[2] == t[1]) t[2] = static_cast<std::uint32_t>(rng.index(n));
}

TripletIndex random_triplet(std::uint64_t n, geometry::Random& rng) {
  TripletIndex t{static_cast<std::uint32_t>(rng.index(n)), static_cast<std::uint32_t>(rng.index(n)),
                 static_cast<std::uint32_t>(rng.index(n))};
  make_distinct(t, n, rng);
  return t;
}

// The first iteration whose best cost already equals the final best.
int converged_at(const std::vector<double>& history) {
  if (history.empty()) return 0;
  const double final_best = history.back();
  int i = static_cast<int>(history.size()) - 1;
  while (i > 0 && history[i - 1] == final_best) --i;
  return i;
}

}  // namespace

TripletCost triplet_cost_at(std::span<const Contact> points, const TripletIndex& t,
                            const TripletSearchOptions& options) {
  const Triplet c = {points[t[0]], points[t[1]], points[t[2]]};
  return triplet_cost(c, options.friction, options.cost);
}

TripletSearchResult dpso_triplet_search(std::span<const Contact> points,
                                        const TripletSearchOptions& options) {
  require_points(points);
  PREHEND_CHECK(options.particles >= 1 && options.max_iterations >= 0, "bad DPSO sizes");
  const std::uint64_t n = points.size();
  geometry::Random rng(options.seed);

  // The k nearest points of every point: the moves "next to" a point.
  std::vector<Vec3> positions;
  positions.reserve(n);
  for (const Contact& c : points) positions.push_back(c.position_m);
  const geometry::PointKdTree tree(positions);
  const std::size_t k = std::clamp<std::size_t>(options.neighbours, 1, n);
  std::vector<std::vector<std::uint32_t>> near(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (const geometry::Neighbor& nb : tree.knn(positions[i], k)) near[i].push_back(nb.index);
  }
  auto next_to = [&](std::uint32_t i) { return near[i][rng.index(near[i].size())]; };

  TripletSearchResult r;
  const int p = options.particles;
  std::vector<TripletIndex> x(p), personal(p);
  std::vector<double> personal_cost(p);
  double best_cost = std::numeric_limits<double>::infinity();
  for (int i = 0; i < p; ++i) {
    x[i] = personal[i] = random_triplet(n, rng);
    const TripletCost c = triplet_cost_at(points, x[i], options);
    ++r.evaluations;
    personal_cost[i] = c.total;
    if (c.total < best_cost) {
      best_cost = c.total;
      r.best = x[i];
      r.cost = c;
    }
  }
  r.best_cost_per_iteration.push_back(best_cost);

  int stall = 0;
  for (int it = 1; it <= options.max_iterations && stall < options.stall_iterations; ++it) {
    const TripletIndex global = r.best;  // the swarm's best at the start of the iteration
    for (int i = 0; i < p; ++i) {
      for (int d = 0; d < 3; ++d) {
        const double u = rng.uniform();
        if (u < options.p_random) {
          x[i][d] = static_cast<std::uint32_t>(rng.index(n));
        } else if (u < options.p_random + options.p_global) {
          x[i][d] = next_to(global[d]);
        } else if (u < options.p_random + options.p_global + options.p_personal) {
          x[i][d] = next_to(personal[i][d]);
        } else {
          x[i][d] = next_to(x[i][d]);
        }
      }
      make_distinct(x[i], n, rng);
      const TripletCost c = triplet_cost_at(points, x[i], options);
      ++r.evaluations;
      if (c.total < personal_cost[i]) {
        personal_cost[i] = c.total;
        personal[i] = x[i];
      }
      if (c.total < best_cost) {
        best_cost = c.total;
        r.best = x[i];
        r.cost = c;
      }
    }
    stall = best_cost < r.best_cost_per_iteration.back() ? 0 : stall + 1;
    r.best_cost_per_iteration.push_back(best_cost);
    r.iterations = it;
  }
  r.converged_iteration = converged_at(r.best_cost_per_iteration);
  return r;
}

TripletSearchResult random_triplet_search(std::span<const Contact> points, long evaluations,
                                          const TripletSearchOptions& options) {
  require_points(points);
  PREHEND_CHECK(evaluations >= 1 && options.particles >= 1, "bad random search sizes");
  geometry::Random rng(options.seed);
  TripletSearchResult r;
  double best_cost = std::numeric_limits<double>::infinity();
  for (long e = 0; e < evaluations; ++e) {
    const TripletIndex t = random_triplet(points.size(), rng);
    const TripletCost c = triplet_cost_at(points, t, options);
    ++r.evaluations;
    if (c.total < best_cost) {
      best_cost = c.total;
      r.best = t;
      r.cost = c;
    }
    if ((e + 1) % options.particles == 0 || e + 1 == evaluations) {
      r.best_cost_per_iteration.push_back(best_cost);
    }
  }
  r.iterations = static_cast<int>(r.best_cost_per_iteration.size()) - 1;
  r.converged_iteration = converged_at(r.best_cost_per_iteration);
  return r;
}

TripletSearchResult exhaustive_triplet_search(std::span<const Contact> points,
                                              const TripletSearchOptions& options) {
  require_points(points);
  const std::uint32_t n = static_cast<std::uint32_t>(points.size());
  struct Best {
    double cost = std::numeric_limits<double>::infinity();
    TripletIndex t{0, 0, 0};
    long evaluations = 0;
  };
  // One chunk per first index i; each thread keeps its best, merged in order afterwards, so the
  // result does not depend on the thread count (ties go to the lexicographically first).
  std::vector<Best> per_i(n);
  geometry::parallel_for(n, options.threads, 1, [&](std::size_t begin, std::size_t end, unsigned) {
    for (std::size_t i = begin; i < end; ++i) {
      Best& b = per_i[i];
      for (std::uint32_t j = static_cast<std::uint32_t>(i) + 1; j < n; ++j) {
        for (std::uint32_t k = j + 1; k < n; ++k) {
          const TripletIndex t{static_cast<std::uint32_t>(i), j, k};
          const double c = triplet_cost_at(points, t, options).total;
          ++b.evaluations;
          if (c < b.cost) {
            b.cost = c;
            b.t = t;
          }
        }
      }
    }
  });
  TripletSearchResult r;
  Best best;
  for (const Best& b : per_i) {
    r.evaluations += b.evaluations;
    if (b.cost < best.cost) best = b;
  }
  r.best = best.t;
  r.cost = triplet_cost_at(points, best.t, options);
  r.best_cost_per_iteration = {r.cost.total};
  return r;
}

}  // namespace prehend::robot
