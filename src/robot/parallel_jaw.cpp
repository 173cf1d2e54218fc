#include "prehend/robot/parallel_jaw.h"

#include "prehend/error.h"
#include "prehend/geometry/random.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace prehend::robot {

using geometry::Vec3;

double box_depth_m(const OrientedBox& box, const Vec3& point_m) {
  const Vec3 local = box.axes.transpose() * (point_m - box.centre_m);
  return (box.half_m - local.cwiseAbs()).minCoeff();
}

std::array<OrientedBox, 5> jaw_boxes(const ParallelJawModel& jaw, const JawPose& pose) {
  const Eigen::Matrix3d r = pose.orientation.normalized().toRotationMatrix();
  auto at = [&](const Vec3& local, const Vec3& half) {
    return OrientedBox{pose.wrist_position_m + r * local, r, half};
  };
  const double h = pose.half_opening_m;
  const Vec3 f = jaw.finger_half_m, p = jaw.pad_half_m;
  // The finger reaches from its joint to the pad's lower edge; pad and finger lie outside the
  // pad face (|y| > h).
  const double finger_top = jaw.pad_centre_m - p.z();
  const double finger_half_z = std::max(0.5 * (finger_top - jaw.finger_joint_m), 1e-4);
  const double finger_mid = jaw.finger_joint_m + finger_half_z;
  return {at(Vec3(0, 0, jaw.body_half_m.z()), jaw.body_half_m),
          at(Vec3(0, h + f.y(), finger_mid), Vec3(f.x(), f.y(), finger_half_z)),
          at(Vec3(0, -h - f.y(), finger_mid), Vec3(f.x(), f.y(), finger_half_z)),
          at(Vec3(0, h + p.y(), jaw.pad_centre_m), p),
          at(Vec3(0, -h - p.y(), jaw.pad_centre_m), p)};
}

CollisionReport jaw_collisions(const ParallelJawModel& jaw, const JawPose& pose,
                               std::span<const Vec3> cloud_m, double tolerance_m) {
  auto boxes = jaw_boxes(jaw, pose);
  // Session 10: each finger's box reaches 2 x tolerance into the body and into its pad (inside
  // the union: the finger's section lies within both), so a point where two boxes meet counts by
  // its depth in the union. Until then such a point was shallow in each box: a cage wall through
  // the finger joints, 45 mm behind the pads, passed the test (PlanHand.GripperTriesEvery...).
  for (int f = 1; f <= 2; ++f) boxes[f].half_m.z() += 2 * tolerance_m;
  CollisionReport r;
  for (const Vec3& q : cloud_m) {
    double depth = -1e300;
    for (const OrientedBox& b : boxes) depth = std::max(depth, box_depth_m(b, q));
    if (depth > tolerance_m) ++r.penetrating_points;
    r.max_depth_m = std::max(r.max_depth_m, depth);
  }
  return r;
}

double jaw_below_table_m(const ParallelJawModel& jaw, const JawPose& pose, const SupportPlane& table) {
  if (!table.active()) return -1e300;
  double deepest = -1e300;
  for (const OrientedBox& b : jaw_boxes(jaw, pose))
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner = b.centre_m + b.axes * Vec3((c & 1 ? 1 : -1) * b.half_m.x(),
                                                     (c & 2 ? 1 : -1) * b.half_m.y(),
                                                     (c & 4 ? 1 : -1) * b.half_m.z());
      deepest = std::max(deepest, table.depth_m(corner));
    }
  return deepest;
}

double antipodal_angle_rad(const ContactPair& pair) {
  Vec3 d = pair[1].position_m - pair[0].position_m;
  const double len = d.norm();
  if (len < 1e-12) return std::numbers::pi;
  d /= len;
  // The pad at contact 0 pushes along +d, its inward normal is -n0; likewise -n1 against -d.
  const double a0 = std::acos(std::clamp((-pair[0].normal_out).dot(d), -1.0, 1.0));
  const double a1 = std::acos(std::clamp((-pair[1].normal_out).dot(-d), -1.0, 1.0));
  return std::max(a0, a1);
}

