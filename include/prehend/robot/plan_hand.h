// Seed 001's robot grasp planning after segmentation: on the graspable points, the DPSO
// force-closure triplet (Eq. 6), its epsilon quality, and the BarrettHand configuration on it
// (Eq. 7). Plus the collection of successful configurations that trains the ELM (Eq. 9).
#pragma once

#include "prehend/robot/close_hand.h"
#include "prehend/robot/elm.h"
#include "prehend/robot/hand_configuration.h"
#include "prehend/robot/triplet_search.h"
#include "prehend/robot/wrench_hull.h"

#include <span>
#include <string>
#include <vector>

namespace prehend::robot {

struct PlanHandOptions {
  FrictionOptions friction;        // mu (seed: 0.6)
  TripletSearchOptions search;     // DPSO; its friction is replaced by `friction`
  HandConfigurationOptions hand;   // the BH8 and the success tolerances
  bool area_from_hand = true;      // Eq. 5's a_min, a_max from fingertip_area_range(hand)
  int cone_edges = 8;              // linearised cones of the epsilon quality
  int attempts = 4;                // DPSO runs (seeds seed, seed + 1, ...) until the grasp succeeds
  bool every_configuration = true; // issue 16: on a force-closure triplet, Eq. 7's solutions
                                   // (one per start) are closed and checked in Eq. 7's order until
                                   // one can be placed: palm clear, closed hand above the table
                                   // (else only the best start's, as before session 9)
  CloseFingersOptions close;       // closing the fingers from Eq. 7's wrist and spread
  SupportPlane table;              // the closed hand may not reach below it by more than the
                                   // penetration tolerance (issue 16: the hand would go through
                                   // the table)
};

/// What plan_hand refused on the way, over all its attempts (issue 16), by stage. The last five
/// count configurations of force-closure triplets, each at the first check it failed.
struct PlanRejections {
  int starts_below_table = 0;    // Eq. 7 starts refused before solving: wrist under the table
  int triplets_below_table = 0;  // triplets every start of which was refused (not configured)
  int configurations = 0;        // configurations closed and checked (every_configuration)
  int palm_inside = 0;           // the open hand's palm or knuckles inside the cloud
  int closed_below_table = 0;    // the closed hand below the table
  int fingers_not_touching = 0;  // fewer than three fingers touch the cloud when closed
  int not_force_closure = 0;     // the closed contacts not in force closure
};

struct HandPlan {
  TripletIndex triplet{0, 0, 0};  // indices into the graspable points
  Triplet contacts;               // the chosen contacts
  TripletSearchResult search;     // the DPSO run that chose them
  HullQuality quality;            // Qhull force closure and Ferrari-Canny epsilon
  HandConfiguration hand;         // Eq. 7's solution
  ClosedHand closed;              // the fingers closed until contact from Eq. 7's wrist, spread
  HullQuality closed_quality;     // Ferrari-Canny epsilon on the closed hand's real contacts (at
                                  // most 48 of them, spread: plan_hand.cpp)
  bool closed_success = false;    // palm clear, all three fingers touching, closed_quality in
                                  // force closure, the hand above the table
  double below_table_m = 0;       // how far the closed hand reaches below the table (< 0: above)
  int attempts = 0;               // DPSO runs used
  int configuration = 0;          // which of the triplet's Eq. 7 solutions (0: Eq. 7's best)
  bool success = false;           // triplet found (FC and area) and closed_success
  PlanRejections rejected;        // over all attempts
};

/// The grasp test of one hand pose (plan_hand's closed_success; issue 16): the fingers closed
/// until contact from the pose's wrist and spread, the palm clear of the cloud, all three
/// fingers touching, the closed contacts in force closure (Ferrari-Canny epsilon on at most 48
/// of them, spread) and the closed hand above the table within the penetration tolerance.
struct ClosedGrasp {
  ClosedHand closed;
  HullQuality quality;       // on the closed contacts (default: none touched)
  double below_table_m = 0;  // how far the closed hand reaches below the table (< 0: above)
  bool success = false;
};
[[nodiscard]] ClosedGrasp close_and_check(const HandPose& pose, std::span<const geometry::Vec3> cloud_m,
                                          const PlanHandOptions& options = {});

/// Why a plan is not a grasp, as one line (empty for a success), the first failed stage of:
/// no force-closure triplet with the hand's fingertip area on the graspable points (a hand that
/// cannot close on anything ends here), every Eq. 7 start from under the table, the palm inside
/// the object, the closed hand below the
/// table, fewer than three fingers touching, the closed contacts not in force closure.
/// `penetration_tolerance_m` is the table's tolerance (HandConfigurationOptions).
std::string failure_reason(const HandPlan& plan, double penetration_tolerance_m);

/// The checks of a plan on the scan, in failure_reason's order: each holds only if the ones
/// before it hold (issue 16: the planner says how far its plan got, and which check refused it).
struct PlanChecks {
  bool triplet = false;                 // a force-closure triplet with the hand's fingertip area
  bool configured = false;              // Eq. 7 solved from a start above the table
  bool palm_clear = false;              // the open hand's palm and knuckles clear of the cloud
  bool closed_above_table = false;      // the closed hand above the table (within tolerance)
  bool three_fingers_touching = false;  // all three fingers touch the cloud when closed
  bool closed_force_closure = false;    // the closed contacts in force closure (= success)
  int passed = 0;                       // how many of the six hold
};
PlanChecks plan_checks(const HandPlan& plan, double penetration_tolerance_m);

/// Issue 16: the order in which plan_hand keeps candidates: more checks passed (plan_checks),
/// then more fingers touching, then the larger epsilon on the closed contacts, then the smaller
/// Eq. 7 objective. (Until session 9 the epsilon came before the checks, and a hand whose palm
/// was inside the object, closed on nothing, epsilon 0, beat every placed hand whose contacts
/// were not in force closure, epsilon < 0.)
bool better_plan(const HandPlan& a, const HandPlan& b, double penetration_tolerance_m);

/// The options with a_min / a_max of Eq. 5 from the hand and the friction copied into the search.
PlanHandOptions resolved(const PlanHandOptions& options);

/// Plans on `graspable` (points with outward normals, object frame) with the whole object's
/// `cloud_m` for the ellipsoid and the collisions. Up to `options.attempts` DPSO triplets; on each
/// force-closure triplet Eq. 7's solutions (every_configuration) are closed and checked in Eq.
/// 7's order until one can be placed (plan_checks' closed_above_table); a candidate that passes
/// every check ends the search, else the one kept is the best by better_plan. Throws InputError for fewer than 3 graspable points or an empty cloud.
[[nodiscard]] HandPlan plan_hand(std::span<const Contact> graspable, std::span<const geometry::Vec3> cloud_m,
                                 const PlanHandOptions& options = {});

/// A graspable part of one object: its graspable points and the object's whole cloud.
struct GraspablePart {
  std::string name;
  std::vector<Contact> graspable;
  std::vector<geometry::Vec3> cloud_m;
};

/// One collected configuration: which part, the ELM sample, and the plan it came from.
struct CollectedConfiguration {
  int part = 0;
  TripletIndex triplet{0, 0, 0};  // indices into the part's graspable points
  WristSample sample;  // contacts ordered by finger (F1, F2, F3)
  HandConfiguration hand;
  ClosedHand closed;           // the fingers closed from the configuration's wrist and spread
  HullQuality closed_quality;  // its force closure (required) and epsilon
};

/// The collection and what it cost.
struct ConfigurationCollection {
  // The successful configurations, by part, then by seed.
  std::vector<CollectedConfiguration> configurations;
  long seeds = 0;       // parts x per_part
  long searches = 0;    // DPSO runs
  long found = 0;       // DPSO runs whose best triplet is in force closure with the hand's area
  long duplicates = 0;  // of those, triplets already collected on the same part (not configured)
  long configured = 0;  // Eq. 7 solves whose closed grasp succeeded (= configurations.size())
};

/// Seed 001's collection for the ELM: on each part, `per_part` seeds (the seed's initial
/// triplets from different regions of the part); for each, like plan_hand, up to
/// `options.attempts` DPSO runs (distinct generator seeds) until one gives a triplet not yet
/// collected on that part whose Eq. 7 configuration, with the fingers closed until contact from
/// its wrist and spread, is a force-closure grasp (plan_hand's closed_success; issue 16: the
/// fingertip-on-contact test with its exempt zone is gone). A triplet found again (same
/// three points, any order) is skipped without solving, so no configuration appears twice.
/// Parts are planned in parallel (geometry::parallel_for, `threads`); the result does not depend
/// on the thread count.
ConfigurationCollection collect_configurations(std::span<const GraspablePart> parts, int per_part,
                                               const PlanHandOptions& options,
                                               unsigned threads = 1);

}  // namespace prehend::robot
