#include "prehend/robot/plan_hand.h"

#include "prehend/error.h"
#include "prehend/geometry/parallel.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

namespace prehend::robot {

using geometry::Vec3;

namespace {

// The closed hand's contacts for its epsilon quality: at most kQualityContacts of them, in
// farthest-point order from the first (the hull's extreme wrenches come from contacts far
// apart). Every cloud point within 0.5 mm of a touching shape is a contact, and Qhull's 6-D hull
// of all of them (8 cone edges each) took minutes and 0.5 GB when the hand closed on a 3 mm
// cube (1,500 samples, every one a contact); fewer contacts are kept as they are.
constexpr std::size_t kQualityContacts = 48;

std::vector<Contact> quality_contacts(const std::vector<Contact>& all) {
  if (all.size() <= kQualityContacts) return all;
  std::vector<Contact> out = {all.front()};
  std::vector<double> gap(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) gap[i] = (all[i].position_m - all[0].position_m).squaredNorm();
  while (out.size() < kQualityContacts) {
    const auto far = static_cast<std::size_t>(std::max_element(gap.begin(), gap.end()) - gap.begin());
    out.push_back(all[far]);
    for (std::size_t i = 0; i < all.size(); ++i)
      gap[i] = std::min(gap[i], (all[i].position_m - all[far].position_m).squaredNorm());
  }
  return out;
}

}  // namespace

PlanHandOptions resolved(const PlanHandOptions& options) {
  PlanHandOptions o = options;
  o.search.friction = o.friction;
  o.hand.table = o.table;   // Eq. 7 knows the table too (issue 16) ...
  o.close.table = o.table;  // ... and so do the closing fingers
  if (o.area_from_hand) {
    const AreaRange a = fingertip_area_range(o.hand.hand);
    o.search.cost.min_area_m2 = a.min_m2;
    o.search.cost.max_area_m2 = a.max_m2;
    o.search.cost.max_side_m = a.max_side_m;
  }
  return o;
}

namespace {

// The closed hand's four checks, each requiring the ones before: the palm clear of the cloud,
// the hand above the table (within the tolerance), three fingers touching, the closed contacts
// in force closure (the last is close_and_check's success and the plan's closed_success).
struct ClosedChecks {
  bool palm_clear = false, above_table = false, three_touching = false, force_closure = false;
};
ClosedChecks check_closed(const ClosedHand& closed, const HullQuality& quality, double below_table_m,
                          double penetration_tolerance_m) {
  ClosedChecks c;
  c.palm_clear = closed.palm_clear;
  c.above_table = c.palm_clear && below_table_m <= penetration_tolerance_m;
  c.three_touching = c.above_table && closed.fingers_touching == 3;
  c.force_closure = c.three_touching && quality.force_closure;
  return c;
}

}  // namespace

PlanChecks plan_checks(const HandPlan& plan, double penetration_tolerance_m) {
  PlanChecks c;
  c.triplet = plan.search.found();
  c.configured = c.triplet && plan.hand.starts > 0;
  const ClosedChecks k = check_closed(plan.closed, plan.closed_quality, plan.below_table_m, penetration_tolerance_m);
  c.palm_clear = c.configured && k.palm_clear;
  c.closed_above_table = c.configured && k.above_table;
  c.three_fingers_touching = c.configured && k.three_touching;
  c.closed_force_closure = c.configured && k.force_closure;
  c.passed = c.triplet + c.configured + c.palm_clear + c.closed_above_table + c.three_fingers_touching +
             c.closed_force_closure;
  return c;
}

std::string failure_reason(const HandPlan& plan, double penetration_tolerance_m) {
  const PlanChecks c = plan_checks(plan, penetration_tolerance_m);
  if (!c.triplet) return "no force-closure triplet with the hand's fingertip area among the graspable points";
  if (!c.configured) return "every approach to the force-closure triplets comes from under the table";
  if (!c.palm_clear) return "the hand's palm is inside the object";
  if (!c.closed_above_table) return "the closed hand goes through the table";
  if (!c.three_fingers_touching)
    return "only " + std::to_string(plan.closed.fingers_touching) + " of 3 fingers touch the object when closed";
  if (!c.closed_force_closure) return "the closed fingers' contacts are not in force closure";
  return "";
}

bool better_plan(const HandPlan& a, const HandPlan& b, double penetration_tolerance_m) {
  const int pa = plan_checks(a, penetration_tolerance_m).passed, pb = plan_checks(b, penetration_tolerance_m).passed;
  if (pa != pb) return pa > pb;
  if (a.closed.fingers_touching != b.closed.fingers_touching) return a.closed.fingers_touching > b.closed.fingers_touching;
  if (a.closed_quality.epsilon != b.closed_quality.epsilon) return a.closed_quality.epsilon > b.closed_quality.epsilon;
  return a.hand.objective_m < b.hand.objective_m;
}

namespace {

// The cloud's centre and its largest distance from it: the epsilon's torque reference.
struct CloudReference {
  Vec3 centre_m;
  double radius_m;
};
CloudReference cloud_reference(std::span<const Vec3> cloud_m, const CloudEllipsoid& ellipsoid) {
  double radius_m = 0;
  for (const Vec3& q : cloud_m) radius_m = std::max(radius_m, (q - ellipsoid.mean_m).norm());
  return {ellipsoid.mean_m, std::max(radius_m, 1e-9)};
}

ClosedGrasp close_and_check(const HandPose& pose, std::span<const Vec3> cloud_m, const PlanHandOptions& o,
                            const CloudReference& ref) {
  ClosedGrasp g;
  g.closed = close_fingers(o.hand.hand, pose, cloud_m, o.close);
  if (!g.closed.contacts.empty()) {
    g.quality = wrench_hull_quality(quality_contacts(g.closed.contacts), o.friction,
                                    {.cone_edges = o.cone_edges, .centroid_m = ref.centre_m, .torque_length_m = ref.radius_m});
  }
  g.below_table_m = hand_below_table_m(o.hand.hand, g.closed.pose, o.table);
  g.success = check_closed(g.closed, g.quality, g.below_table_m, o.hand.penetration_tolerance_m).force_closure;
  return g;
}

// The closed hand of one configuration, its epsilon and the table (plan.hand set).
void close_and_score(HandPlan& plan, std::span<const Vec3> cloud_m, const PlanHandOptions& o,
                     const CloudReference& ref) {
  ClosedGrasp g = close_and_check(plan.hand.pose, cloud_m, o, ref);
  plan.closed = std::move(g.closed);
  plan.closed_quality = g.quality;
  plan.below_table_m = g.below_table_m;
  plan.closed_success = g.success;
  plan.success = plan.search.found() && plan.closed_success;
}

// Where a configured candidate of a found triplet was refused (the first failed check).
void count_refusal(const HandPlan& plan, double tolerance_m, PlanRejections& r) {
  ++r.configurations;
  const PlanChecks c = plan_checks(plan, tolerance_m);
  if (!c.palm_clear) ++r.palm_inside;
  else if (!c.closed_above_table) ++r.closed_below_table;
  else if (!c.three_fingers_touching) ++r.fingers_not_touching;
  else if (!c.closed_force_closure) ++r.not_force_closure;
}

}  // namespace

ClosedGrasp close_and_check(const HandPose& pose, std::span<const Vec3> cloud_m, const PlanHandOptions& options) {
  if (cloud_m.empty()) throw InputError("point cloud", "no points");
  const PlanHandOptions o = resolved(options);
  return close_and_check(pose, cloud_m, o, cloud_reference(cloud_m, cloud_ellipsoid(cloud_m)));
}

HandPlan plan_hand(std::span<const Contact> graspable, std::span<const Vec3> cloud_m,
                   const PlanHandOptions& options) {
  if (graspable.size() < 3)
    throw InputError("graspable points", "need at least 3, got " + std::to_string(graspable.size()));
  if (cloud_m.empty()) throw InputError("point cloud", "no points");
  const PlanHandOptions o = resolved(options);
  const double tolerance_m = o.hand.penetration_tolerance_m;
  const CloudReference ref = cloud_reference(cloud_m, cloud_ellipsoid(cloud_m));

  HandPlan best;
  bool have = false;
  PlanRejections rejected;
  int attempts = 0;
  auto consider = [&](HandPlan& plan) {
    if (!have || better_plan(plan, best, tolerance_m)) best = std::move(plan), have = true;
  };
  for (int a = 0; a < std::max(1, o.attempts) && !(have && best.success); ++a) {
    attempts = a + 1;
    TripletSearchOptions s = o.search;
    s.seed = o.search.seed + static_cast<std::uint64_t>(a);
    HandPlan base;
    base.search = dpso_triplet_search(graspable, s);
    base.triplet = base.search.best;
    for (int k = 0; k < 3; ++k) base.contacts[k] = graspable[base.triplet[k]];
    base.quality = wrench_hull_quality(base.contacts, o.friction,
                                       {.cone_edges = o.cone_edges, .centroid_m = ref.centre_m, .torque_length_m = ref.radius_m});
    const HandConfigurations configs = configure_hand_starts(base.contacts, cloud_m, o.hand);
    rejected.starts_below_table += configs.starts_below_table;
    if (configs.solved.empty()) {
      // Every start came from under the table: nothing to close; the next attempt goes on.
      if (base.search.found()) ++rejected.triplets_below_table;
      base.hand.starts_below_table = configs.starts_below_table;
      consider(base);
      continue;
    }
    // Issue 16: the triplet's configurations in Eq. 7's order (successful, then by objective),
    // each closed and checked, until one can be placed: its palm clear of the cloud and the
    // closed hand above the table. The checks after those (three fingers touching, force
    // closure on the cloud) rank the candidates but do not send the search to the next
    // configuration: on a one-view cloud they are not the physics' verdict (measured, session 9:
    // going on to the first configuration in force closure on the cloud held 6 of 60 in the
    // study, against 8). A triplet not in force closure is configured and closed once, for the
    // report.
    const std::size_t tries = base.search.found() && o.every_configuration ? configs.solved.size() : 1;
    for (std::size_t k = 0; k < tries; ++k) {
      HandPlan plan = base;
      plan.hand = configs.solved[k];
      plan.configuration = static_cast<int>(k);
      close_and_score(plan, cloud_m, o, ref);
      if (plan.search.found()) count_refusal(plan, tolerance_m, rejected);
      const bool placed = plan_checks(plan, tolerance_m).closed_above_table;
      consider(plan);
      if (placed) break;
    }
  }
  best.attempts = attempts;
  best.rejected = rejected;
  return best;
}

ConfigurationCollection collect_configurations(std::span<const GraspablePart> parts, int per_part,
                                               const PlanHandOptions& options, unsigned threads) {
  const PlanHandOptions o = resolved(options);
  const int attempts = std::max(1, o.attempts);
  std::vector<ConfigurationCollection> per(parts.size());
  geometry::parallel_for(parts.size(), threads, 1, [&](std::size_t begin, std::size_t end, unsigned) {
    for (std::size_t p = begin; p < end; ++p) {
      const GraspablePart& part = parts[p];
      ConfigurationCollection& out = per[p];
      if (part.graspable.size() < 3 || part.cloud_m.empty()) continue;
      const CloudReference ref = cloud_reference(part.cloud_m, cloud_ellipsoid(part.cloud_m));
      std::set<TripletIndex> seen;  // sorted triplets already collected on this part
      for (int i = 0; i < per_part; ++i) {
        ++out.seeds;
        for (int a = 0; a < attempts; ++a) {
          TripletSearchOptions s = o.search;
          s.seed = o.search.seed * 1000003ULL + p * 7919ULL +
                   static_cast<std::uint64_t>(i) * static_cast<std::uint64_t>(attempts) +
                   static_cast<std::uint64_t>(a);
          const TripletSearchResult r = dpso_triplet_search(part.graspable, s);
          ++out.searches;
          if (!r.found()) continue;
          ++out.found;
          TripletIndex key = r.best;
          std::sort(key.begin(), key.end());
          if (seen.count(key)) {
            ++out.duplicates;
            continue;
          }
          Triplet c;
          for (int k = 0; k < 3; ++k) c[k] = part.graspable[r.best[k]];
          const HandConfiguration h = configure_hand(c, part.cloud_m, o.hand);
          ClosedGrasp closed = close_and_check(h.pose, part.cloud_m, o, ref);
          if (!closed.success) continue;
          seen.insert(key);
          ++out.configured;
          CollectedConfiguration cc;
          cc.part = static_cast<int>(p);
          cc.triplet = r.best;
          cc.hand = h;
          cc.closed = std::move(closed.closed);
          cc.closed_quality = closed.quality;
          cc.sample.orientation = h.pose.orientation;
          cc.sample.wrist_position_m = h.pose.wrist_position_m;
          for (int k = 0; k < 3; ++k) cc.sample.contacts[k] = c[h.contact_of_finger[k]];
          out.configurations.push_back(cc);
          break;
        }
      }
    }
  });
  ConfigurationCollection all;
  for (ConfigurationCollection& c : per) {
    all.configurations.insert(all.configurations.end(), c.configurations.begin(),
                              c.configurations.end());
    all.seeds += c.seeds;
    all.searches += c.searches;
    all.found += c.found;
    all.duplicates += c.duplicates;
    all.configured += c.configured;
  }
  return all;
}

}  // namespace prehend::robot