namespace {

// Session 10: the pads close along the bisector of the two inward normals (-n0 and n1 point
// along the closing line of an antipodal pair), not along the line through the two points: two
// points on parallel faces drawn 16 mm apart across a 16 mm bar can lie 5 mm apart along it, and
// pads closing along that 18-degree line meet the faces with opposite corners, a couple that
// twisted the bar out of the pads (traced on a 200 x 16 x 5 mm bar). Where the normals oppose
// each other (the bisector vanishes) the line through the points is kept.
Vec3 closing_axis(const ContactPair& c) {
  const Vec3 d = (c[1].position_m - c[0].position_m).normalized();
  Vec3 a = c[1].normal_out - c[0].normal_out;
  if (a.norm() < 1e-9) return d;
  a.normalize();
  return a.dot(d) > 0 ? a : d;
}

// Whether both contacts lie on the pads' faces at `pose`, at least margin_m inside their edges
// (along the approach, z, and across the pad, x).
bool contacts_on_pads(const ContactPair& c, const ParallelJawModel& jaw, const JawPose& pose, double margin_m) {
  const Eigen::Matrix3d r = pose.orientation.normalized().toRotationMatrix();
  for (const Contact& k : c) {
    const Vec3 local = r.transpose() * (k.position_m - pose.wrist_position_m);
    if (std::abs(local.z() - jaw.pad_centre_m) > jaw.pad_half_m.z() - margin_m ||
        std::abs(local.x()) > jaw.pad_half_m.x() - margin_m)
      return false;
  }
  return true;
}

// The pre-grasp pose for a pair with approach angle theta about the closing axis: the pads'
// centres on the contacts' midpoint, the left pad (+y) towards contact 1.
JawPose pose_for(const ContactPair& c, const ParallelJawModel& jaw, double theta,
                 double clearance_m, const Vec3& outward, double shift_m) {
  const Vec3 y = closing_axis(c);
  // A basis of the plane normal to y, starting from the direction away from the object.
  Vec3 a = outward - outward.dot(y) * y;
  if (a.norm() < 1e-9) a = y.unitOrthogonal();
  a.normalize();
  const Vec3 b = y.cross(a);
  const Vec3 z = -(std::cos(theta) * a + std::sin(theta) * b);  // approach towards the object
  Eigen::Matrix3d r;
  r.col(0) = y.cross(z);
  r.col(1) = y;
  r.col(2) = z;
  JawPose p;
  p.orientation = Eigen::Quaterniond(r);
  const Vec3 mid = 0.5 * (c[0].position_m + c[1].position_m);
  p.wrist_position_m = mid - (jaw.pad_centre_m + shift_m) * z;  // shift_m: the contacts towards the pads' tips
  p.half_opening_m = 0.5 * std::abs((c[1].position_m - c[0].position_m).dot(y)) + clearance_m;
  return p;
}

// Session 8: the pre-grasp opening as wide as the cloud and the table allow, up to the stroke
// (from the planned opening up in kOpeningSteps steps, the widest clear of both): the pads then
// start outside a back that the one-view cloud (and its mirror completion) put too near, as a
// robot opens its gripper wide before it closes. Traced: hammer_008, views 0, 1, 3, 4, the
// pads planned 5 mm off the mirrored back of the handle started 2.5-4 mm inside the true one
// and knocked the standing hammer over.
JawPose widest_clear_opening(const ParallelJawModel& jaw, const JawPose& planned, std::span<const Vec3> cloud_m,
                             const JawPlanOptions& options) {
  constexpr int kOpeningSteps = 8;
  JawPose best = planned;
  for (int k = 1; k <= kOpeningSteps && options.open_wide; ++k) {
    JawPose wider = planned;
    wider.half_opening_m = planned.half_opening_m + (jaw.max_half_opening_m - planned.half_opening_m) * k / kOpeningSteps;
    if (jaw_below_table_m(jaw, wider, options.table) > options.penetration_tolerance_m ||
        jaw_collisions(jaw, wider, cloud_m, options.penetration_tolerance_m).penetrating_points > 0)
      break;
    best = wider;
  }
  return best;
}

struct ScoredPair {
  double angle;
  PairIndex pair;
  double lever = 0;
};

// options.pair_samples uniform random pairs; then (session 8), if none of them is antipodal and
// the graspable points make at most options.max_pairs pairs, every pair, so that "no antipodal
// pair" is a statement about the points, not about the draws. Kept are the pairs within the
// stroke (and wider than two pad thicknesses) whose antipodal angle is inside the friction
// cone. Traced: 4,000 draws missed the 7 antipodal pairs among pliers_018's 179,700 (view 2)
// and the 4 among ladder_016's 131,328 (view 1).
std::vector<ScoredPair> antipodal_pairs(std::span<const Contact> graspable, const ParallelJawModel& jaw,
                                        const JawPlanOptions& options, double cone, double max_width, long* evaluations) {
  std::vector<ScoredPair> scored;
  auto score = [&](std::uint32_t i, std::uint32_t j) {
    ++*evaluations;
    const ContactPair c{graspable[i], graspable[j]};
    const double w = (c[1].position_m - c[0].position_m).norm();
    if (w > max_width || w < 2 * jaw.pad_half_m.y()) return;
    const double angle = antipodal_angle_rad(c);
    if (angle < cone) scored.push_back({angle, {i, j}, 0.0});
  };
  const auto n = static_cast<std::uint32_t>(graspable.size());
  geometry::Random rng(options.seed);
  for (long s = 0; s < options.pair_samples; ++s) {
    const auto i = static_cast<std::uint32_t>(rng.index(n));
    auto j = static_cast<std::uint32_t>(rng.index(n - 1));
    if (j >= i) ++j;
    score(i, j);
  }
  if (!scored.empty() || static_cast<double>(n) * (n - 1) / 2 > static_cast<double>(options.max_pairs)) return scored;
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j) score(i, j);
  return scored;
}

