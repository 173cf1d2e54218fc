// Volume, centroid and inertia of a solid bounded by a closed triangle mesh (divergence theorem),
// or the surface centroid of an open one.
#pragma once

#include "prehend/geometry/mesh.h"

#include <Eigen/Core>

namespace prehend::geometry {

struct MassProperties {
  bool closed = false;           // true: the solid's properties; false: surface properties only
  double volume_m3 = 0.0;        // signed-volume sum; meaningful only when closed
  double area_m2 = 0.0;          // surface area
  Vec3 centroid_m = Vec3::Zero();  // closed: centroid of the solid; open: area-weighted surface centroid
  Eigen::Matrix3d inertia_about_centroid = Eigen::Matrix3d::Zero();  // unit density, kg m^2 per (kg/m^3); zero when open
};

/// Mass properties of `mesh`. `closed` says whether the mesh bounds a solid (from repair()).
/// A closed mesh must be consistently outward-oriented; the volume is then positive.
MassProperties mass_properties(const TriangleMesh& mesh, bool closed);

}  // namespace prehend::geometry
