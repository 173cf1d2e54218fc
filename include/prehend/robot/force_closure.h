// Seed 001's three-contact force-closure test and grasp costs (Eq. 3-5). The reading of the seed
// and the proofs the test rests on are in docs/grasp-mechanics.md.
#pragma once

#include "prehend/robot/contact.h"

#include <array>

namespace prehend::robot {

using Triplet = std::array<Contact, 3>;

/// One friction cone cut by the contact plane (the plane through the three contact points).
struct PlanarCone {
  bool cut = false;     // the plane passes through the cone's interior (two bounding vectors)
  geometry::Vec3 edge_a, edge_b;  // unit vectors bounding the cut, in the contact plane (valid if cut)
};

/// Everything the seed's test looks at, for reporting and for Eq. 4.
struct PlanarClosure {
  bool full_rank = false;            // the 6 x 9 hard-finger grasp matrix has rank 6
  std::array<PlanarCone, 3> cones;   // cone i cut by the contact plane
  bool force_closure = false;        // all three conditions hold (strictly)
  geometry::Vec3 plane_normal = geometry::Vec3::Zero();  // unit normal of the contact plane (zero if collinear)
};

/// The seed's three conditions (Section 5.1): full-rank grasp matrix; each friction cone cut by
/// the contact plane into two unit vectors; the six vectors give a planar force closure (the
/// planar primitive wrenches positively span R^3). Boundary cases (a cone tangent to the plane,
/// a wrench on the boundary) count as not in force closure.
[[nodiscard]] PlanarClosure planar_force_closure(const Triplet& contacts,
                                                 const FrictionOptions& friction = {});

/// Number of counter-overlapping cone pairs n_co in 0..3: pair (i, j) counter-overlaps when the
/// direction p_j - p_i lies strictly inside i's planar cone and p_i - p_j strictly inside j's
/// (our reading of seed 001's ref. [21], docs/grasp-mechanics.md). Cones not cut count as empty.
int counter_overlapping_pairs(const Triplet& contacts, const FrictionOptions& friction = {});

/// Costs of Eq. 3-6 of seed 001.
struct TripletCostOptions {
  double closure_penalty = 1e6;  // D of Eq. 3: cost of a triplet not in force closure
  double area_penalty = 1e6;     // B of Eq. 5: cost of a triangle the hand cannot span
  double min_area_m2 = 0.0;      // a_min of Eq. 5: smallest triangle the fingertips span, m^2
  double max_area_m2 = 1e300;  // a_max of Eq. 5: largest (the BH8 values come with the hand model)
  // Not in the seed: the longest side the fingertips span, m. Eq. 5 bounds the area only, so a
  // long thin triangle (two contacts a metre apart, the third near their line) passes it; the
  // hand cannot reach it. Charged B like an area out of range (docs/barrett-hand.md).
  double max_side_m = 1e300;
  double shape_weight = 0.8;   // w of Eq. 6 (seed: 0.8)
};

struct TripletCost {
  double closure = 0;           // FC(PN), Eq. 3: D if not in force closure, else 0
  double shape = 0;             // C(PN), Eq. 4, radians
  double area = 0;              // A(PN), Eq. 5
  double total = 0;             // w C + A + FC, Eq. 6
  int counter_overlapping = 0;  // n_co used by Eq. 4
  double area_m2 = 0;           // triangle area
  double longest_side_m = 0;    // the triangle's longest side
};

/// Eq. 4 of seed 001: 0 if n_co is 1 or 2, min angle if 0, 2 atan(mu) - max angle if 3 (radians).
double grasp_shape_cost(const Triplet& contacts, const FrictionOptions& friction = {});

/// Eq. 3-6 of seed 001 for one triplet.
TripletCost triplet_cost(const Triplet& contacts, const FrictionOptions& friction = {},
                         const TripletCostOptions& options = {});

}  // namespace prehend::robot
