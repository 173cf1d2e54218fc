// Issue 16: a heuristic completion of the graspable component seen from one depth view. A single
// view shows only the camera-facing side of a handle: every visible normal faces the camera, so
// the triplet search finds force closure only on silhouette points and the gripper finds an
// antipodal pair only across a round handle seen side-on (measured: BH8 39 of 52 recognised runs
// without a force-closure triplet, docs/barrett-hand.md "End to end"). Following the symmetry
// assumption of Schiebener, Schmidt, Vahrenkamp & Asfour, "Heuristic 3D object shape completion
// based on symmetry and scene context" (IROS 2016), and the camera-centric "object shell" of
// an observed entry surface and an inferred exit surface along the view rays (Chavan-Dafle et al.,
// arXiv:2109.06837), the hidden back is taken as the mirror image of the visible side about the
// plane perpendicular to the view axis through the visible points' far silhouette. This is a
// HEURISTIC: the back is assumed, not seen; the physics check on the real mesh is the judge.
#pragma once

#include "prehend/robot/contact.h"

#include <span>
#include <vector>

namespace prehend::robot {

struct MirrorCompletionOptions {
  // The mirror plane's depth along the view axis: this quantile of the graspable points' depths
  // (the far silhouette; a quantile rather than the maximum so one noisy point does not move it).
  double far_quantile = 0.95;
  // The graspable points fall into pieces (two handles, a stray SVM label on the body): points
  // closer than this are one piece (single linkage), and each piece of at least 3 points is
  // mirrored about its own plane; smaller pieces are kept as seen. 0: one piece.
  double link_distance_m = 0.03;
  // The table's up (unit; zero: no table). With a table the mirror plane is perpendicular to it
  // too (issue 16, as Schiebener et al. constrain the symmetry plane by the supporting plane):
  // the mirror axis is the view axis's horizontal part, so images keep their height above the
  // table. A view within 10 deg of up has no horizontal part to speak of: then the view axis.
  geometry::Vec3 up = geometry::Vec3::Zero();
};

struct MirrorCompletion {
  std::vector<Contact> graspable;     // the visible graspable points, then their mirror images
  std::vector<geometry::Vec3> cloud;  // the whole visible cloud, then the mirrored points
  std::size_t mirrored = 0;           // mirror images added (visible points in front of the plane)
  double plane_depth_m = 0;           // the largest piece's plane: p . axis = plane_depth_m
  geometry::Vec3 axis = geometry::Vec3::Zero();  // the mirror planes' normal (mirror_axis)
  int pieces = 0;                     // pieces mirrored
};

/// The graspable points `graspable` of the visible cloud `cloud`, completed piece by piece by
/// their mirror image about the plane perpendicular to the mirror axis a at the `far_quantile`
/// of the piece's depths p . a. a is `view_axis` (unit: from the camera into the scene), or with
/// a table (options.up) its part perpendicular to up, normalised (mirror_axis). Each point in
/// front of its plane gets an image p + 2 (s - p . a) a with its normal reflected,
/// n - 2 (n . a) a. Fewer than 3 graspable points are returned unchanged (nothing mirrored).
MirrorCompletion mirror_complete(std::span<const Contact> graspable, std::span<const geometry::Vec3> cloud,
                                 const geometry::Vec3& view_axis, const MirrorCompletionOptions& options = {});

/// The mirror axis: `view_axis` without a table (up zero) or when the view is within 10 deg of
/// up or down; else view_axis - (view_axis . up) up, normalised (a plane perpendicular to it
/// contains up, so it stands perpendicular to the table).
geometry::Vec3 mirror_axis(const geometry::Vec3& view_axis, const geometry::Vec3& up);

// Issue 16 (session 9): the occlusion shadow. A depth camera sees each surface point along a ray
// from its centre; the space behind that point along the ray is unseen, so possibly occupied.
// Planning only on the seen points let fingers, palm and gripper pads close into the unseen side
// of the object (measured: BH8 16 of 60 runs, Franka 6, "the hand starts N mm inside the
// object" in the physics check). This is a HEURISTIC in its depth: the shadow of a seen point
// not on the graspable part is taken as occupied for `depth_m` behind it (not to infinity: a
// one-view scan would then forbid every hand behind the object) and never below the table; the
// graspable part's hidden side is the mirror completion (its fingers must reach behind it), so
// its points cast no shadow.
struct ShadowOptions {
  double depth_m = 0.04;           // how deep the shadow of a seen point goes along its ray
  double voxel_m = 0.005;          // the shadow is sampled along each ray at this step, and one
                                   // sample is kept per voxel of this edge
  double graspable_near_m = 0.01;  // seen points this close to a graspable point cast no shadow
};

struct OcclusionShadow {
  std::vector<geometry::Vec3> points;  // the samples of the occluded space
  std::size_t casting = 0;             // seen points that cast a shadow
};

/// The occluded space behind the seen points `visible` of a camera at `eye_m`, sampled: for each
/// point p farther than graspable_near_m from every point of `graspable` (the seen graspable
/// points), p + t (p - eye)/|p - eye| for t = voxel_m, 2 voxel_m, ... up to depth_m, dropping
/// samples below `table` (when active) and keeping the first sample in each voxel_m voxel.
OcclusionShadow occlusion_shadow(std::span<const geometry::Vec3> visible, const geometry::Vec3& eye_m,
                                 std::span<const Contact> graspable, const SupportPlane& table,
                                 const ShadowOptions& options = {});

/// plan-hand's completion stage on a depth scan (issue 16), in one place for the command and the
/// bench: the occlusion shadow of the seen points off the graspable part (skipped when
/// shadow.depth_m is 0), then the mirror completion of the graspable points with its plane
/// perpendicular to `table`. `mirror.cloud` is the seen cloud, the mirrored points, then the
/// shadow's points: the cloud the hand must clear.
struct ScanCompletion {
  MirrorCompletion mirror;
  OcclusionShadow shadow;
};
ScanCompletion complete_scan(std::span<const Contact> graspable, std::span<const geometry::Vec3> cloud,
                             const geometry::Vec3& eye_m, const geometry::Vec3& view_axis,
                             const SupportPlane& table, const ShadowOptions& shadow = {});

}  // namespace prehend::robot
