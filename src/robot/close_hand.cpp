#include "prehend/robot/close_hand.h"

#include <algorithm>
#include <cmath>

namespace prehend::robot {

using geometry::Vec3;

const char* to_string(TouchedBy t) {
  switch (t) {
    case TouchedBy::kNothing:
      return "nothing";
    case TouchedBy::kProximalLink:
      return "proximal link";
    case TouchedBy::kDistalLink:
      return "distal link";
    case TouchedBy::kPad:
      return "pad";
    case TouchedBy::kTable:
      return "table";
  }
  return "?";
}

namespace {

// The moving shapes of one finger at a joint state, in the object frame.
struct FingerShapes {
  Capsule proximal, distal;
  PadBox pad;
};

FingerShapes shapes(const BarrettHandModel& hand, const HandPose& base, int k, double q,
                    double extra) {
  HandPose p = base;
  p.joints.proximal_rad[k] = q;
  p.joints.distal_extra_rad[k] = extra;
  const HandGeometry g = forward_kinematics(hand, p);
  const FingerChain& f = g.fingers[k];
  return {{f.knuckle_m, f.distal_m, hand.link_radius_m},
          {f.distal_m, f.tip_end_m, hand.link_radius_m},
          finger_pad(hand, f)};
}

// Deepest penetration of the cloud into the proximal link, and into the distal link or pad; how
// far the proximal link, and the distal link or pad, reach below the table (issue 16).
struct Depths {
  double proximal = -1e300, distal = -1e300;
  double table_proximal = -1e300, table_distal = -1e300;
};
Depths depths(const FingerShapes& s, std::span<const Vec3> cloud, const SupportPlane& table) {
  Depths d;
  for (const Vec3& p : cloud) {
    d.proximal = std::max(d.proximal, capsule_depth_m(s.proximal, p));
    d.distal = std::max({d.distal, capsule_depth_m(s.distal, p), pad_depth_m(s.pad, p)});
  }
  if (table.active()) {
    d.table_proximal = std::max(table.depth_m(s.proximal.a_m), table.depth_m(s.proximal.b_m)) + s.proximal.radius_m;
    d.table_distal = std::max(table.depth_m(s.distal.a_m), table.depth_m(s.distal.b_m)) + s.distal.radius_m;
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner = s.pad.centre_m + s.pad.axes * Vec3((c & 1 ? 1 : -1) * s.pad.half_m.x(),
                                                             (c & 2 ? 1 : -1) * s.pad.half_m.y(),
                                                             (c & 4 ? 1 : -1) * s.pad.half_m.z());
      d.table_distal = std::max(d.table_distal, table.depth_m(corner));
    }
  }
  return d;
}

// The table stops a finger that enters it from above. A finger that is below it when open (the
// open hand is where closing starts, not where the hand was: a robot pre-shapes its fingers, and
// the simulator starts them near their closed angles) is not stopped until it has come out.
struct TableStop {
  bool was_above = true;
  [[nodiscard]] bool stops(const Depths& d) const {
    return was_above && (d.table_proximal > 0 || d.table_distal > 0);
  }
  [[nodiscard]] bool stops_distal(const Depths& d) const { return was_above && d.table_distal > 0; }
  void saw(const Depths& d) { was_above = was_above || (d.table_proximal <= 0 && d.table_distal <= 0); }
};

// Cloud points within reach of finger k (anything the moving links can sweep). The finger's
// chain points all lie in one plane (through its base, spanned by its radial direction and the
// approach: finger_chain_hand_frame), and its joints turn about that plane's normal, so the links
// (capsules of link_radius_m) and the pad (a box pad_half_width_m either side of the plane) never
// leave the slab of that half-thickness about it: points outside it cannot touch, and are left
// out (issue 16: closing is then cheap enough to try every configuration of a triplet).
std::vector<Vec3> reachable(const BarrettHandModel& hand, const HandPose& pose, int k,
                            std::span<const Vec3> cloud) {
  const HandGeometry g = forward_kinematics(hand, pose);
  const FingerChain& f = g.fingers[k];
  const double reach = hand.a2_m + hand.a3_m + hand.d3_m + hand.link_radius_m + 0.005;
  Vec3 normal = (f.knuckle_m - f.base_m).cross(g.approach);
  const bool slab = normal.norm() > 1e-9;  // a1 > 0: the knuckle link gives the plane
  if (slab) normal.normalize();
  constexpr double kMarginM = 0.001;  // beyond the 0.5 mm touching band, for rounding
  const double half = std::max(hand.link_radius_m, hand.pad_half_width_m) + kMarginM;
  std::vector<Vec3> out;
  for (const Vec3& p : cloud)
    if ((p - f.knuckle_m).norm() < reach && (!slab || std::abs((p - f.base_m).dot(normal)) <= half)) out.push_back(p);
  return out;
}

// The touching points of a shape (within 0.5 mm of its surface) and the object's normal there.
void touching(const FingerShapes& s, TouchedBy by, std::span<const Vec3> cloud,
              std::vector<Contact>& out) {
  constexpr double kBand = 5e-4;
  for (const Vec3& p : cloud) {
    if (by == TouchedBy::kPad) {
      const double d = pad_depth_m(s.pad, p);
      if (d < -kBand) continue;
      // The pad's face nearest the point: the object's normal points against the pad's push.
      out.push_back({p, -s.pad.axes.col(1)});
    } else {
      const Capsule& c = by == TouchedBy::kProximalLink ? s.proximal : s.distal;
      if (capsule_depth_m(c, p) < -kBand) continue;
      const Vec3 ab = c.b_m - c.a_m;
      const double t = std::clamp((p - c.a_m).dot(ab) / std::max(ab.squaredNorm(), 1e-30), 0.0, 1.0);
      Vec3 n = p - (c.a_m + t * ab);  // from the link axis to the point: the link's surface normal
      if (n.norm() < 1e-12) continue;
      out.push_back({p, -n.normalized()});
    }
  }
}

// The open hand's palm and knuckle links clear of the cloud (no point deeper than tolerance_m).
bool palm_clear(const BarrettHandModel& hand, const HandPose& pose, std::span<const Vec3> cloud, double tolerance_m) {
  const HandGeometry g = forward_kinematics(hand, pose);
  const std::vector<Capsule> caps = link_capsules(hand, g);
  for (const Vec3& p : cloud) {
    double d = palm_depth_m(hand, g, p);
    for (int k = 0; k < 3; ++k) d = std::max(d, capsule_depth_m(caps[3 * k], p));
    if (d > tolerance_m) return false;
  }
  return true;
}

}  // namespace

