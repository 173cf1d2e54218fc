#include "prehend/robot/barrett_hand.h"

#include "prehend/error.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace prehend::robot {

using geometry::Vec3;
namespace {

// Barrett's table: finger k's spread axis sits at r_k Aw on the hand's x axis and its link 1
// angle is r_k spread - j_k pi/2 (F1: r = -1, j = 1; F2: r = 1, j = 1; F3: r = 0, j = -1).
constexpr int kR[3] = {-1, 1, 0};
constexpr int kJ[3] = {1, 1, -1};

Eigen::Matrix3d rotation(const HandPose& pose) { return pose.orientation.normalized().toRotationMatrix(); }

}  // namespace

FingerChainHandFrame finger_chain_hand_frame(const BarrettHandModel& hand, int finger,
                                             double spread_rad, double proximal_rad,
                                             double distal_extra_rad) {
  PREHEND_CHECK(finger >= 0 && finger < 3, "finger index must be 0, 1 or 2");
  const double r = kR[finger];
  const double theta1 = r * spread_rad - kJ[finger] * std::numbers::pi / 2;
  const Vec3 z = Vec3::UnitZ();
  const Vec3 x1(std::cos(theta1), std::sin(theta1), 0);
  const Vec3 dx1 = r * z.cross(x1);  // d x1 / d spread
  const Vec3 o(r * hand.aw_m, 0, hand.dw_m);
  const double k3 = 1 + hand.distal_ratio;  // d phi3 / d proximal
  const double phi2 = proximal_rad + hand.phi2_rad;  // proximal link, from the palm plane
  const double phi3 =
      proximal_rad * k3 + hand.phi2_rad + hand.phi3_rad + distal_extra_rad;  // distal link
  const double c2 = std::cos(phi2), s2 = std::sin(phi2), c3 = std::cos(phi3), s3 = std::sin(phi3);

  // Each point is o + u x1 + h z (u radial, h up, in the finger's plane).
  std::array<double, 5> u{}, h{}, du{}, dh{};
  u[1] = hand.a1_m;
  u[2] = u[1] + hand.a2_m * c2;
  h[2] = hand.a2_m * s2;
  du[2] = -hand.a2_m * s2;
  dh[2] = hand.a2_m * c2;
  u[3] = u[2] + hand.a3_m * c3;
  h[3] = h[2] + hand.a3_m * s3;
  du[3] = du[2] - hand.a3_m * s3 * k3;
  dh[3] = dh[2] + hand.a3_m * c3 * k3;
  u[4] = u[3] - hand.d3_m * s3;
  h[4] = h[3] + hand.d3_m * c3;
  du[4] = du[3] - hand.d3_m * c3 * k3;
  dh[4] = dh[3] - hand.d3_m * s3 * k3;

  FingerChainHandFrame f;
  for (int i = 0; i < 5; ++i) {
    f.points_m[i] = o + u[i] * x1 + h[i] * z;
    f.d_spread[i] = u[i] * dx1;
    f.d_proximal[i] = du[i] * x1 + dh[i] * z;
  }
  f.pad_normal = -s3 * x1 + c3 * z;
  return f;
}

HandGeometry forward_kinematics(const BarrettHandModel& hand, const HandPose& pose) {
  const Eigen::Matrix3d rot = rotation(pose);
  HandGeometry g;
  g.wrist_m = pose.wrist_position_m;
  g.approach = rot.col(2);
  g.palm_center_m = pose.wrist_position_m + hand.palm_surface_m * g.approach;
  for (int k = 0; k < 3; ++k) {
    const FingerChainHandFrame f =
        finger_chain_hand_frame(hand, k, pose.joints.spread_rad, pose.joints.proximal_rad[k],
                                pose.joints.distal_extra_rad[k]);
    auto to_object = [&](const Vec3& p) -> Vec3 { return pose.wrist_position_m + rot * p; };
    FingerChain& c = g.fingers[k];
    c.base_m = to_object(f.points_m[0]);
    c.knuckle_m = to_object(f.points_m[1]);
    c.distal_m = to_object(f.points_m[2]);
    c.tip_end_m = to_object(f.points_m[3]);
    c.fingertip_m = to_object(f.points_m[4]);
    c.pad_normal = rot * f.pad_normal;
  }
  return g;
}

std::array<Vec3, 3> fingertips(const BarrettHandModel& hand, const HandPose& pose) {
  const HandGeometry g = forward_kinematics(hand, pose);
  return {g.fingers[0].fingertip_m, g.fingers[1].fingertip_m, g.fingers[2].fingertip_m};
}

