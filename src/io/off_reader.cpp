// OFF (Object File Format), read by hand: Assimp 5.2 clamps out-of-range vertex indices to the
// last vertex without an error and aborts the whole process (an ai_assert) when the header's
// face count is larger than the faces in the file (docs/io.md).
// Accepted: OFF, COFF, NOFF, CNOFF, STOFF... (extra per-vertex values are ignored), counts on
// the keyword line or the next one, '#' comments, polygons (fan-triangulated), face colours.
#include "readers.h"
#include "text.h"

#include "prehend/error.h"

#include <cstdint>
#include <limits>
#include <string_view>

namespace prehend::io::detail {

RawModel read_off(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  if (bytes.empty()) throw InputError(path, "empty file");
  LineReader lines(bytes);
  std::string_view line;
  std::vector<std::string_view> t;
  auto at = [&] { return "line " + std::to_string(lines.line_number()) + ": "; };
  // Next non-blank line without comments, split into t; false at the end.
  auto next = [&] {
    while (lines.next(line)) {
      if (const std::size_t hash = line.find('#'); hash != std::string_view::npos)
        line = line.substr(0, hash);
      split_ws(line, t);
      if (!t.empty()) return true;
    }
    return false;
  };
  if (!next()) throw InputError(path, "no OFF header");
  const std::string_view key = t[0];
  if (key.size() < 3 || key.substr(key.size() - 3) != "OFF")
    throw InputError(path, "not an OFF file (first word " + quoted(key) + ")");
  if (key.find('4') != std::string_view::npos || key.find('n') != std::string_view::npos)
    throw InputError(path, quoted(key) + " (not 3-dimensional) OFF is not supported");
  std::vector<std::string_view> counts(t.begin() + 1, t.end());
  if (!counts.empty() && counts[0] == "BINARY")
    throw InputError(path, "binary OFF is not supported");
  if (counts.empty()) {
    if (!next()) throw InputError(path, "OFF file ends before its counts line");
    counts = t;
  }
  std::uint64_t nv = 0, nf = 0;
  if (counts.size() < 2 || !parse_uint(counts[0], nv) || !parse_uint(counts[1], nf))
    throw InputError(path, at() + "expected 'VERTICES FACES [EDGES]'");
  if (nv > static_cast<std::uint64_t>(std::numeric_limits<std::int32_t>::max()) ||
      nv + nf > bytes.size() / 2)
    throw InputError(path, "OFF header says " + std::to_string(nv) + " vertices and " +
                               std::to_string(nf) + " faces, more than the file can hold");

  RawModel raw;
  raw.kind = ModelKind::Mesh;
  raw.format = "off";
  raw.mesh.vertices.reserve(nv);
  for (std::uint64_t i = 0; i < nv; ++i) {
    if (!next())
      throw InputError(path, "OFF header says " + std::to_string(nv) +
                                 " vertices but the file ends after " + std::to_string(i));
    geometry::Vec3 p;
    if (t.size() < 3) throw InputError(path, at() + "expected 'x y z'");
    for (int k = 0; k < 3; ++k)
      if (!parse_double(t[k], p[k])) throw InputError(path, at() + "not a number: " + quoted(t[k]));
    raw.mesh.vertices.push_back(p);
  }
  raw.mesh.triangles.reserve(nf);
  std::vector<std::int32_t> polygon;
  for (std::uint64_t f = 0; f < nf; ++f) {
    if (!next())
      throw InputError(path, "OFF header says " + std::to_string(nf) +
                                 " faces but the file ends after " + std::to_string(f));
    std::uint64_t n = 0;
    if (!parse_uint(t[0], n)) throw InputError(path, at() + "bad face size " + quoted(t[0]));
    if (n < 3) throw InputError(path, at() + "face with " + std::to_string(n) + " vertices");
    if (t.size() < n + 1)
      throw InputError(path, at() + "face of " + std::to_string(n) + " vertices lists " +
                                 std::to_string(t.size() - 1));
    polygon.clear();
    for (std::uint64_t k = 1; k <= n; ++k) {
      std::int64_t index = 0;
      if (!parse_int(t[k], index))
        throw InputError(path, at() + "bad vertex index " + quoted(t[k]));
      if (index < 0 || static_cast<std::uint64_t>(index) >= nv)
        throw InputError(path, at() + "vertex index " + std::to_string(index) +
                                   " out of range (the file has " + std::to_string(nv) +
                                   " vertices)");
      polygon.push_back(static_cast<std::int32_t>(index));
    }
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
      raw.mesh.triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
  }
  return raw;
}

}  // namespace prehend::io::detail
