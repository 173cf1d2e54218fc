// Internal to prehend::synth (and its tests): the Open CASCADE side of the generators.
#pragma once

#include "prehend/synth/catalogue.h"

#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS_Shape.hxx>

#include <vector>

namespace prehend::synth::detail {

/// A solid with the set of its faces that came from graspable primitives, tracked through the
/// booleans and fillets by their history (Modified / IsDeleted).
struct LabelledSolid {
  TopoDS_Shape shape;
  TopTools_IndexedMapOfShape handle_faces;
  std::vector<geometry::BoundingBox> handle_regions;  // where the generator put the handles
};

/// Builds `spec` (one generator per family, src/synth/families.cpp). The result is one solid.
LabelledSolid build_solid(const ObjectSpec& spec);

}  // namespace prehend::synth::detail
