// A model file made ready for the grasp database: read, turned into the canonical frame, its
// hash, transform, centroid and size computed. `prehend db add-model` and `prehend serve` both
// register models through these functions (docs/database.md, "db add-model").
#pragma once

#include "prehend/data/grasp_database.h"
#include "prehend/geometry/frame.h"
#include "prehend/io/model.h"
#include "prehend/io/read_model.h"

#include <cstdint>
#include <string>
#include <vector>

namespace prehend::data {

struct ModelFileOptions {
  io::ReadOptions read;    // unit of unit-less files, CAD tessellation, repair
  geometry::Frame frame;   // the file's up and front axes (default +y up, +z front)
  std::string name;        // unique model name; empty: the file name's stem
  std::string family;      // object family, may be empty
  bool synthetic = false;  // a generated object, not a real one
  std::string added_at;    // ISO 8601 UTC time to store (data::is_timestamp); empty: now
};

/// A model file read and measured, not yet stored.
struct ModelFile {
  ModelRecord record;  // id 0; hash, transform, unit, centroid and size filled in
  io::Model model;     // as read: metres, the file's own frame
  geometry::TriangleMesh canonical_mesh;  // kind Mesh: canonical frame, metres
  geometry::PointCloud canonical_cloud;   // kind PointCloud: canonical frame, metres
  std::vector<std::string> warnings;      // one sentence each (e.g. an open mesh's centroid)
};

/// Reads `path` (io::read_model) and fills the record the way `db add-model` stores it: the
/// transform takes file coordinates (in the file's unit) to canonical metres; the centroid is
/// the solid's for a closed mesh, the surface centroid (with a warning) for an open one, the
/// mean point for a cloud; size_m is the canonical bounding-box diagonal.
/// Throws InputError naming the file when it cannot be read.
ModelFile read_model_file(const std::string& path, const ModelFileOptions& options = {});

/// `mesh` (metres, the file's frame, as io::read_model returns it) in the canonical frame of a
/// stored record: record.T_canonical_input applied to the coordinates in the file's unit.
geometry::TriangleMesh canonical_mesh(const io::Model& model, const ModelRecord& record);

struct AddModelFileResult {
  std::int64_t id = 0;  // the model's id in the database
  bool added = false;   // false: a file with the same content was already stored
  std::string name;     // the stored name
  std::vector<std::string> warnings;
};

/// Adds the model in `path` to `db` unless a file with the same content (SHA-256) is already
/// stored; the file is read only when it is new. Throws InputError for an unreadable file or a
/// name already taken by another model.
AddModelFileResult add_model_file(GraspDatabase& db, const std::string& path,
                                  const ModelFileOptions& options = {});

}  // namespace prehend::data
