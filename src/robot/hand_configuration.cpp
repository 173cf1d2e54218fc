// The only file that sees NLopt (its C API).
#include "prehend/robot/hand_configuration.h"

#include "prehend/error.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <nlopt.h>

namespace prehend::robot {

using geometry::Vec3;
namespace {

using Vec10 = Eigen::Matrix<double, 10, 1>;
using Jac = Eigen::Matrix<double, 3, 10>;

Eigen::Matrix3d skew(const Vec3& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

Eigen::Matrix3d exp_so3(const Vec3& w) {
  const double theta = w.norm();
  if (theta < 1e-15) return Eigen::Matrix3d::Identity() + skew(w);
  return Eigen::AngleAxisd(theta, w / theta).toRotationMatrix();
}

// Left Jacobian of SO(3): exp(w + dw) = exp(J_l(w) dw) exp(w) to first order.
Eigen::Matrix3d left_jacobian(const Vec3& w) {
  const double theta = w.norm();
  const Eigen::Matrix3d k = skew(w);
  if (theta < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * k + k * k / 6.0;
  const double t2 = theta * theta;
  return Eigen::Matrix3d::Identity() + (1 - std::cos(theta)) / t2 * k +
         (theta - std::sin(theta)) / (t2 * theta) * k * k;
}

// Every chain point of the hand in the object frame with its 3 x 10 Jacobian.
struct ChainPoint {
  Vec3 p;
  Jac j;
};
struct Kinematics {
  std::array<std::array<ChainPoint, 5>, 3> finger;  // base, knuckle, distal, tip_end, fingertip
};

Kinematics kinematics(const Vec10& x, const Eigen::Matrix3d& base, const BarrettHandModel& hand) {
  const Vec3 t = x.head<3>();
  const Vec3 w = x.segment<3>(3);
  const Eigen::Matrix3d rot = exp_so3(w) * base;
  const Eigen::Matrix3d jl = left_jacobian(w);
  Kinematics k;
  for (int f = 0; f < 3; ++f) {
    const FingerChainHandFrame c = finger_chain_hand_frame(hand, f, x(6), x(7 + f));
    for (int i = 0; i < 5; ++i) {
      const Vec3 rp = rot * c.points_m[i];
      ChainPoint& cp = k.finger[f][i];
      cp.p = t + rp;
      cp.j.setZero();
      cp.j.block<3, 3>(0, 0).setIdentity();
      cp.j.block<3, 3>(0, 3) = -skew(rp) * jl;
      cp.j.col(6) = rot * c.d_spread[i];
      cp.j.col(7 + f) = rot * c.d_proximal[i];
    }
  }
  return k;
}

std::vector<Vec3> strided(std::span<const Vec3> cloud, int count) {
  std::vector<Vec3> out;
  if (count <= 0 || cloud.empty()) return out;
  const std::size_t n = cloud.size();
  const std::size_t m = std::min<std::size_t>(n, static_cast<std::size_t>(count));
  out.reserve(m);
  for (std::size_t i = 0; i < m; ++i) out.push_back(cloud[i * n / m]);
  return out;
}

// The points the penalty looks at: an even subsample of the cloud and, denser, the cloud near
// the contacts, where the distal links come closest to the surface.
std::vector<Vec3> collision_set(std::span<const Vec3> cloud, const Triplet& contacts,
                                const HandConfigurationOptions& o) {
  std::vector<Vec3> out = strided(cloud, o.collision_points);
  std::vector<Vec3> near;
  const double r2 = o.near_contact_m * o.near_contact_m;
  for (const Vec3& p : cloud) {
    for (const Contact& c : contacts) {
      if ((p - c.position_m).squaredNorm() < r2) {
        near.push_back(p);
        break;
      }
    }
  }
  const std::vector<Vec3> picked = strided(near, o.near_contact_points);
  out.insert(out.end(), picked.begin(), picked.end());
  return out;
}

struct Problem {
  Eigen::Matrix3d base_rot;
  Eigen::Quaterniond base;
  const Triplet* contacts;
  std::array<int, 3> assign;
  std::span<const Vec3> collision_points;
  const HandConfigurationOptions* options;
  const CloudEllipsoid* ellipsoid;
  Eigen::Matrix3d d_inv;
  long evaluations = 0;
};

double objective_cb(unsigned n, const double* x, double* grad, void* data) {
  auto* pb = static_cast<Problem*>(data);
  ++pb->evaluations;
  const Vec10 xv = Eigen::Map<const Vec10>(x);
  const HandObjective o = hand_objective(xv, pb->base, *pb->contacts, pb->assign,
                                         pb->collision_points, *pb->options);
  if (grad) Eigen::Map<Vec10>{grad} = o.gradient;
  return o.value;
}

// Eq. 7's constraint as NLopt's c(x) <= 0: 1 - (p - mean)^T D^-1 (p - mean).
double ellipsoid_cb(unsigned n, const double* x, double* grad, void* data) {
  auto* pb = static_cast<Problem*>(data);
  const Vec3 d = Eigen::Map<const Vec3>(x) - pb->ellipsoid->mean_m;
  const Vec3 g = pb->d_inv * d;
  if (grad) {
    std::fill(grad, grad + n, 0.0);
    Eigen::Map<Vec3>{grad} = -2 * g;
  }
  return 1 - d.dot(g);
}

TableDepths table_depths_at(const Vec10& x, const Eigen::Matrix3d& base, const HandConfigurationOptions& options);

// The table's constraints as NLopt's c(x) <= 0 (one per row of TableDepths).
void table_cb(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* pb = static_cast<Problem*>(data);
  const TableDepths t = table_depths_at(Eigen::Map<const Vec10>(x), pb->base_rot, *pb->options);
  Eigen::Map<Eigen::Matrix<double, TableDepths::kRows, 1>>{result} = t.value;
  // NLopt's gradient is m x n row-major: row i is the gradient of constraint i.
  if (grad) Eigen::Map<Eigen::Matrix<double, TableDepths::kRows, 10, Eigen::RowMajor>>{grad} = t.gradient;
  (void)m, (void)n;
}

// One SLSQP run from x; returns the final parameters.
Vec10 solve(Problem& pb, Vec10 x, const Vec10& lower, const Vec10& upper) {
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, 10);
  PREHEND_CHECK(opt != nullptr, "nlopt_create failed");
  nlopt_set_lower_bounds(opt, lower.data());
  nlopt_set_upper_bounds(opt, upper.data());
  nlopt_set_min_objective(opt, objective_cb, &pb);
  nlopt_add_inequality_constraint(opt, ellipsoid_cb, &pb, 1e-9);
  const std::vector<double> table_tol(TableDepths::kRows, 1e-6);
  if (pb.options->table.active() && pb.options->table_constraints)
    nlopt_add_inequality_mconstraint(opt, TableDepths::kRows, table_cb, &pb, table_tol.data());
  nlopt_set_maxeval(opt, pb.options->max_evaluations);
  nlopt_set_ftol_abs(opt, 1e-14);
  nlopt_set_xtol_rel(opt, 1e-10);
  x = x.cwiseMax(lower).cwiseMin(upper);
  double f = 0;
  nlopt_optimize(opt, x.data(), &f);  // failures (roundoff) keep the last point: we score it
  nlopt_destroy(opt);
  return x;
}

Vec3 centroid(const Triplet& c) {
  return (c[0].position_m + c[1].position_m + c[2].position_m) / 3.0;
}

// Better: success first, then the smaller objective.
bool better(const HandConfiguration& a, const HandConfiguration& b) {
  if (a.success != b.success) return a.success;
  return a.objective_m < b.objective_m;
}

}  // namespace

double CloudEllipsoid::mahalanobis2(const Vec3& p_m) const {
  const Vec3 d = p_m - mean_m;
  return d.dot(covariance_m2.ldlt().solve(d));
}

CloudEllipsoid cloud_ellipsoid(std::span<const Vec3> cloud_m) {
  if (cloud_m.empty()) throw InputError("point cloud", "no points");
  CloudEllipsoid e;
  e.mean_m.setZero();
  for (const Vec3& p : cloud_m) e.mean_m += p;
  e.mean_m /= static_cast<double>(cloud_m.size());
  e.covariance_m2.setZero();
  for (const Vec3& p : cloud_m) e.covariance_m2 += (p - e.mean_m) * (p - e.mean_m).transpose();
  e.covariance_m2 /= static_cast<double>(cloud_m.size());
  const double scale = std::max(e.covariance_m2.trace(), 1e-12);
  e.covariance_m2 += 1e-9 * scale * Eigen::Matrix3d::Identity();
  return e;
}

HandPose pose_from_parameters(const Vec10& x, const Eigen::Quaterniond& base) {
  HandPose pose;
  pose.wrist_position_m = x.head<3>();
  pose.orientation = Eigen::Quaterniond(exp_so3(x.segment<3>(3)) * base.toRotationMatrix());
  pose.orientation.normalize();
  pose.joints.spread_rad = x(6);
  pose.joints.proximal_rad = {x(7), x(8), x(9)};
  return pose;
}

namespace {

// Soft penalty on the finger links: weight x sum over points and links of (radius - distance)^2
// where positive. By the envelope theorem d distance / d a = -(p - c)/|p - c| (1 - t) and
// d / d b = -(p - c)/|p - c| t, c = a + t (b - a) the closest point.
void add_link_penalty(const Kinematics& k, std::span<const Vec3> points, const HandConfigurationOptions& options,
                      HandObjective& o) {
  const double radius = options.hand.link_radius_m;
  for (int f = 0; f < 3; ++f) {
    for (int l = 0; l < 3; ++l) {
      const ChainPoint& a = k.finger[f][l];
      const ChainPoint& b = k.finger[f][l + 1];
      const Vec3 ab = b.p - a.p;
      const double len2 = ab.squaredNorm();
      for (const Vec3& p : points) {
        const double t = len2 > 0 ? std::clamp((p - a.p).dot(ab) / len2, 0.0, 1.0) : 0.0;
        const Vec3 pc = p - (a.p + t * ab);
        const double d = pc.norm();
        const double depth = radius - d;
        if (depth <= 0 || d < 1e-12) continue;
        o.value += options.collision_weight * depth * depth;
        const Vec3 u = pc / d;  // d depth / d a = u (1 - t), d depth / d b = u t
        o.gradient += options.collision_weight * 2 * depth *
                      ((1 - t) * a.j.transpose() * u + t * b.j.transpose() * u);
      }
    }
  }
}

// Issue 16: the palm cylinder (wrist to palm surface along the approach a, radius palm_radius_m)
// penalised like the links, so Eq. 7 does not put the palm inside the object. A point at
// d = p - wrist has axial z = d . a and radial r = |d - z a|; its depth is the least of
// R - r, z and L - z. With the rotation increment w (da = (J_l dw) x a): dz/dt = -a,
// dz/dw = J_l^T (a x d); d(R - r)/dt = r_hat, d(R - r)/dw = z J_l^T (a x r_hat).
void add_palm_penalty(const Vec10& x, const Eigen::Matrix3d& base, std::span<const Vec3> points,
                      const HandConfigurationOptions& options, HandObjective& o) {
  const Vec3 t = x.head<3>();
  const Vec3 w = x.segment<3>(3);
  const Vec3 a = exp_so3(w) * base.col(2);
  const Eigen::Matrix3d jl_t = left_jacobian(w).transpose();
  const double radius = options.hand.palm_radius_m, length = options.hand.palm_surface_m;
  for (const Vec3& p : points) {
    const Vec3 d = p - t;
    const double z = d.dot(a);
    const Vec3 rv = d - z * a;
    const double r = rv.norm();
    const double depth = std::min({radius - r, z, length - z});
    if (depth <= 0) continue;
    Vec3 g_t, g_w;
    if (depth == z) {
      g_t = -a, g_w = jl_t * a.cross(d);
    } else if (depth == length - z) {
      g_t = a, g_w = -(jl_t * a.cross(d));
    } else {
      if (r < 1e-12) continue;
      const Vec3 rh = rv / r;
      g_t = rh, g_w = z * (jl_t * a.cross(rh));
    }
    o.value += options.collision_weight * depth * depth;
    o.gradient.head<3>() += options.collision_weight * 2 * depth * g_t;
    o.gradient.segment<3>(3) += options.collision_weight * 2 * depth * g_w;
  }
}

// Issue 16: the table's depths as hand_below_table_m measures them, one per chain point of the
// configured hand and of the open hand (every proximal joint at 0: the hand as it arrives, before
// the fingers close from there, close_hand.h) with the link radius, and one per palm disc
// (wrist and palm surface, with the rim's reach R sqrt(1 - (a . up)^2) below the disc centre).
TableDepths table_depths_at(const Vec10& x, const Eigen::Matrix3d& base, const HandConfigurationOptions& options) {
  const SupportPlane& table = options.table;
  TableDepths t;
  int row = 0;
  Vec10 open = x;
  open.tail<3>().setZero();
  for (const Vec10* at : std::array<const Vec10*, 2>{&x, &open}) {
    const Kinematics k = kinematics(*at, base, options.hand);
    for (const auto& finger : k.finger)
      for (const ChainPoint& cp : finger) {
        t.value(row) = table.depth_m(cp.p) + options.hand.link_radius_m;
        t.gradient.row(row) = -(cp.j.transpose() * table.up).transpose();
        if (at == &open) t.gradient.row(row).tail<3>().setZero();  // the open fingers' joints are fixed
        ++row;
      }
  }
  const Vec3 w = x.segment<3>(3);
  const Eigen::Matrix3d rot = exp_so3(w) * base;
  const Eigen::Matrix3d jl = left_jacobian(w);
  const Vec3 a = rot.col(2);
  const double c = a.dot(table.up);
  const double sine = std::sqrt(std::max(0.0, 1 - c * c));
  const double rim = options.hand.palm_radius_m * sine;
  // d rim / d w = -R c / sine x J_l^T (a x up)
  const Vec3 d_rim = sine > 1e-9 ? Vec3(-options.hand.palm_radius_m * c / sine * (jl.transpose() * a.cross(table.up)))
                                 : Vec3::Zero();
  for (const double along : {0.0, options.hand.palm_surface_m}) {
    const Vec3 rp = along * a;
    t.value(row) = table.depth_m(x.head<3>() + rp) + rim;
    t.gradient.row(row).setZero();
    t.gradient.row(row).head<3>() = -table.up.transpose();
    t.gradient.row(row).segment<3>(3) = (-((-skew(rp) * jl).transpose() * table.up) + d_rim).transpose();
    ++row;
  }
  return t;
}

// Issue 16: the table as a penalty of Eq. 7 too, (depth below it)^2 for every depth above, so
// that an iterate below the table is pulled up even before SLSQP's constraints (below) act.
void add_table_penalty(const Vec10& x, const Eigen::Matrix3d& base, const HandConfigurationOptions& options,
                       HandObjective& o) {
  const TableDepths t = table_depths_at(x, base, options);
  for (int i = 0; i < TableDepths::kRows; ++i) {
    if (t.value(i) <= 0) continue;
    o.value += options.collision_weight * t.value(i) * t.value(i);
    o.gradient += options.collision_weight * 2 * t.value(i) * t.gradient.row(i).transpose();
  }
}

}  // namespace

TableDepths table_depths(const Vec10& x, const Eigen::Quaterniond& base, const HandConfigurationOptions& options) {
  if (!options.table.active()) throw InputError("table", "no table to measure depths below");
  return table_depths_at(x, base.toRotationMatrix(), options);
}

HandObjective hand_objective(const Vec10& x, const Eigen::Quaterniond& base,
                             const Triplet& contacts, const std::array<int, 3>& contact_of_finger,
                             std::span<const Vec3> collision_points_m,
                             const HandConfigurationOptions& options) {
  const Eigen::Matrix3d base_rot = base.toRotationMatrix();
  const Kinematics k = kinematics(x, base_rot, options.hand);
  HandObjective o;
  // Sum of squared fingertip distances: the same zero set as Eq. 7's sum of distances, and
  // smooth where the fingertips reach the contacts.
  for (int f = 0; f < 3; ++f) {
    const ChainPoint& tip = k.finger[f][4];
    const Vec3 e = tip.p - contacts[contact_of_finger[f]].position_m;
    o.value += e.squaredNorm();
    o.gradient += 2 * tip.j.transpose() * e;
  }
  if (options.collision_weight > 0) {
    add_link_penalty(k, collision_points_m, options, o);
    add_palm_penalty(x, base_rot, collision_points_m, options, o);
    if (options.table.active()) add_table_penalty(x, base_rot, options, o);
  }
  return o;
}

double hand_below_table_m(const BarrettHandModel& hand, const HandPose& pose, const SupportPlane& table) {
  if (!table.active()) return -1e300;
  const HandGeometry g = forward_kinematics(hand, pose);
  const Vec3 up = table.up;
  // The palm cylinder's lowest point: on the rim of its lower or upper disc.
  const double rim = hand.palm_radius_m * std::sqrt(std::max(0.0, 1 - std::pow(g.approach.dot(up), 2)));
  double deepest = std::max(table.depth_m(g.wrist_m), table.depth_m(g.palm_center_m)) + rim;
  // The links are capsules between the chain points (their lowest point: an end, one radius
  // down); the fingertip lies on the pad's face, and the pad is a box (its lowest corner), as in
  // close_fingers' table stop and the simulator. (Until session 8 the fingertip counted as a
  // sphere of the link radius: a pad lying flat 6 mm above the table was "3 mm below" it.)
  for (const FingerChain& f : g.fingers) {
    for (const Vec3& p : {f.base_m, f.knuckle_m, f.distal_m, f.tip_end_m})
      deepest = std::max(deepest, table.depth_m(p) + hand.link_radius_m);
    const PadBox pad = finger_pad(hand, f);
    for (int c = 0; c < 8; ++c)
      deepest = std::max(deepest, table.depth_m(pad.centre_m + pad.axes * Vec3((c & 1 ? 1 : -1) * pad.half_m.x(),
                                                                          (c & 2 ? 1 : -1) * pad.half_m.y(),
                                                                          (c & 4 ? 1 : -1) * pad.half_m.z())));
  }
  return deepest;
}

HandConfiguration evaluate_configuration(const HandPose& pose, const Triplet& contacts,
                                         const std::array<int, 3>& contact_of_finger,
                                         std::span<const Vec3> cloud_m,
                                         const CloudEllipsoid& ellipsoid,
                                         const HandConfigurationOptions& options) {
  HandConfiguration r;
  r.pose = pose;
  r.contact_of_finger = contact_of_finger;
  const HandGeometry g = forward_kinematics(options.hand, pose);
  bool tips_ok = true;
  for (int f = 0; f < 3; ++f) {
    r.tip_errors_m[f] = (g.fingers[f].fingertip_m - contacts[contact_of_finger[f]].position_m).norm();
    r.objective_m += r.tip_errors_m[f];
    tips_ok &= r.tip_errors_m[f] <= options.tip_tolerance_m;
  }
  r.wrist_mahalanobis2 = ellipsoid.mahalanobis2(pose.wrist_position_m);
  r.collisions = hand_collisions(options.hand, g, cloud_m, options.penetration_tolerance_m);
  r.below_table_m = hand_below_table_m(options.hand, pose, options.table);
  r.success = tips_ok && r.collisions.penetrating_points == 0 && r.wrist_mahalanobis2 > 1 &&
              r.below_table_m <= options.penetration_tolerance_m;
  return r;
}

HandConfigurations configure_hand_starts(const Triplet& contacts, std::span<const Vec3> cloud_m,
                                         const HandConfigurationOptions& options) {
  const CloudEllipsoid ellipsoid = cloud_ellipsoid(cloud_m);
  const std::vector<Vec3> collision_points = collision_set(cloud_m, contacts, options);
  const BarrettHandModel& hand = options.hand;
  const Vec3 g = centroid(contacts);
  Vec3 n = (contacts[1].position_m - contacts[0].position_m)
               .cross(contacts[2].position_m - contacts[0].position_m);
  if (n.norm() < 1e-12) n = Vec3::UnitZ();
  n.normalize();
  // The initial proximal angle and the height of the fingertips above the wrist it gives.
  const double q0 = 1.0;
  const FingerChainHandFrame f0 = finger_chain_hand_frame(hand, 2, 0.0, q0);
  const double tip_height_m = f0.points_m[4].z();

  std::vector<std::array<int, 3>> assignments = {{0, 1, 2}};
  if (options.all_assignments) {
    assignments = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {1, 0, 2}, {0, 2, 1}, {2, 1, 0}};
  }
  const std::vector<double> sides = options.both_sides ? std::vector<double>{1.0, -1.0}
                                                       : std::vector<double>{1.0};
  // Bounds: the wrist within a generous box around the contacts, rotation increments within pi.
  const double reach_m = hand.dw_m + hand.a1_m + hand.a2_m + hand.a3_m + hand.aw_m;
  Vec10 lower, upper;
  lower << g.array() - 2 * reach_m, -Vec3::Constant(std::numbers::pi).array(), 0, 0, 0, 0;
  upper << g.array() + 2 * reach_m, Vec3::Constant(std::numbers::pi).array(), hand.spread_max_rad,
      hand.proximal_max_rad, hand.proximal_max_rad, hand.proximal_max_rad;

