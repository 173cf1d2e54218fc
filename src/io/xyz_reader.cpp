// XYZ point clouds: one point per line, "x y z" or "x y z nx ny nz", separated by whitespace or
// commas; '#' starts a comment. Assimp does not read XYZ.
#include "readers.h"
#include "text.h"

#include "prehend/error.h"

#include <cmath>
#include <string_view>

namespace prehend::io::detail {

RawModel read_xyz(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  if (bytes.empty()) throw InputError(path, "empty file");
  RawModel raw;
  raw.kind = ModelKind::PointCloud;
  raw.format = "xyz";
  LineReader lines(bytes);
  std::string_view line;
  std::vector<std::string_view> t;
  std::string row;
  std::size_t columns = 0, first_line = 0;
  std::vector<geometry::Vec3> extra;  // columns 4..6
  bool extra_unit = true;
  while (lines.next(line)) {
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    row.assign(line);
    for (char& c : row)
      if (c == ',' || c == ';') c = ' ';
    split_ws(row, t);
    if (t.empty()) continue;
    const std::string at = "line " + std::to_string(lines.line_number()) + ": ";
    if (columns == 0) {
      if (t.size() != 3 && t.size() != 6)
        throw InputError(path, at + std::to_string(t.size()) +
                                   " values; an XYZ line holds 3 (x y z) or 6 (x y z nx ny nz)");
      columns = t.size();
      first_line = lines.line_number();
    } else if (t.size() != columns) {
      throw InputError(path, at + std::to_string(t.size()) + " values where line " +
                                 std::to_string(first_line) + " has " + std::to_string(columns));
    }
    double v[6];
    for (std::size_t k = 0; k < columns; ++k)
      if (!parse_double(t[k], v[k])) throw InputError(path, at + "not a number: " + quoted(t[k]));
    raw.cloud.points.emplace_back(v[0], v[1], v[2]);
    if (columns == 6) {
      const geometry::Vec3 n(v[3], v[4], v[5]);
      if (!(std::abs(n.norm() - 1.0) < 0.1)) extra_unit = false;
      extra.push_back(n);
    }
  }
  if (columns == 6) {
    if (extra_unit)
      raw.cloud.normals = std::move(extra);
    else
      raw.warnings.push_back("Columns 4 to 6 are not unit normals (colours?) and are ignored.");
  }
  return raw;
}

}  // namespace prehend::io::detail