// The approach poses about a pair's closing axis that stay above the table: 0, +step, -step,
// +2 step, ... (nearest the outward direction first). Session 8: where the pads centred on the
// contacts reach under the table, the gripper is drawn back along its approach in kShiftSteps
// steps until the contacts lie kPadEdgeMarginM from the pads' tips (a pad holds anywhere on its
// face), the first shift above the table kept. Traced: pliers_018 (view 2), lying flat, its 7
// antipodal pairs 7.1-7.5 mm above the table, every pose refused with the 20 mm pads centred on them.
std::vector<JawPose> poses_above_table(const ContactPair& c, const ParallelJawModel& jaw, const JawPlanOptions& options,
                                       const Vec3& outward, int* refused) {
  constexpr int kShiftSteps = 4;
  constexpr double kPadEdgeMarginM = 0.002;
  constexpr double kRestGapM = 0.0005;
  constexpr double kTipMarginM = 0.0005;
  const double max_shift = std::max(jaw.pad_half_m.z() - kPadEdgeMarginM, 0.0);
  std::vector<JawPose> above;
  for (int a = 0; a < options.approach_steps; ++a) {
    const int m = (a + 1) / 2;
    const double theta = (a % 2 == 1 ? 1 : -1) * 2 * std::numbers::pi * m / options.approach_steps;
    bool placed = false;
    for (int k = 0; k <= kShiftSteps && !placed; ++k) {
      JawPose pose = pose_for(c, jaw, theta, options.clearance_m, outward, max_shift * k / kShiftSteps);
      // Session 10: a pose that reaches the table is raised along up until its lowest corner is
      // kRestGapM above it, and kept while both contacts stay kTipMarginM inside the pads' faces.
      // Until then a pose up to the 2 mm tolerance into the table was planned, and the simulated
      // arm pressed its pads into the table: the pads dragged on it and did not close (traced,
      // wrench_009 view 0, the Franka's fingers 3-14 mm short of closed after 0.4 s of closing).
      // The raise is along the pads' faces (up without its part along the closing axis), so the
      // pads keep their places across the pair; a closing axis within 60 deg of up gets none.
      const double below = options.table.active() ? jaw_below_table_m(jaw, pose, options.table) : -1e300;
      placed = below <= -kRestGapM;
      if (!placed) {
        const Vec3 up = options.table.up.normalized(), y = pose.orientation.toRotationMatrix().col(1);
        const Vec3 along = up - up.dot(y) * y;
        if (along.norm() >= 0.5) {
          pose.wrist_position_m += (below + kRestGapM) / along.squaredNorm() * along;
          placed = contacts_on_pads(c, jaw, pose, kTipMarginM);
        }
      }
      if (placed) above.push_back(pose);
    }
    if (!placed) ++*refused;
  }
  return above;
}

}  // namespace

