// The canonical frame of the seeds: gravity -y (up = +y), the person faces the object's front
// along +z, metres. Input models turn into it by a rotation (and optional scaling); every result
// goes back through the same transform.
#pragma once

#include "prehend/geometry/mesh.h"

#include <Eigen/Geometry>

#include <string>

namespace prehend::geometry {

/// Which input directions are up and front. Both unit, orthogonal.
struct Frame {
  Vec3 up = Vec3::UnitY();
  Vec3 front = Vec3::UnitZ();
};

/// Parses an axis name: "x", "+y", "-z" (case-insensitive) or "a,b,c". Throws InputError
/// naming `option` on anything else.
Vec3 parse_axis(const std::string& text, const std::string& option);
/// Checks up and front are non-zero and orthogonal (within 1e-6 after normalising); throws
/// InputError otherwise. Returns the normalised frame.
Frame make_frame(const Vec3& up, const Vec3& front);

struct CanonicalOptions {
  bool fit_to_box = false;  // seed 000's pre-processing: scale to fit a box of side box_side_m
  double box_side_m = 0.5;  // side of that box
  bool center = false;      // move the bounding-box centre to the origin
};

/// The transform from the input frame (metres) to the canonical frame, and back.
struct CanonicalTransform {
  // rotation, uniform scale, translation: p_canonical = T_canonical_input * p_input
  Eigen::Affine3d T_canonical_input = Eigen::Affine3d::Identity();
  double scale = 1.0;  // the uniform scale inside T_canonical_input

  Vec3 point_to_canonical(const Vec3& p_input) const { return T_canonical_input * p_input; }
  Vec3 point_to_input(const Vec3& p_canonical) const {
    return T_canonical_input.inverse() * p_canonical;
  }
  Vec3 normal_to_input(const Vec3& n_canonical) const {
    return (T_canonical_input.linear().transpose() * n_canonical).normalized();
  }
  Vec3 normal_to_canonical(const Vec3& n_input) const {
    return (T_canonical_input.linear() * n_input).normalized();
  }
};

/// The transform that turns `frame` into the canonical one for a model with the given bounding
/// box (the box is needed only for fit_to_box and center): p_c = s R (p - c), R up = +y,
/// R front = +z, c the box centre when centering (else 0). fit_to_box scales the rotated box's
/// largest side to box_side_m (exact for axis-aligned frames; for an oblique frame the rotated
/// box of the input box is larger than the model's own canonical box). Throws InputError when
/// fit_to_box is asked for an empty or zero-size box.
CanonicalTransform canonical_transform(const Frame& frame, const BoundingBox& input_box,
                                       const CanonicalOptions& options = {});

/// Applies `transform` to every vertex of `mesh` (winding is kept: the transform is proper).
TriangleMesh transformed(const TriangleMesh& mesh, const CanonicalTransform& transform);
PointCloud transformed(const PointCloud& cloud, const CanonicalTransform& transform);

}  // namespace prehend::geometry
