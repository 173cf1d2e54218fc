// The contact-triplet search of seed 001, Eq. 6 (w C + A + FC, w = 0.8), over a set of
// graspable points with normals: discrete particle swarm optimisation (DPSO), and random and
// exhaustive search as references (docs/grasp-mechanics.md, "Triplet search").
#pragma once

#include "prehend/robot/force_closure.h"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace prehend::robot {

using TripletIndex = std::array<std::uint32_t, 3>;  // three distinct indices into the points

struct TripletSearchOptions {
  FrictionOptions friction;  // mu of the force-closure test
  TripletCostOptions cost;   // D, B, a_min, a_max, w of Eq. 3-6
  int particles = 20;        // DPSO swarm size
  int max_iterations = 100;  // DPSO iterations at most
  int stall_iterations = 20; // stop when the best cost has not improved for this many iterations
  double p_global = 0.4;     // per slot: probability to move next to the swarm's best point
  double p_personal = 0.3;   // ... next to the particle's own best point
  double p_random = 0.05;    // ... to a uniformly random point (mutation); otherwise next to itself
  int neighbours = 8;        // "next to": one of the k nearest points (k-d tree), itself included
  std::uint64_t seed = 1;    // the search's random generator
  unsigned threads = 1;      // exhaustive search only (geometry::parallel_for; 0 = all cores)
};

struct TripletSearchResult {
  TripletIndex best{0, 0, 0};
  TripletCost cost;                              // Eq. 3-6 of the best triplet
  std::vector<double> best_cost_per_iteration;   // [0]: after initialisation, then one per iteration
  int iterations = 0;          // iterations run (DPSO; random search: batches of `particles`)
  int converged_iteration = 0; // first iteration whose best cost equals the final best
  long evaluations = 0;        // Eq. 6 evaluations

  /// The best triplet is in force closure and spans an area the hand reaches (FC = A = 0).
  bool found() const { return cost.closure == 0 && cost.area == 0; }
};

/// Eq. 6 for the triplet `t` of `points`.
TripletCost triplet_cost_at(std::span<const Contact> points, const TripletIndex& t,
                            const TripletSearchOptions& options);

/// DPSO (our reading of the seed's ref. [22], docs): each particle is a triplet of indices; per
/// iteration each of its three slots moves next to the global best's point in that slot, next
/// to its personal best's, next to itself, or anywhere, with the probabilities above.
/// Throws InputError with fewer than 3 points.
[[nodiscard]] TripletSearchResult dpso_triplet_search(std::span<const Contact> points,
                                                      const TripletSearchOptions& options = {});

/// `evaluations` uniformly random distinct triplets; the history has one entry per batch of
/// `options.particles` evaluations, so it lines up with DPSO's iterations.
[[nodiscard]] TripletSearchResult random_triplet_search(std::span<const Contact> points,
                                                        long evaluations,
                                                        const TripletSearchOptions& options = {});

/// Every triplet i < j < k (n choose 3 evaluations; keep n small). The lowest cost, ties to the
/// lexicographically first triplet.
[[nodiscard]] TripletSearchResult exhaustive_triplet_search(
    std::span<const Contact> points, const TripletSearchOptions& options = {});

}  // namespace prehend::robot