double gravity_lever_m(const ContactPair& pair, const Vec3& centre_of_mass_m, const Vec3& up) {
  const Vec3 axis = (pair[1].position_m - pair[0].position_m).normalized();
  const Vec3 r = centre_of_mass_m - 0.5 * (pair[0].position_m + pair[1].position_m);
  return std::abs(axis.dot(r.cross(-up.normalized())));
}

std::string failure_reason(const JawPlan& plan) {
  if (plan.success) return "";
  if (!plan.pair_found) return "no antipodal pair within the gripper's stroke among the graspable points";
  if (plan.pairs_above_table == 0)
    return "every gripper pose on the " + std::to_string(plan.pairs_below_table) +
           " antipodal pairs goes through the table";
  if (plan.collisions.penetrating_points > 0)
    return "no gripper pose on the antipodal pairs is clear of the object (" +
           std::to_string(plan.collisions.penetrating_points) + " points inside the best)";
  return "no gripper pose on the antipodal pairs stays above the table";
}

JawPlan plan_parallel_jaw(std::span<const Contact> graspable, std::span<const Vec3> cloud_m,
                          const ParallelJawModel& jaw, const JawPlanOptions& options) {
  if (graspable.size() < 2)
    throw InputError("graspable points", "need at least 2, got " + std::to_string(graspable.size()));
  if (cloud_m.empty()) throw InputError("point cloud", "no points");
  const double cone = std::atan(options.friction.mu);
  const double max_width = 2 * (jaw.max_half_opening_m - options.clearance_m);
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : cloud_m) centroid += p;
  centroid /= static_cast<double>(cloud_m.size());

  JawPlan plan;
  std::vector<ScoredPair> scored = antipodal_pairs(graspable, jaw, options, cone, max_width, &plan.evaluations);
  // Session 8: the pairs are tried in the order of gravity's lever about their grasp axis (a
  // heuristic, below), the antipodal angle breaking ties; without a table (no up) by the angle.
  for (ScoredPair& x : scored)
    x.lever = options.table.active() ? gravity_lever_m({graspable[x.pair[0]], graspable[x.pair[1]]}, centroid, options.table.up) : 0.0;
  std::sort(scored.begin(), scored.end(), [](const ScoredPair& a, const ScoredPair& b) {
    if (a.lever != b.lever) return a.lever < b.lever;
    return a.angle != b.angle ? a.angle < b.angle : a.pair < b.pair;
  });
  plan.pair_found = !scored.empty();
  bool have = false;
  int tried = 0;
  const int limit = options.candidates > 0 ? options.candidates : std::numeric_limits<int>::max();
  for (std::size_t k = 0; k < scored.size() && tried < limit && !plan.success; ++k) {
    const ContactPair c{graspable[scored[k].pair[0]], graspable[scored[k].pair[1]]};
    const Vec3 outward = 0.5 * (c[0].position_m + c[1].position_m) - centroid;
    // The table first (issue 16): a pair every approach of which puts a box under the table is
    // no candidate; it is counted and the next pair takes its place.
    std::vector<JawPose> above = poses_above_table(c, jaw, options, outward, &plan.poses_below_table);
    if (above.empty()) {
      ++plan.pairs_below_table;
      continue;
    }
    ++tried;
    for (JawPose pose : above) {
      const CollisionReport col = jaw_collisions(jaw, pose, cloud_m, options.penetration_tolerance_m);
      ++plan.poses_tried;
      const bool ok = col.penetrating_points == 0;
      if (ok) pose = widest_clear_opening(jaw, pose, cloud_m, options);
      if (!have || ok || col.penetrating_points < plan.collisions.penetrating_points) {
        plan.below_table_m = jaw_below_table_m(jaw, pose, options.table);
        plan.pair = scored[k].pair;
        plan.contacts = c;
        plan.antipodal_angle_rad = scored[k].angle;
        plan.pose = pose;
        plan.collisions = col;
        have = true;
      }
      if (ok) {
        plan.success = true;
        break;
      }
    }
  }
  plan.pairs_above_table = tried;
  return plan;
}

}  // namespace prehend::robot