  std::vector<HandConfiguration> solved;
  int starts = 0, below_table = 0;
  long evaluations = 0;
  for (double side : sides) {
    const Vec3 approach = side * n;  // hand +z
    // Issue 16: a start whose wrist lies under the table comes at the contacts from below it;
    // it is refused before Eq. 7 runs (counted), the other side's starts go on.
    if (options.table.active() && options.table.depth_m(g - approach * tip_height_m) > 0) {
      below_table += static_cast<int>(assignments.size());
      continue;
    }
    for (const auto& assign : assignments) {
      // Hand +y towards finger 3's contact (F3 sits on +y), x = y cross z.
      Vec3 y = contacts[assign[2]].position_m - g;
      y -= y.dot(approach) * approach;
      if (y.norm() < 1e-9) y = approach.unitOrthogonal();
      y.normalize();
      Eigen::Matrix3d rot;
      rot.col(0) = y.cross(approach);
      rot.col(1) = y;
      rot.col(2) = approach;
      const Eigen::Quaterniond base(rot);
      // Spread: turn F1 and F2 towards their contacts (F2 at angle spread - pi/2 in the hand's
      // xy plane, F1 at -spread - pi/2), the mean of the two estimates.
      auto angle_of = [&](int contact) {
        const Vec3 d = rot.transpose() * (contacts[contact].position_m - g);
        return std::atan2(d.y(), d.x());
      };
      auto wrap = [](double a) { return std::remainder(a, 2 * std::numbers::pi); };
      const double s2 = wrap(angle_of(assign[1]) + std::numbers::pi / 2);
      const double s1 = wrap(-angle_of(assign[0]) - std::numbers::pi / 2);
      const double spread = std::clamp(0.5 * (std::abs(s1) + std::abs(s2)), 0.0, hand.spread_max_rad);

      Problem pb{rot, base, &contacts, assign, collision_points, &options, &ellipsoid,
                 ellipsoid.covariance_m2.inverse(), 0};
      Vec10 x;
      x << g - approach * tip_height_m, Vec3::Zero(), spread, q0, q0, q0;
      x = solve(pb, x, lower, upper);
      ++starts;
      evaluations += pb.evaluations;
      solved.push_back(evaluate_configuration(pose_from_parameters(x, base), contacts, assign, cloud_m,
                                              ellipsoid, options));
    }
  }
  // Best first; equal ones keep the order of their starts.
  std::stable_sort(solved.begin(), solved.end(), better);
  for (HandConfiguration& c : solved) {
    c.starts = starts;
    c.starts_below_table = below_table;
    c.evaluations = evaluations;
  }
  return {std::move(solved), starts, below_table, evaluations};
}

HandConfiguration configure_hand(const Triplet& contacts, std::span<const Vec3> cloud_m,
                                 const HandConfigurationOptions& options) {
  const HandConfigurations all = configure_hand_starts(contacts, cloud_m, options);
  if (!all.solved.empty()) return all.solved.front();
  HandConfiguration none;  // every start refused by the table: nothing solved
  none.starts_below_table = all.starts_below_table;
  return none;
}

HandConfiguration configure_fingers(const Vec3& wrist_position_m,
                                    const Eigen::Quaterniond& orientation, const Triplet& contacts,
                                    const std::array<int, 3>& contact_of_finger,
                                    std::span<const Vec3> cloud_m,
                                    const HandConfigurationOptions& options) {
  const CloudEllipsoid ellipsoid = cloud_ellipsoid(cloud_m);
  const std::vector<Vec3> collision_points = collision_set(cloud_m, contacts, options);
  const BarrettHandModel& hand = options.hand;
  const Eigen::Matrix3d rot = orientation.normalized().toRotationMatrix();
  Problem pb{rot, orientation.normalized(), &contacts, contact_of_finger, collision_points,
             &options, &ellipsoid, ellipsoid.covariance_m2.inverse(), 0};
  // Wrist and orientation fixed by equal bounds; the wrist may sit inside the ellipsoid here
  // (then the constraint cannot hold and the result reports it), so no constraint is added.
  Vec10 lower, upper, x;
  lower << wrist_position_m, Vec3::Zero(), 0, 0, 0, 0;
  upper << wrist_position_m, Vec3::Zero(), hand.spread_max_rad, hand.proximal_max_rad,
      hand.proximal_max_rad, hand.proximal_max_rad;
  HandConfiguration best;
  bool have = false;
  for (double spread : {0.0, std::numbers::pi / 3, std::numbers::pi / 2}) {
    x << wrist_position_m, Vec3::Zero(), spread, 1.0, 1.0, 1.0;
    nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, 10);
    PREHEND_CHECK(opt != nullptr, "nlopt_create failed");
    nlopt_set_lower_bounds(opt, lower.data());
    nlopt_set_upper_bounds(opt, upper.data());
    nlopt_set_min_objective(opt, objective_cb, &pb);
    nlopt_set_maxeval(opt, options.max_evaluations);
    nlopt_set_ftol_abs(opt, 1e-14);
    nlopt_set_xtol_rel(opt, 1e-10);
    double f = 0;
    nlopt_optimize(opt, x.data(), &f);
    nlopt_destroy(opt);
    HandConfiguration c = evaluate_configuration(pose_from_parameters(x, pb.base), contacts,
                                                 contact_of_finger, cloud_m, ellipsoid, options);
    if (!have || better(c, best)) {
      best = c;
      have = true;
    }
  }
  best.starts = 3;
  best.evaluations = pb.evaluations;
  return best;
}

}  // namespace prehend::robot