ClosedHand close_fingers(const BarrettHandModel& hand, const HandPose& start,
                         std::span<const Vec3> cloud_m, const CloseFingersOptions& o) {
  ClosedHand r;
  r.pose = start;
  for (int k = 0; k < 3; ++k) {
    r.pose.joints.proximal_rad[k] = o.start_proximal_rad;
    r.pose.joints.distal_extra_rad[k] = 0;
  }
  r.palm_clear = palm_clear(hand, r.pose, cloud_m, o.palm_tolerance_m);
  const double distal_max = hand.distal_ratio * hand.proximal_max_rad;  // of the distal joint
  for (int k = 0; k < 3; ++k) {
    FingerClosure& fc = r.fingers[k];
    const std::vector<Vec3> near = reachable(hand, r.pose, k, cloud_m);
    double q = o.start_proximal_rad, extra = 0;
    Depths d0 = depths(shapes(hand, r.pose, k, q, extra), near, o.table);
    if (d0.proximal > 0 || d0.distal > 0) {
      fc.blocked_open = true;
      continue;
    }
    TableStop table;
    table.was_above = false;
    table.saw(d0);
    auto blocked = [&](const Depths& d) { return d.proximal > 0 || d.distal > 0 || table.stops(d); };
    // Phase 1: proximal and distal together. Stop at the first step that touches, then bisect.
    bool hit = false;
    while (q < hand.proximal_max_rad) {
      const double next = std::min(q + o.step_rad, hand.proximal_max_rad);
      const Depths d = depths(shapes(hand, r.pose, k, next, extra), near, o.table);
      if (blocked(d)) {
        double lo = q, hi = next;
        while (hi - lo > o.resolution_rad) {
          const double mid = 0.5 * (lo + hi);
          (blocked(depths(shapes(hand, r.pose, k, mid, extra), near, o.table)) ? hi : lo) = mid;
        }
        q = lo;
        const Depths dh = depths(shapes(hand, r.pose, k, hi, extra), near, o.table);
        fc.touched = dh.proximal <= 0 && dh.distal <= 0 ? TouchedBy::kTable
                     : dh.distal > 0                    ? TouchedBy::kDistalLink
                                                        : TouchedBy::kProximalLink;
        hit = true;
        break;
      }
      table.saw(d);
      q = next;
    }
    // Phase 2 (breakaway): the proximal link stopped; the distal closes alone.
    if (hit && fc.touched == TouchedBy::kProximalLink) {
      fc.broke_away = true;
      const double extra_max = std::max(0.0, distal_max - hand.distal_ratio * q);
      bool distal_hit = false;
      while (extra < extra_max) {
        const double next = std::min(extra + o.step_rad, extra_max);
        const Depths d = depths(shapes(hand, r.pose, k, q, next), near, o.table);
        if (d.distal > 0 || table.stops_distal(d)) {
          double lo = extra, hi = next;
          while (hi - lo > o.resolution_rad) {
            const double mid = 0.5 * (lo + hi);
            const Depths dm = depths(shapes(hand, r.pose, k, q, mid), near, o.table);
            (dm.distal > 0 || table.stops_distal(dm) ? hi : lo) = mid;
          }
          extra = lo;
          distal_hit = depths(shapes(hand, r.pose, k, q, hi), near, o.table).distal > 0;  // not the table
          break;
        }
        extra = next;
      }
      const FingerShapes s = shapes(hand, r.pose, k, q, extra);
      touching(s, TouchedBy::kProximalLink, near, fc.contacts);
      if (distal_hit) {
        // Which of the two distal shapes: the one closer to touching at the stop.
        const FingerShapes sh = shapes(hand, r.pose, k, q, extra + o.resolution_rad);
        double pad = -1e300, link = -1e300;
        for (const Vec3& p : near) {
          pad = std::max(pad, pad_depth_m(sh.pad, p));
          link = std::max(link, capsule_depth_m(sh.distal, p));
        }
        touching(s, pad >= link ? TouchedBy::kPad : TouchedBy::kDistalLink, near, fc.contacts);
      }
    } else if (hit && fc.touched != TouchedBy::kTable) {
      const FingerShapes sh = shapes(hand, r.pose, k, q + o.resolution_rad, extra);
      double pad = -1e300, link = -1e300;
      for (const Vec3& p : near) {
        pad = std::max(pad, pad_depth_m(sh.pad, p));
        link = std::max(link, capsule_depth_m(sh.distal, p));
      }
      fc.touched = pad >= link ? TouchedBy::kPad : TouchedBy::kDistalLink;
      touching(shapes(hand, r.pose, k, q, extra), fc.touched, near, fc.contacts);
    }
    r.pose.joints.proximal_rad[k] = q;
    r.pose.joints.distal_extra_rad[k] = extra;
    if (!fc.contacts.empty()) ++r.fingers_touching;
    r.contacts.insert(r.contacts.end(), fc.contacts.begin(), fc.contacts.end());
  }
  r.final_collisions = hand_collisions(hand, forward_kinematics(hand, r.pose), cloud_m, 0.0);
  return r;
}

}  // namespace prehend::robot
