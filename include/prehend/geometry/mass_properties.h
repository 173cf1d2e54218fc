// Volume, centroid and inertia of a solid bounded by a closed triangle mesh (divergence theorem),
// or the surface centroid of an open one.
#pragma once

#include "prehend/geometry/mesh.h"

#include <Eigen/Core>

namespace prehend::geometry {

struct MassProperties {
  bool closed = false;     // true: the solid's properties; false: surface properties only
  double volume_m3 = 0.0;  // signed-volume sum; meaningful only when closed
  double area_m2 = 0.0;    // surface area
  // closed: centroid of the solid; open: area-weighted surface centroid
  Vec3 centroid_m = Vec3::Zero();
  // inertia tensor about the centroid for unit density, kg m^2 per (kg/m^3) (i.e. m^5); zero
  // when open
  Eigen::Matrix3d inertia_about_centroid = Eigen::Matrix3d::Zero();
};

/// Mass properties of `mesh`. `closed` says whether the mesh bounds a solid (from repair()).
/// A closed mesh must be consistently outward-oriented; the volume is then positive. A `closed`
/// mesh whose volume is (relative to its box) zero, such as a double-sided sheet, is reported as
/// open. Sums are taken about the bounding-box centre, so a part far from the origin keeps its
/// precision.
MassProperties mass_properties(const TriangleMesh& mesh, bool closed);

}  // namespace prehend::geometry
