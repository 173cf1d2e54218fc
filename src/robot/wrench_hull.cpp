// The only file that sees Qhull (its reentrant C API: libqhullcpp does not build as C++20).
#include "prehend/robot/wrench_hull.h"

#include "prehend/error.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace prehend::robot {
namespace {

// Qhull writes its diagnostics (e.g. "initial simplex is flat" for wrenches spanning < 6
// dimensions, which we report as hull_full_dimensional = false) to this stream.
FILE* qhull_messages() {
  static FILE* sink = std::fopen("/dev/null", "w");
  return sink ? sink : stderr;
}

// Unit tangents (t1, t2) completing the unit normal n to a right-handed frame.
void tangent_basis(const Vec3& n, Vec3& t1, Vec3& t2) {
  const Vec3 helper = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  t1 = n.cross(helper).normalized();
  t2 = n.cross(t1);
}

// One Qhull run; false if Qhull stopped with an error (flat input or a precision error).
bool build_hull(std::vector<coordT>& coords, int dim, int n, bool merged, double tolerance,
                HullQuality& q) {
  q = {};
  qhT qh_qh;
  qhT* qh = &qh_qh;
  qh_zero(qh, qhull_messages());
  char flags_merged[] = "qhull Pp";  // Pp: no precision warnings
  char flags_fast[] = "qhull Pp Q0";
  const int exitcode = qh_new_qhull(qh, dim, n, coords.data(), False,
                                    merged ? flags_merged : flags_fast, nullptr, qhull_messages());
  if (exitcode == 0) {
    q.hull_full_dimensional = true;
    double eps = std::numeric_limits<double>::infinity();
    facetT* facet;
    FORALLfacets {
      // Facet plane: normal . x + offset = 0 with a unit outward normal, so the origin's signed
      // distance inside is -offset.
      eps = std::min(eps, -facet->offset);
      ++q.facets;
    }
    q.epsilon = q.facets > 0 ? eps : 0.0;
    q.force_closure = q.epsilon > tolerance;
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  assert(curlong == 0 && totlong == 0);  // Qhull freed everything it allocated
  return exitcode == 0;
}

}  // namespace

std::vector<Wrench> primitive_wrenches(std::span<const Contact> contacts,
                                       const FrictionOptions& friction,
                                       const WrenchSpaceOptions& options) {
  PREHEND_CHECK(options.cone_edges >= 3, "cone_edges must be at least 3");
  PREHEND_CHECK(options.torque_length_m > 0, "torque_length_m must be positive");
  PREHEND_CHECK(friction.mu >= 0, "mu must be non-negative");
  const int m = friction.mu > 0 ? options.cone_edges : 1;
  std::vector<Wrench> w;
  w.reserve(contacts.size() * m);
  for (const Contact& c : contacts) {
    const Vec3 n = c.normal_out.normalized();
    Vec3 t1, t2;
    tangent_basis(n, t1, t2);
    const Vec3 r = (c.position_m - options.centroid_m) / options.torque_length_m;
    for (int k = 0; k < m; ++k) {
      const double theta = 2 * std::numbers::pi * k / m;
      // Pushing inwards (-n) with unit normal force and tangential force mu: an edge of the
      // true cone, so the m-sided pyramid is inscribed in it.
      const Vec3 f = -n + friction.mu * (std::cos(theta) * t1 + std::sin(theta) * t2);
      Wrench wr;
      wr << f, r.cross(f);
      w.push_back(wr);
    }
  }
  return w;
}

HullQuality origin_in_hull(std::span<const Eigen::VectorXd> points, double tolerance,
                           HullMerge merge) {
  HullQuality q;
  if (points.empty()) return q;
  const int dim = static_cast<int>(points[0].size());
  PREHEND_CHECK(dim >= 2 && dim <= 8, "hull dimension must be 2..8");
  const int n = static_cast<int>(points.size());
  if (n < dim + 1) return q;
  std::vector<coordT> coords(static_cast<std::size_t>(n) * dim);
  for (int i = 0; i < n; ++i) {
    PREHEND_CHECK(points[i].size() == dim, "all hull points need the same dimension");
    std::copy(points[i].data(), points[i].data() + dim, coords.data() + std::size_t(i) * dim);
  }

  // Fast path without facet merging ("Q0", about 3x faster on 6-D wrench sets); Qhull reports
  // a precision error instead of a wrong hull, and then we build it again with its default
  // merging (Qx in 5-D and up), which handles near-degenerate input.
  const bool first_merged = merge == HullMerge::kAlways;
  if (!build_hull(coords, dim, n, first_merged, tolerance, q) && !first_merged) {
    build_hull(coords, dim, n, true, tolerance, q);
  }
  return q;
}

HullQuality wrench_hull_quality(std::span<const Contact> contacts, const FrictionOptions& friction,
                                const WrenchSpaceOptions& options) {
  const std::vector<Wrench> w = primitive_wrenches(contacts, friction, options);
  std::vector<Eigen::VectorXd> pts(w.begin(), w.end());
  return origin_in_hull(pts, 1e-9, options.merge);
}

}  // namespace prehend::robot
