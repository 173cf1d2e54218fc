#include "prehend/robot/force_closure.h"

#include "prehend/error.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace prehend::robot {

using geometry::Vec3;
namespace {

constexpr double kTol = 1e-12;  // on unit vectors and length-normalised quantities

Eigen::Matrix3d skew(const Vec3& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

double max_edge_m(const Triplet& c) {
  return std::max({(c[1].position_m - c[0].position_m).norm(),
                   (c[2].position_m - c[1].position_m).norm(),
                   (c[0].position_m - c[2].position_m).norm()});
}

Vec3 centroid_m(const Triplet& c) {
  return (c[0].position_m + c[1].position_m + c[2].position_m) / 3.0;
}

// Hard-finger grasp matrix G (6 x 9): contact i maps its force f_i to (f_i, (p_i - c) x f_i / L).
// Positions are taken about the triplet's centroid and divided by its longest edge so that the
// rank tolerance does not depend on the object's size or placement. Rank 6 iff not collinear.
bool grasp_matrix_full_rank(const Triplet& c) {
  const double length_m = max_edge_m(c);
  if (!(length_m > 0)) return false;
  const Vec3 center = centroid_m(c);
  Eigen::Matrix<double, 6, 9> g;
  for (int i = 0; i < 3; ++i) {
    g.block<3, 3>(0, 3 * i).setIdentity();
    g.block<3, 3>(3, 3 * i) = skew((c[i].position_m - center) / length_m);
  }
  const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 9>> svd(g);
  const auto& s = svd.singularValues();
  return s(5) > 1e-9 * s(0);
}

// The friction cone around the inward axis a (half-angle alpha) cut by the plane through its
// apex with unit normal z. With a = a_p + a_z z and beta the angle between a and the plane
// (sin beta = |a_z|), the plane meets the cone's interior iff beta < alpha; the two bounding unit
// vectors are cos(t) u +- sin(t) v with u = a_p / |a_p|, v = z x u and cos t = cos alpha / cos beta
// (from d . a = cos alpha).
PlanarCone cut_cone(const Vec3& axis_in, double half_angle_rad, const Vec3& z) {
  PlanarCone cone;
  const double a_z = axis_in.dot(z);
  if (!(std::abs(a_z) < std::sin(half_angle_rad) - kTol)) return cone;
  const Vec3 a_p = axis_in - a_z * z;
  const double cos_beta = a_p.norm();
  const Vec3 u = a_p / cos_beta;
  const Vec3 v = z.cross(u);
  const double cos_t = std::min(1.0, std::cos(half_angle_rad) / cos_beta);
  const double sin_t = std::sqrt(std::max(0.0, 1 - cos_t * cos_t));
  cone.cut = true;
  cone.edge_a = cos_t * u - sin_t * v;
  cone.edge_b = cos_t * u + sin_t * v;
  return cone;
}

// Planar force closure: the 2-D wrenches (f_x, f_y, q x f) of the six cone edges positively span
// R^3, i.e. no closed half-space {x : c . x >= 0}, c != 0, holds them all. If one exists, it can
// be turned until its plane holds two independent wrenches (a facet of the cone they generate),
// so trying c = w_i x w_j for every pair decides it exactly (Goldman-Tucker; docs).
bool positively_span_r3(const std::array<Vec3, 6>& w) {
  bool any_pair = false;
  for (int i = 0; i < 6; ++i) {
    for (int j = i + 1; j < 6; ++j) {
      Vec3 c = w[i].cross(w[j]);
      const double n = c.norm();
      if (n < 1e-9) continue;
      any_pair = true;
      c /= n;
      bool pos = false, neg = false;
      for (const Vec3& x : w) {
        const double s = c.dot(x);
        pos |= s > kTol;
        neg |= s < -kTol;
      }
      if (!pos || !neg) return false;  // all wrenches in one closed half-space
    }
  }
  return any_pair;
}

bool strictly_inside(const PlanarCone& cone, const Vec3& direction) {
  if (!cone.cut) return false;
  const Vec3 bisector = (cone.edge_a + cone.edge_b).normalized();
  return direction.normalized().dot(bisector) > cone.edge_a.dot(bisector) + kTol;
}

std::array<double, 3> triangle_angles_rad(const Triplet& c) {
  std::array<double, 3> an{};
  for (int i = 0; i < 3; ++i) {
    const Vec3 a = c[(i + 1) % 3].position_m - c[i].position_m;
    const Vec3 b = c[(i + 2) % 3].position_m - c[i].position_m;
    an[i] = std::atan2(a.cross(b).norm(), a.dot(b));
  }
  return an;
}

}  // namespace

PlanarClosure planar_force_closure(const Triplet& contacts, const FrictionOptions& friction) {
  PREHEND_CHECK(friction.mu >= 0, "mu must be non-negative");
  PlanarClosure r;
  r.full_rank = grasp_matrix_full_rank(contacts);
  if (!r.full_rank) return r;
  const Vec3 z = (contacts[1].position_m - contacts[0].position_m)
                     .cross(contacts[2].position_m - contacts[0].position_m)
                     .normalized();
  r.plane_normal = z;
  const double alpha = std::atan(friction.mu);
  bool all_cut = true;
  for (int i = 0; i < 3; ++i) {
    r.cones[i] = cut_cone(-contacts[i].normal_out.normalized(), alpha, z);
    all_cut &= r.cones[i].cut;
  }
  if (!all_cut) return r;

  // Planar wrenches in the contact plane: frame (e1, e2), torque about the triplet's centroid
  // divided by its longest edge (any reference and scale give the same answer: both are
  // invertible linear maps of wrench space).
  const Vec3 e1 = (contacts[1].position_m - contacts[0].position_m).normalized();
  const Vec3 e2 = z.cross(e1);
  const Vec3 center = centroid_m(contacts);
  const double length_m = max_edge_m(contacts);
  std::array<Vec3, 6> w;
  for (int i = 0; i < 3; ++i) {
    const Vec3 q = (contacts[i].position_m - center) / length_m;
    const double qx = q.dot(e1), qy = q.dot(e2);
    for (int k = 0; k < 2; ++k) {
      const Vec3& d = k == 0 ? r.cones[i].edge_a : r.cones[i].edge_b;
      const double fx = d.dot(e1), fy = d.dot(e2);
      w[2 * i + k] = Vec3(fx, fy, qx * fy - qy * fx);
    }
  }
  r.force_closure = positively_span_r3(w);
  return r;
}

int counter_overlapping_pairs(const Triplet& contacts, const FrictionOptions& friction) {
  const PlanarClosure pc = planar_force_closure(contacts, friction);
  if (!pc.full_rank) return 0;
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const Vec3 d = contacts[j].position_m - contacts[i].position_m;
    n += strictly_inside(pc.cones[i], d) && strictly_inside(pc.cones[j], -d);
  }
  return n;
}

