// The synthetic object catalogue (docs/synth.md): parametric solids of objects people carry in
// factories, standing in for the paper's GrabCAD database, which is not public. Everything here
// is synthetic. Solids are in metres, in the canonical frame (y up, front +z, resting on y = 0).
#pragma once

#include "prehend/geometry/mesh.h"

#include <cstdint>
#include <string>
#include <vector>

namespace prehend::synth {

/// Part label of a triangle: a graspable part (handle, grip, bail, hand hole) or the body.
enum class PartLabel : std::uint8_t { Body = 0, Handle = 1 };

/// "body" or "handle" (the names in the label files and the manifest).
const char* part_label_name(PartLabel label);

/// One drawn parameter; lengths in metres (keys end in `_m`).
struct Parameter {
  std::string key;
  double value = 0.0;
};

/// What a generator needs to build one object: drawn by draw_object(), built by build_object().
struct ObjectSpec {
  std::string name;    // "<family>_<index>", unique in a catalogue, used as the file stem
  std::string family;  // one of families()
  std::vector<Parameter> params;  // as drawn for the family, before `scale`
  // A scaled copy (seed 000: the paper's database added scaled copies of its models) is the
  // object `scaled_from` built from the same parameters and scaled by `scale` about the origin.
  double scale = 1.0;
  std::string scaled_from;  // empty for an original object

  /// The value of `key`; throws InternalError when the spec has no such parameter.
  double param(const std::string& key) const;
};

struct TessellationOptions {
  double deflection_rel = 2e-4;          // chordal deflection x bounding-box diagonal
  double angular_deflection_rad = 0.05;  // angle between neighbouring facets (volume error ~4e-4)
};

/// A built object: the tessellated solid with a part label per triangle and the exact mass
/// properties of the B-rep solid (Open CASCADE's BRepGProp).
struct SynthObject {
  ObjectSpec spec;
  geometry::TriangleMesh mesh;    // metres, canonical frame, outward-oriented, face by face
  std::vector<PartLabel> labels;  // #F: the part each triangle of `mesh` belongs to
  // Boxes the generator placed its graspable primitives in: every Handle triangle lies in one.
  std::vector<geometry::BoundingBox> handle_regions;
  double volume_m3 = 0.0;                              // of the B-rep solid
  geometry::Vec3 centroid_m = geometry::Vec3::Zero();  // of the B-rep solid
};

/// The families the catalogue draws from, in catalogue order.
const std::vector<std::string>& families();

/// Draws the parameters of one object of `family` (within the family's realistic ranges,
/// docs/synth.md) from a generator seeded with `seed`. Throws InputError for an unknown family.
ObjectSpec draw_object(const std::string& family, std::uint64_t seed, int index);

/// Builds `spec` as one closed solid with Open CASCADE and tessellates it.
/// Throws InternalError when Open CASCADE fails to build a single valid solid.
SynthObject build_object(const ObjectSpec& spec, const TessellationOptions& options = {});

struct CatalogueOptions {
  std::size_t count = 16;  // objects; families are taken in turn
  std::uint64_t seed = 1;  // the catalogue's seed; object i gets its own seed drawn from it
  TessellationOptions tessellation;  // of the STL files
  // Scaled copies (seed 000: 50 models plus 20 scaled copies) appended after the `count`
  // objects: copy j scales object `scaled_from` (drawn without repetition while there are
  // objects left) by a factor drawn uniformly in [scale_min, scale_max).
  std::size_t scaled_copies = 0;
  double scale_min = 0.8;   // smallest scale factor of a copy
  double scale_max = 1.25;  // largest scale factor of a copy
};

/// The specs of a catalogue: object i < count is of family families()[i % families().size()];
/// objects count .. count + scaled_copies - 1 are the scaled copies, named after their family
/// and index like the others. Throws InputError for scaled copies of an empty catalogue or a
/// scale range that is not 0 < scale_min <= scale_max.
std::vector<ObjectSpec> draw_catalogue(const CatalogueOptions& options);

/// One object as written by write_catalogue (file names relative to the output directory).
struct WrittenObject {
  ObjectSpec spec;
  std::string step_file, stl_file, labels_file;
  std::size_t triangles = 0;
  std::size_t handle_triangles = 0;
};

/// Builds the catalogue and writes, per object, `<name>.step` (unit metre), `<name>.stl`
/// (binary), `<name>.labels` (one label name per STL triangle, in STL order), and
/// `manifest.json` naming every object's files, family and parameters. Creates `dir`.
/// The same options give byte-identical STL, label and manifest files.
/// Throws InputError when `dir` cannot be written.
std::vector<WrittenObject> write_catalogue(const std::string& dir, const CatalogueOptions& options);

}  // namespace prehend::synth
