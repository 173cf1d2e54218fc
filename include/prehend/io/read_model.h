// One entry point for every model file: chooses the reader by content and extension.
#pragma once

#include "prehend/io/model.h"

#include <optional>
#include <string>

namespace prehend::io {

struct ReadOptions {
  std::optional<std::string> unit;     // the unit of files that carry none (STL, OBJ, OFF, PLY, BRep, ...); default "m"
  double deflection_rel = 1e-3;        // CAD tessellation: chordal deflection x bounding-box diagonal
  double angular_deflection_rad = 0.35;  // CAD tessellation: angle between neighbouring facets
  bool repair = true;                  // weld and orient meshes (geometry::repair)
};

/// Reads `path`. Meshes: STL (ascii, binary), OBJ, PLY, OFF, glTF/GLB through Assimp.
/// CAD: STEP, IGES, BRep through Open CASCADE. Point clouds: PLY without faces, PCD (ascii,
/// binary), XYZ. Coordinates come back in metres.
/// Throws InputError("path", "problem") for anything unreadable; never crashes on bad bytes.
Model read_model(const std::string& path, const ReadOptions& options = {});

}  // namespace prehend::io
