// A parts catalogue for `prehend batch`: a directory of model files, or a manifest listing them
// (CSV with a header row, or JSON lines) with per-model unit, up and front. docs/batch.md has
// the formats.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace prehend::batch {

/// One model of the catalogue.
struct CatalogueEntry {
  std::string id;                    // unique, file-name safe: names <id>.json and <id>.png
  std::string path;                  // the model file (manifest paths: relative to the manifest)
  std::optional<std::string> unit;   // unset: the batch's --unit (STEP and IGES carry theirs)
  std::optional<std::string> up;     // unset: the batch's --up
  std::optional<std::string> front;  // unset: the batch's --front
  std::size_t line = 0;              // manifest line (1-based), 0 for a directory entry
};

/// File extensions (lower case, with the dot) a directory catalogue picks up: the formats
/// io::read_model reads.
const std::vector<std::string>& model_extensions();

/// The catalogue at `path`: a directory gives its model files (by extension, not recursive,
/// sorted by name, id = file stem, or the file name when two files share a stem); a file ending in .csv is a CSV manifest (header row naming
/// the columns path, id, unit, up, front in any order; path required; quoted fields may hold
/// commas), any other file is JSON lines (one object per line with "path" and optional "id",
/// "unit", "up", "front"; blank lines and lines starting with # are skipped). Ids default to the
/// file stem; characters outside [A-Za-z0-9._-] become '_'. Throws InputError naming the file
/// and line for an unreadable catalogue, a malformed line, an empty catalogue or a duplicate id.
/// Model files are not opened here: a missing one fails in the batch, not the catalogue.
std::vector<CatalogueEntry> read_catalogue(const std::string& path);

/// `text` with every character outside [A-Za-z0-9._-] replaced by '_' (empty becomes "model").
std::string file_safe_id(const std::string& text);

}  // namespace prehend::batch
