// Graspable parts from the synthetic catalogue (include/prehend/synth/catalogue.h) for the robot
// studies: surface samples of the whole object as the cloud, the samples on Handle triangles as
// the graspable points. Shared by bench/robot_bench.cpp. Everything here is synthetic.
#pragma once

#include "prehend/geometry/random.h"
#include "prehend/geometry/sampling.h"
#include "prehend/robot/plan_hand.h"
#include "prehend/synth/catalogue.h"

#include <string>
#include <vector>

namespace prehend::robot::test {

/// The whole object's surface samples as the cloud; `graspable_samples` samples drawn on the
/// Handle triangles alone (so that a small handle on a large object still gets dense points).
inline GraspablePart part_from_object(const synth::SynthObject& object, std::size_t samples,
                                      std::size_t graspable_samples, std::uint64_t seed) {
  geometry::Random rng(seed);
  GraspablePart part;
  part.name = object.spec.name;
  part.cloud_m = geometry::sample_surface(object.mesh, samples, {}, rng).points;
  geometry::TriangleMesh handle;
  handle.vertices = object.mesh.vertices;
  for (std::size_t t = 0; t < object.mesh.num_triangles(); ++t) {
    if (object.labels[t] == synth::PartLabel::Handle) handle.triangles.push_back(object.mesh.triangles[t]);
  }
  if (handle.empty()) return part;
  const geometry::SurfaceSamples s = geometry::sample_surface(handle, graspable_samples, {}, rng);
  for (std::size_t i = 0; i < s.size(); ++i) part.graspable.push_back({s.points[i], s.normals[i]});
  return part;
}

/// The first `count` objects of the default catalogue (seed 1) that have a handle.
inline std::vector<GraspablePart> catalogue_parts(std::size_t count, std::size_t samples = 3000,
                                                  std::size_t graspable_samples = 400) {
  synth::CatalogueOptions options;
  options.count = count;
  std::vector<GraspablePart> parts;
  for (const synth::ObjectSpec& spec : synth::draw_catalogue(options)) {
    GraspablePart p = part_from_object(synth::build_object(spec), samples, graspable_samples, 7);
    if (p.graspable.size() >= 3) parts.push_back(std::move(p));
  }
  return parts;
}

}  // namespace prehend::robot::test
