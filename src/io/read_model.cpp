// read_model(): checks the path, picks the reader, then applies units, checks coordinates and
// repairs meshes in one place for every format (docs/io.md).
#include "prehend/io/read_model.h"

#include "readers.h"
#include "text.h"

#include "prehend/error.h"
#include "prehend/geometry/repair.h"
#include "prehend/io/units.h"

#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <new>
#include <string_view>
#include <system_error>

namespace prehend::io {
namespace detail {
namespace {

std::string lower_extension(const std::string& path) {
  const std::filesystem::path p(path);
  std::string ext = p.extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string format_by_extension(const std::string& ext) {
  if (ext == "stl") return "stl";
  if (ext == "obj") return "obj";
  if (ext == "ply") return "ply";
  if (ext == "off") return "off";
  if (ext == "gltf" || ext == "glb") return "gltf";
  if (ext == "step" || ext == "stp" || ext == "p21") return "step";
  if (ext == "iges" || ext == "igs") return "iges";
  if (ext == "brep" || ext == "brp") return "brep";
  if (ext == "pcd") return "pcd";
  if (ext == "xyz" || ext == "pts" || ext == "asc") return "xyz";
  return "";
}

// The first non-blank, non-comment line's words.
std::vector<std::string_view> first_words(std::string_view head, char comment) {
  LineReader lines(head);
  std::string_view line;
  std::vector<std::string_view> t;
  while (lines.next(line)) {
    split_ws(line, t);
    if (!t.empty() && t[0].front() != comment) return t;
  }
  return {};
}

bool is_iges(std::string_view head) {
  // Fixed 80-column records; column 73 holds the section letter, the first record is 'S'.
  LineReader lines(head);
  std::string_view line;
  if (!lines.next(line)) return false;
  return line.size() >= 73 && line.size() <= 82 && line[72] == 'S';
}

// A format the first bytes prove, or "" when they prove none.
std::string format_by_magic(std::string_view head, std::uint64_t size) {
  if (head.rfind("glTF", 0) == 0) return "gltf";
  if (head.rfind("ply\n", 0) == 0 || head.rfind("ply\r\n", 0) == 0) return "ply";
  const std::string_view text = trim(head);
  if (text.rfind("ISO-10303-21;", 0) == 0) return "step";
  if (text.rfind("# .PCD", 0) == 0) return "pcd";
  if (text.rfind("DBRep_DrawableShape", 0) == 0 || text.rfind("CASCADE Topology V", 0) == 0)
    return "brep";
  if (head.size() >= 84) {
    const auto* p = reinterpret_cast<const unsigned char*>(head.data() + 80);
    const std::uint32_t n = p[0] | p[1] << 8 | p[2] << 16 | static_cast<std::uint32_t>(p[3]) << 24;
    if (is_binary_stl_size(size, n)) return "stl";
  }
  const std::vector<std::string_view> words = first_words(head, '#');
  if (!words.empty()) {
    const std::string_view w = words[0];
    if (w == "OFF" || w == "COFF" || w == "NOFF" || w == "CNOFF" || w == "STOFF" || w == "STCOFF")
      return "off";
    if (w == "VERSION" || w == "FIELDS") return "pcd";
  }
  if (is_iges(head)) return "iges";
  if (istarts_with(text, "solid") &&
      (text.size() == 5 || std::isspace(static_cast<unsigned char>(text[5]))))
    return "stl";
  return "";
}

// Weaker evidence, used only when the extension says nothing.
std::string format_by_content(std::string_view head) {
  const std::string_view text = trim(head);
  if (!text.empty() && text.front() == '{' && text.find("\"asset\"") != std::string_view::npos)
    return "gltf";
  // OBJ: a line starting with "v ".
  {
    LineReader lines(head);
    std::string_view line;
    while (lines.next(line))
      if (line.rfind("v ", 0) == 0 || line.rfind("v\t", 0) == 0) return "obj";
  }
  // XYZ: the first data line holds 3 or 6 numbers.
  std::string row;
  LineReader lines(head);
  std::string_view line;
  std::vector<std::string_view> t;
  while (lines.next(line)) {
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    row.assign(line);
    for (char& c : row)
      if (c == ',') c = ' ';
    split_ws(row, t);
    if (t.empty()) continue;
    if (t.size() != 3 && t.size() != 6) return "";
    for (std::string_view w : t) {
      double v;
      if (!parse_double(w, v)) return "";
    }
    return "xyz";
  }
  return "";
}

}  // namespace

std::string detect_format(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open");
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  const std::string by_ext = format_by_extension(lower_extension(path));
  const std::string magic = format_by_magic(head, ec ? head.size() : size);
  if (!magic.empty()) return magic;
  if (!by_ext.empty()) return by_ext;
  const std::string by_content = format_by_content(head);
  if (!by_content.empty()) return by_content;
  throw InputError(path,
                   "unrecognised file format (expected STL, OBJ, PLY, OFF, glTF, STEP, "
                   "IGES, BRep, PCD or XYZ)");
}

}  // namespace detail

namespace {

std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

void check_path(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) throw InputError("", "no model file given");
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) {
    if (ec && ec != std::errc::no_such_file_or_directory)
      throw InputError(path, "cannot access: " + ec.message());
    throw InputError(path, "no such file");
  }
  if (fs::is_directory(status)) throw InputError(path, "is a directory, not a model file");
  if (!fs::is_regular_file(status)) throw InputError(path, "not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path, "cannot access: " + ec.message());
  if (size == 0) throw InputError(path, "empty file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open for reading (permissions?)");
}

detail::RawModel dispatch(const std::string& path, const std::string& format,
                          const ReadOptions& options) {
  if (format == "stl") return detail::read_stl(path);
  if (format == "obj" || format == "gltf") return detail::read_with_assimp(path, format);
  if (format == "off") return detail::read_off(path);
  if (format == "ply") return detail::read_ply(path);
  if (format == "pcd") return detail::read_pcd(path);
  if (format == "xyz") return detail::read_xyz(path);
  if (format == "step" || format == "iges" || format == "brep")
    return detail::read_cad(path, format, options);
  throw InputError(path, "unsupported format '" + format + "'");
}

// Point normals: unit length, or none at all when any is zero or not finite.
void normalise_normals(geometry::PointCloud& cloud, std::vector<std::string>& warnings) {
  if (cloud.normals.empty()) return;
  if (cloud.normals.size() != cloud.points.size()) {
    cloud.normals.clear();
    warnings.push_back("Point normals do not match the points and are ignored.");
    return;
  }
  for (std::size_t i = 0; i < cloud.normals.size(); ++i) {
    const double len = cloud.normals[i].norm();
    if (!std::isfinite(len) || len < 1e-12) {
      cloud.normals.clear();
      warnings.push_back("Point " + std::to_string(i + 1) +
                         " has a zero or non-finite normal; all point normals are ignored.");
      return;
    }
    cloud.normals[i] /= len;
  }
}

}  // namespace

Model read_model(const std::string& path, const ReadOptions& options) {
  check_path(path);
  const std::string format = detail::detect_format(path);
  detail::RawModel raw;
  try {
    raw = dispatch(path, format, options);
  } catch (const std::bad_alloc&) {
    throw InputError(path, "too large to read into memory");
  } catch (const std::length_error&) {
    throw InputError(path, "too large to read into memory");
  }

  Model model;
  model.path = path;
  model.format = raw.format.empty() ? format : raw.format;
  model.kind = raw.kind;
  model.solids = raw.solids;
  model.warnings = std::move(raw.warnings);

  // Units: the file's own unit wins over --unit, which wins over metres.
  double factor = 1.0;
  if (raw.file_unit) {
    model.unit = canonical_unit_name(*raw.file_unit, path);
    model.metres_per_unit = metres_per_unit(*raw.file_unit, path);
    model.unit_from_file = true;
    factor = raw.metres_per_coordinate.value_or(model.metres_per_unit);
    if (options.unit && canonical_unit_name(*options.unit) != model.unit)
      model.warnings.push_back("The file declares its unit (" + model.unit + "); --unit " +
                               *options.unit + " is ignored.");
  } else {
    const std::string unit = options.unit.value_or("m");
    model.unit = canonical_unit_name(unit);
    model.metres_per_unit = metres_per_unit(unit);
    factor = model.metres_per_unit;
  }

  std::vector<geometry::Vec3>& points =
      raw.kind == ModelKind::Mesh ? raw.mesh.vertices : raw.cloud.points;
  const char* what = raw.kind == ModelKind::Mesh ? "vertex" : "point";
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite())
      throw InputError(
          path, std::string("non-finite coordinate at ") + what + " " + std::to_string(i + 1));
    points[i] *= factor;
  }

  if (raw.kind == ModelKind::PointCloud) {
    if (raw.cloud.points.empty()) throw InputError(path, "no points");
    normalise_normals(raw.cloud, model.warnings);
    model.cloud = std::move(raw.cloud);
    return model;
  }

  geometry::TriangleMesh& mesh = raw.mesh;
  if (mesh.triangles.empty()) throw InputError(path, "no triangles");
  const auto nv = static_cast<std::int64_t>(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::int32_t v : mesh.triangles[t])
      if (v < 0 || v >= nv)
        throw InputError(path, "triangle " + std::to_string(t + 1) + " refers to vertex " +
                                   std::to_string(v) + " of " + std::to_string(nv));
  if (options.repair) {
    const geometry::RepairReport report = geometry::repair(mesh);
    if (mesh.triangles.empty())
      throw InputError(path, "no usable triangles (all " + std::to_string(report.input_triangles) +
                                 " are degenerate)");
    // Slivers of our own CAD tessellation are no news to the user; in a mesh file they are.
    const bool tessellated_here =
        raw.format == "step" || raw.format == "iges" || raw.format == "brep";
    if (report.degenerate_removed > 0 && !tessellated_here)
      model.warnings.push_back(
          plural(report.degenerate_removed, "degenerate triangle", "degenerate triangles") +
          " (zero area or a repeated vertex) removed.");
    if (report.duplicate_removed > 0)
      model.warnings.push_back(
          plural(report.duplicate_removed, "duplicate triangle", "duplicate triangles") +
          " removed.");
    if (!report.manifold)
      model.warnings.push_back(
          "The mesh is not manifold: " + plural(report.non_manifold_edges, "edge is", "edges are") +
          " shared by more than two triangles.");
    if (report.inconsistent_edges > 0)
      model.warnings.push_back("The winding cannot be made consistent: " +
                               plural(report.inconsistent_edges, "edge joins", "edges join") +
                               " triangles of opposite orientation (a non-orientable surface).");
    if (report.boundary_edges > 0)
      model.warnings.push_back(
          "The mesh is open (" + plural(report.boundary_edges, "boundary edge", "boundary edges") +
          "): volume and centre of mass are those of the surface, not a solid.");
    model.repair = report;
  }
  model.mesh = std::move(mesh);
  return model;
}

}  // namespace prehend::io