double grasp_shape_cost(const Triplet& contacts, const FrictionOptions& friction) {
  const int n_co = counter_overlapping_pairs(contacts, friction);
  const auto an = triangle_angles_rad(contacts);
  if (n_co == 1 || n_co == 2) return 0.0;
  if (n_co == 0) return *std::min_element(an.begin(), an.end());
  return 2 * std::atan(friction.mu) - *std::max_element(an.begin(), an.end());
}

TripletCost triplet_cost(const Triplet& contacts, const FrictionOptions& friction,
                         const TripletCostOptions& options) {
  TripletCost c;
  const bool closure = planar_force_closure(contacts, friction).force_closure;
  // Eq. 3 as printed reads D x 1{PN is force closure}; the text says the large cost goes to
  // triplets that fail, so we charge D x 1{not force closure} (docs/grasp-mechanics.md).
  c.closure = closure ? 0.0 : options.closure_penalty;
  c.counter_overlapping = counter_overlapping_pairs(contacts, friction);
  c.shape = grasp_shape_cost(contacts, friction);
  c.area_m2 = 0.5 * (contacts[1].position_m - contacts[0].position_m)
                        .cross(contacts[2].position_m - contacts[0].position_m)
                        .norm();
  const geometry::Vec3 &a = contacts[0].position_m, &b = contacts[1].position_m,
                       &d = contacts[2].position_m;
  c.longest_side_m = std::max({(b - a).norm(), (d - b).norm(), (a - d).norm()});
  const bool spans = c.area_m2 >= options.min_area_m2 && c.area_m2 <= options.max_area_m2 &&
                     c.longest_side_m <= options.max_side_m;
  c.area = spans ? 0.0 : options.area_penalty;
  c.total = options.shape_weight * c.shape + c.area + c.closure;
  return c;
}

}  // namespace prehend::robot