std::vector<Capsule> link_capsules(const BarrettHandModel& hand, const HandGeometry& geometry) {
  std::vector<Capsule> c;
  c.reserve(9);
  for (const FingerChain& f : geometry.fingers) {
    c.push_back({f.base_m, f.knuckle_m, hand.link_radius_m});
    c.push_back({f.knuckle_m, f.distal_m, hand.link_radius_m});
    c.push_back({f.distal_m, f.tip_end_m, hand.link_radius_m});
  }
  return c;
}

PadBox finger_pad(const BarrettHandModel& hand, const FingerChain& f) {
  PadBox b;
  Vec3 along = f.tip_end_m - f.distal_m;
  along.normalize();
  const Vec3 n = f.pad_normal;
  b.axes.col(0) = along;
  b.axes.col(1) = n;
  b.axes.col(2) = along.cross(n);
  b.half_m = Vec3(hand.pad_length_m / 2, hand.d3_m / 2, hand.pad_half_width_m);
  b.centre_m = f.tip_end_m - b.half_m.x() * along + b.half_m.y() * n;
  return b;
}

double pad_depth_m(const PadBox& pad, const Vec3& point_m) {
  const Vec3 local = pad.axes.transpose() * (point_m - pad.centre_m);
  return (pad.half_m - local.cwiseAbs()).minCoeff();
}

double capsule_depth_m(const Capsule& capsule, const Vec3& point_m) {
  const Vec3 ab = capsule.b_m - capsule.a_m;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((point_m - capsule.a_m).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return capsule.radius_m - (point_m - (capsule.a_m + t * ab)).norm();
}

double palm_depth_m(const BarrettHandModel& hand, const HandGeometry& geometry,
                    const Vec3& point_m) {
  const Vec3 d = point_m - geometry.wrist_m;
  const double z = d.dot(geometry.approach);
  const double radial = (d - z * geometry.approach).norm();
  return std::min({hand.palm_radius_m - radial, z, hand.palm_surface_m - z});
}

CollisionReport hand_collisions(const BarrettHandModel& hand, const HandGeometry& geometry,
                                std::span<const Vec3> cloud_m, double tolerance_m) {
  const std::vector<Capsule> capsules = link_capsules(hand, geometry);
  std::array<PadBox, 3> pads;
  for (int k = 0; k < 3; ++k) pads[k] = finger_pad(hand, geometry.fingers[k]);
  CollisionReport r;
  for (const Vec3& p : cloud_m) {
    double depth = palm_depth_m(hand, geometry, p);
    for (const Capsule& c : capsules) depth = std::max(depth, capsule_depth_m(c, p));
    for (const PadBox& b : pads) depth = std::max(depth, pad_depth_m(b, p));
    if (depth > tolerance_m) ++r.penetrating_points;
    r.max_depth_m = std::max(r.max_depth_m, depth);
  }
  return r;
}

AreaRange fingertip_area_range(const BarrettHandModel& hand, int steps) {
  PREHEND_CHECK(steps >= 2, "need at least two grid steps per joint");
  AreaRange range{std::numeric_limits<double>::infinity(), 0};
  const double min_gap_m = 2 * hand.link_radius_m;
  HandPose pose;
  for (int a = 0; a < steps; ++a) {
    pose.joints.spread_rad = hand.spread_max_rad * a / (steps - 1);
    for (int i = 0; i < steps; ++i) {
      for (int j = 0; j < steps; ++j) {
        for (int k = 0; k < steps; ++k) {
          pose.joints.proximal_rad = {hand.proximal_max_rad * i / (steps - 1),
                                      hand.proximal_max_rad * j / (steps - 1),
                                      hand.proximal_max_rad * k / (steps - 1)};
          const auto t = fingertips(hand, pose);
          if ((t[0] - t[1]).norm() < min_gap_m || (t[1] - t[2]).norm() < min_gap_m ||
              (t[2] - t[0]).norm() < min_gap_m)
            continue;
          const double area = 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm();
          range.min_m2 = std::min(range.min_m2, area);
          range.max_m2 = std::max(range.max_m2, area);
          range.max_side_m = std::max({range.max_side_m, (t[0] - t[1]).norm(),
                                       (t[1] - t[2]).norm(), (t[2] - t[0]).norm()});
        }
      }
    }
  }
  return range;
}

}  // namespace prehend::robot
