// Hand configuration of seed 001, Eq. 7: the BarrettHand's wrist position, wrist orientation
// and four joints that put the fingertips on a contact triplet, with the wrist outside the
// cloud's ellipsoid and the joints within their limits. NLopt's SLSQP with analytic gradients,
// from several starts (docs/barrett-hand.md, "Hand configuration").
#pragma once

#include "prehend/robot/barrett_hand.h"
#include "prehend/robot/force_closure.h"

#include <Eigen/Core>

#include <array>
#include <span>
#include <vector>

namespace prehend::robot {

/// The cloud's mean and covariance (Eq. 7's p-bar and D).
struct CloudEllipsoid {
  geometry::Vec3 mean_m = geometry::Vec3::Zero();
  Eigen::Matrix3d covariance_m2 = Eigen::Matrix3d::Identity();
  /// (p - mean)^T D^-1 (p - mean): > 1 outside the ellipsoid.
  double mahalanobis2(const geometry::Vec3& p_m) const;
};
/// Mean and covariance of `cloud_m` (at least 1 point; a tiny multiple of the identity keeps a
/// flat cloud's covariance invertible). Throws InputError on an empty cloud.
CloudEllipsoid cloud_ellipsoid(std::span<const geometry::Vec3> cloud_m);

struct HandConfigurationOptions {
  BarrettHandModel hand;
  double tip_tolerance_m = 0.004;          // success: every fingertip this close to its contact
  double penetration_tolerance_m = 0.002;  // success: no cloud point deeper in a link or the palm
  double collision_weight = 10.0;  // soft penalty on link, palm and table penetration (our
                                   // addition; 0: Eq. 7 only)
  int collision_points = 400;      // cloud points (evenly strided) the penalty looks at, plus...
  double near_contact_m = 0.04;    // ... the points this close to a contact (where fingers touch),
  int near_contact_points = 600;   //     at most this many of them (evenly strided)
  int max_evaluations = 300;       // SLSQP evaluations per start
  bool all_assignments = true;     // starts for all 6 finger-to-contact assignments (else 1)
  bool both_sides = true;          // starts with the palm on either side of the contact plane
  SupportPlane table;              // issue 16: the table the object rests on (inactive: none).
                                   // Starts from under it are refused, the configured and the
                                   // open hand are SLSQP constraints above it (table_depths;
                                   // and penalised below it), and a success stays above it
  bool table_constraints = true;   // the table as hard SLSQP constraints (else the penalty only)
};

/// One configuration and how well it does.
struct HandConfiguration {
  HandPose pose;
  std::array<int, 3> contact_of_finger{0, 1, 2};  // finger k (F1, F2, F3) goes to contact [k]
  std::array<double, 3> tip_errors_m{0, 0, 0};    // |fingertip k - its contact|
  double objective_m = 0;        // Eq. 7: the sum of the three fingertip distances
  double wrist_mahalanobis2 = 0; // Eq. 7's constraint value, > 1 required
  CollisionReport collisions;    // over the whole cloud, with penetration_tolerance_m (links,
                                 // pads, palm; no zone round the contacts is exempt)
  double below_table_m = -1e300; // how far the hand reaches below options.table (< 0: above)
  bool success = false;          // tips within tolerance, no penetration, wrist outside, above
                                 // the table
  int starts = 0;                // starts tried
  int starts_below_table = 0;    // starts refused before solving: their wrist under the table
  long evaluations = 0;          // objective evaluations over all starts
};

/// The value and gradient (10 entries: wrist position, rotation-vector increment, spread,
/// proximal 1-3) of the optimised objective at `x`, about the base orientation `base`:
/// orientation = exp(x[3..5]) * base. Exposed for the finite-difference test.
struct HandObjective {
  double value = 0;
  Eigen::Matrix<double, 10, 1> gradient = Eigen::Matrix<double, 10, 1>::Zero();
};
HandObjective hand_objective(const Eigen::Matrix<double, 10, 1>& x,
                             const Eigen::Quaterniond& base, const Triplet& contacts,
                             const std::array<int, 3>& contact_of_finger,
                             std::span<const geometry::Vec3> collision_points_m,
                             const HandConfigurationOptions& options);

/// Issue 16: the table as Eq. 7's hard constraints (SLSQP, c_i(x) <= 0): how far each chain
/// point (base, knuckle, distal, tip end, fingertip of F1-F3; plus the link radius) lies below
/// `options.table` for the configured hand (rows 0-14) and for the open hand, every proximal joint
/// at 0, as it arrives before the fingers close (rows 15-29), and each palm disc (wrist, palm
/// surface; plus the rim's reach) (rows 30-31); with their gradients in x (as hand_objective).
/// Exposed for the finite-difference test. Throws InputError without an active table.
struct TableDepths {
  static constexpr int kRows = 32;
  Eigen::Matrix<double, kRows, 1> value = Eigen::Matrix<double, kRows, 1>::Zero();
  Eigen::Matrix<double, kRows, 10> gradient = Eigen::Matrix<double, kRows, 10>::Zero();
};
TableDepths table_depths(const Eigen::Matrix<double, 10, 1>& x, const Eigen::Quaterniond& base,
                         const HandConfigurationOptions& options);

/// How far the BarrettHand at `pose` (palm cylinder, link capsules) reaches below `table`
/// (negative: above it; -1e300 for an inactive table).
double hand_below_table_m(const BarrettHandModel& hand, const HandPose& pose, const SupportPlane& table);

/// The pose that x (as above) describes.
HandPose pose_from_parameters(const Eigen::Matrix<double, 10, 1>& x,
                              const Eigen::Quaterniond& base);

/// Scores a given pose against the contacts and the cloud (the success test of the seed).
HandConfiguration evaluate_configuration(const HandPose& pose, const Triplet& contacts,
                                         const std::array<int, 3>& contact_of_finger,
                                         std::span<const geometry::Vec3> cloud_m,
                                         const CloudEllipsoid& ellipsoid,
                                         const HandConfigurationOptions& options);

/// Eq. 7 from several starts (finger assignments x palm sides); the best successful result,
/// else the one with the smallest objective. Every start refused by the table: starts = 0.
[[nodiscard]] HandConfiguration configure_hand(const Triplet& contacts,
                                               std::span<const geometry::Vec3> cloud_m,
                                               const HandConfigurationOptions& options = {});

/// Every start's solution of Eq. 7 (issue 16: the planner tries the next one when the best fails
/// a check on the scan), and what the starts cost.
struct HandConfigurations {
  std::vector<HandConfiguration> solved;  // one per start solved, successful ones first, then by
                                          // objective (ties in the order of the starts); each
                                          // carries the totals below
  int starts = 0;                         // starts solved
  int starts_below_table = 0;             // starts refused before solving
  long evaluations = 0;                   // objective evaluations over all starts
};
/// configure_hand's starts, all kept: solved.front() is configure_hand's result.
[[nodiscard]] HandConfigurations configure_hand_starts(const Triplet& contacts,
                                                       std::span<const geometry::Vec3> cloud_m,
                                                       const HandConfigurationOptions& options = {});

/// The joints only, with the wrist fixed at `wrist` (e.g. predicted by the ELM): the four
/// joints that bring the fingertips closest to the contacts, scored like configure_hand.
[[nodiscard]] HandConfiguration configure_fingers(const geometry::Vec3& wrist_position_m,
                                                  const Eigen::Quaterniond& orientation,
                                                  const Triplet& contacts,
                                                  const std::array<int, 3>& contact_of_finger,
                                                  std::span<const geometry::Vec3> cloud_m,
                                                  const HandConfigurationOptions& options = {});

}  // namespace prehend::robot
