// PLY, ascii and binary (both byte orders), read by hand: Assimp 5.2 turns a vertex-only PLY
// into a point "mesh" but trusts the header's counts (a header claiming 30 vertices over 3 rows
// of data gives 30 vertices), which we must reject (docs/io.md). Faces become a triangle mesh
// (polygons fan-triangulated); vertices alone become a point cloud with optional normals.
#include "readers.h"
#include "text.h"

#include "prehend/error.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string_view>

namespace prehend::io::detail {
namespace {

using geometry::Vec3;

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<Type> type_by_name(std::string_view name) {
  if (name == "char" || name == "int8") return Type::Int8;
  if (name == "uchar" || name == "uint8") return Type::UInt8;
  if (name == "short" || name == "int16") return Type::Int16;
  if (name == "ushort" || name == "uint16") return Type::UInt16;
  if (name == "int" || name == "int32") return Type::Int32;
  if (name == "uint" || name == "uint32") return Type::UInt32;
  if (name == "float" || name == "float32") return Type::Float32;
  if (name == "double" || name == "float64") return Type::Float64;
  return std::nullopt;
}

std::size_t type_size(Type t) {
  switch (t) {
    case Type::Int8:
    case Type::UInt8:
      return 1;
    case Type::Int16:
    case Type::UInt16:
      return 2;
    case Type::Int32:
    case Type::UInt32:
    case Type::Float32:
      return 4;
    case Type::Float64:
      return 8;
  }
  return 0;
}

bool is_integer(Type t) {
  return t != Type::Float32 && t != Type::Float64;
}

struct Property {
  std::string name;
  bool is_list = false;
  Type count_type = Type::UInt8;  // lists only
  Type value_type = Type::Float32;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;

  std::optional<std::size_t> scalar(std::string_view prop) const {
    for (std::size_t i = 0; i < properties.size(); ++i)
      if (properties[i].name == prop && !properties[i].is_list) return i;
    return std::nullopt;
  }
  std::optional<std::size_t> list(std::string_view prop) const {
    for (std::size_t i = 0; i < properties.size(); ++i)
      if (properties[i].name == prop && properties[i].is_list) return i;
    return std::nullopt;
  }
  std::size_t min_binary_size() const {
    std::size_t n = 0;
    for (const Property& p : properties) n += type_size(p.is_list ? p.count_type : p.value_type);
    return n;
  }
};

enum class Encoding { Ascii, BinaryLittle, BinaryBig };

struct Header {
  Encoding encoding = Encoding::Ascii;
  std::vector<Element> elements;
  std::size_t data_offset = 0;
  std::size_t data_line = 0;  // lines before the data (ascii)
};

[[noreturn]] void header_fail(const std::string& path, std::size_t line,
                              const std::string& problem) {
  throw InputError(path, "PLY header line " + std::to_string(line) + ": " + problem);
}

Header parse_header(const std::string& path, std::string_view bytes) {
  LineReader lines(bytes);
  std::string_view line;
  if (!lines.next(line) || trim(line) != "ply")
    throw InputError(path, "not a PLY file (no 'ply' line)");
  Header header;
  bool have_format = false;
  std::vector<std::string_view> t;
  while (true) {
    if (!lines.next(line)) throw InputError(path, "PLY header has no 'end_header' line");
    split_ws(line, t);
    if (t.empty()) continue;
    if (t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "end_header") break;
    if (t[0] == "format") {
      if (t.size() != 3)
        header_fail(path, lines.line_number(),
                    "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      if (t[1] == "ascii")
        header.encoding = Encoding::Ascii;
      else if (t[1] == "binary_little_endian")
        header.encoding = Encoding::BinaryLittle;
      else if (t[1] == "binary_big_endian")
        header.encoding = Encoding::BinaryBig;
      else
        header_fail(path, lines.line_number(), "unknown format " + quoted(t[1]));
      have_format = true;
    } else if (t[0] == "element") {
      Element e;
      if (t.size() != 3 || !parse_uint(t[2], e.count))
        header_fail(path, lines.line_number(), "expected 'element NAME COUNT'");
      e.name = std::string(t[1]);
      header.elements.push_back(std::move(e));
    } else if (t[0] == "property") {
      if (header.elements.empty())
        header_fail(path, lines.line_number(), "'property' before any 'element'");
      Property p;
      if (t.size() == 5 && t[1] == "list") {
        const auto ct = type_by_name(t[2]), vt = type_by_name(t[3]);
        if (!ct || !vt) header_fail(path, lines.line_number(), "unknown property type");
        if (!is_integer(*ct))
          header_fail(path, lines.line_number(), "a list's count type must be an integer type");
        p.is_list = true;
        p.count_type = *ct;
        p.value_type = *vt;
        p.name = std::string(t[4]);
      } else if (t.size() == 3) {
        const auto vt = type_by_name(t[1]);
        if (!vt) header_fail(path, lines.line_number(), "unknown property type " + quoted(t[1]));
        p.value_type = *vt;
        p.name = std::string(t[2]);
      } else {
        header_fail(path, lines.line_number(),
                    "expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
      }
      header.elements.back().properties.push_back(std::move(p));
    } else {
      header_fail(path, lines.line_number(), "unknown keyword " + quoted(t[0]));
    }
  }
  if (!have_format) throw InputError(path, "PLY header has no 'format' line");
  for (const Element& e : header.elements)
    if (e.count > 0 && e.properties.empty())
      throw InputError(path, "PLY element '" + e.name.substr(0, 24) + "' has no properties");
  header.data_offset = lines.offset();
  header.data_line = lines.line_number();
  return header;
}

// Reads one element instance's property values, from binary bytes or one ascii line.
class DataReader {
 public:
  DataReader(const std::string& path, const Header& header, std::string_view bytes)
      : path_(path),
        encoding_(header.encoding),
        data_(bytes.substr(header.data_offset)),
        lines_(data_) {}

  // Starts element instance `index` of `element`; ascii: reads its line.
  void begin(const Element& element, std::uint64_t index) {
    element_ = &element;
    index_ = index;
    if (encoding_ != Encoding::Ascii) return;
    std::string_view line;
    do {
      if (!lines_.next(line)) ran_out();
      split_ws(line, tokens_);
    } while (tokens_.empty());
    token_ = 0;
  }

  // Ascii: the line must hold exactly the values the properties call for.
  void end() {
    if (encoding_ == Encoding::Ascii && token_ != tokens_.size()) mismatch();
  }

  double value(Type type) {
    if (encoding_ == Encoding::Ascii) {
      if (token_ >= tokens_.size()) mismatch();
      double v;
      if (!parse_double(tokens_[token_], v))
        throw InputError(path_, where() + ": not a number: " + quoted(tokens_[token_]));
      ++token_;
      return v;
    }
    const std::size_t n = type_size(type);
    if (data_.size() - pos_ < n) ran_out();
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    if (encoding_ == Encoding::BinaryBig)
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    switch (type) {
      case Type::Int8:
        return static_cast<double>(static_cast<std::int8_t>(b[0]));
      case Type::UInt8:
        return b[0];
      case Type::Int16: {
        std::int16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case Type::UInt16: {
        std::uint16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case Type::Int32: {
        std::int32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::UInt32: {
        std::uint32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::Float32: {
        float v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::Float64: {
        double v;
        std::memcpy(&v, b, 8);
        return v;
      }
    }
    return 0.0;
  }

  // A list's length: a non-negative integer.
  std::uint64_t count(Type type) {
    const double c = value(type);
    if (!(c >= 0.0) || c != std::floor(c) || c > 1e6)
      throw InputError(path_, where() + ": bad list length " + std::to_string(c));
    return static_cast<std::uint64_t>(c);
  }

  // A face's vertex index: a whole number a vertex count can hold (ascii data may hold any
  // number, and one past the int64 range must not reach the cast); add_face checks it
  // against the vertex count.
  std::int64_t index(Type type) {
    const double v = value(type);
    if (!(std::fabs(v) <= static_cast<double>(std::numeric_limits<std::int32_t>::max())) ||
        v != std::floor(v))
      throw InputError(path_, where() + ": bad vertex index " + std::to_string(v));
    return static_cast<std::int64_t>(v);
  }

  std::size_t remaining_bytes() const {
    return data_.size() - (encoding_ == Encoding::Ascii ? lines_.offset() : pos_);
  }

  // Non-blank bytes left after the last element (ignored, with a warning).
  bool trailing_data() {
    if (encoding_ != Encoding::Ascii) return pos_ < data_.size();
    std::string_view line;
    while (lines_.next(line))
      if (!trim(line).empty()) return true;
    return false;
  }

  std::string where() const {
    std::string w = "element '" + element_->name.substr(0, 24) + "' " + std::to_string(index_);
    if (encoding_ == Encoding::Ascii)
      w = "line " + std::to_string(lines_.line_number() + line_base_) + ", " + w;
    return w;
  }
  void set_line_base(std::size_t base) { line_base_ = base; }

 private:
  [[noreturn]] void ran_out() const {
    throw InputError(path_, "PLY data ends at element '" + element_->name.substr(0, 24) + "' " +
                                std::to_string(index_) + " but the header says " +
                                std::to_string(element_->count));
  }
  [[noreturn]] void mismatch() const {
    throw InputError(path_, where() + ": the line has " + std::to_string(tokens_.size()) +
                                " values, which does not match the header's properties");
  }

  const std::string& path_;
  Encoding encoding_;
  std::string_view data_;
  std::size_t pos_ = 0;
  LineReader lines_;
  std::size_t line_base_ = 0;
  std::vector<std::string_view> tokens_;
  std::size_t token_ = 0;
  const Element* element_ = nullptr;
  std::uint64_t index_ = 0;
};

// The elements read_ply keeps: the vertices' x, y, z (and normal), the faces' index list.
struct PlyParts {
  const Element* vertex = nullptr;
  const Element* face = nullptr;
  std::size_t x = 0, y = 0, z = 0;
  std::optional<std::size_t> nx, ny, nz;  // all three or none
  std::optional<std::size_t> face_indices;  // when there are faces
};

PlyParts find_ply_parts(const std::string& path, const Header& header) {
  PlyParts parts;
  for (const Element& e : header.elements) {
    if (e.name == "vertex" && !parts.vertex) parts.vertex = &e;
    if (e.name == "face" && !parts.face) parts.face = &e;
  }
  const Element* vertex = parts.vertex;
  const Element* face = parts.face;
  if (!vertex) throw InputError(path, "PLY file has no 'vertex' element");
  const auto ix = vertex->scalar("x"), iy = vertex->scalar("y"), iz = vertex->scalar("z");
  if (!ix || !iy || !iz) throw InputError(path, "PLY 'vertex' element lacks x, y or z");
  parts.x = *ix;
  parts.y = *iy;
  parts.z = *iz;
  const auto inx = vertex->scalar("nx"), iny = vertex->scalar("ny"), inz = vertex->scalar("nz");
  if (inx && iny && inz) {
    parts.nx = inx;
    parts.ny = iny;
    parts.nz = inz;
  }
  if (vertex->count > static_cast<std::uint64_t>(std::numeric_limits<std::int32_t>::max()))
    throw InputError(path, "too many vertices (" + std::to_string(vertex->count) + ")");
  if (face && face->count > 0) {
    std::optional<std::size_t> iface = face->list("vertex_indices");
    if (!iface) iface = face->list("vertex_index");
    if (!iface) throw InputError(path, "PLY 'face' element has no 'vertex_indices' list");
    if (!is_integer(face->properties[*iface].value_type))
      throw InputError(path, "PLY face indices must have an integer type");
    parts.face_indices = iface;
  }
  return parts;
}

// Before reserving memory for a count the header claims, check the data can hold it.
void check_ply_counts(const std::string& path, const Header& header, const DataReader& data) {
  for (const Element& e : header.elements) {
    const std::size_t min_size = header.encoding == Encoding::Ascii ? 2 : e.min_binary_size();
    if (min_size > 0 && e.count > data.remaining_bytes() / min_size)
      throw InputError(path, "PLY header says " + std::to_string(e.count) + " '" +
                                 e.name.substr(0, 24) +
                                 "' elements but the file is too short "
                                 "for them");
  }
}

// Face `i`'s polygon, checked against the `nv` vertices, fan-triangulated into `triangles`.
void add_face(const std::string& path, std::uint64_t i, const std::vector<std::int64_t>& polygon,
              std::int64_t nv, std::vector<geometry::Triangle>& triangles) {
  if (polygon.size() < 3)
    throw InputError(path, "PLY face " + std::to_string(i) + " has " +
                               std::to_string(polygon.size()) + " vertices (at least 3 needed)");
  for (std::int64_t index : polygon)
    if (index < 0 || index >= nv)
      throw InputError(path, "PLY face " + std::to_string(i) + " refers to vertex " +
                                 std::to_string(index) + " but there are " + std::to_string(nv) +
                                 " vertices");
  for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
    triangles.push_back({static_cast<std::int32_t>(polygon[0]),
                         static_cast<std::int32_t>(polygon[k]),
                         static_cast<std::int32_t>(polygon[k + 1])});
}

// What the elements hold: vertex positions and normals, the triangles of the faces.
struct PlyData {
  std::vector<Vec3> points, normals;
  std::vector<geometry::Triangle> triangles;
};

// Reads instance `i` of `e`: its scalar values into `values`, the list property `keep_list`
// (the face indices) into `polygon`; other lists are read past.
void read_instance(DataReader& data, const Element& e, std::uint64_t i,
                   std::optional<std::size_t> keep_list, std::vector<double>& values,
                   std::vector<std::int64_t>& polygon) {
  data.begin(e, i);
  for (std::size_t p = 0; p < e.properties.size(); ++p) {
    const Property& prop = e.properties[p];
    if (!prop.is_list) {
      values[p] = data.value(prop.value_type);
      continue;
    }
    const std::uint64_t n = data.count(prop.count_type);
    const bool keep = keep_list && p == *keep_list;
    if (keep) polygon.clear();
    for (std::uint64_t k = 0; k < n; ++k) {
      if (keep)
        polygon.push_back(data.index(prop.value_type));
      else
        (void)data.value(prop.value_type);
    }
  }
  data.end();
}

PlyData read_ply_elements(const std::string& path, const Header& header, const PlyParts& parts,
                          DataReader& data) {
  PlyData out;
  std::vector<double> values;
  std::vector<std::int64_t> polygon;
  const auto nv = static_cast<std::int64_t>(parts.vertex->count);
  const bool has_normals = parts.nx.has_value();
  for (const Element& e : header.elements) {
    const bool is_vertex = &e == parts.vertex;
    const bool is_face = &e == parts.face && parts.face_indices.has_value();
    if (is_vertex) {
      out.points.reserve(e.count);
      if (has_normals) out.normals.reserve(e.count);
    }
    values.resize(e.properties.size());
    for (std::uint64_t i = 0; i < e.count; ++i) {
      read_instance(data, e, i, is_face ? parts.face_indices : std::nullopt, values, polygon);
      if (is_vertex) {
        out.points.emplace_back(values[parts.x], values[parts.y], values[parts.z]);
        if (has_normals) out.normals.emplace_back(values[*parts.nx], values[*parts.ny], values[*parts.nz]);
      } else if (is_face) {
        add_face(path, i, polygon, nv, out.triangles);
      }
    }
  }
  return out;
}

}  // namespace

RawModel read_ply(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  if (bytes.empty()) throw InputError(path, "empty file");
  const Header header = parse_header(path, bytes);
  const PlyParts parts = find_ply_parts(path, header);

  DataReader data(path, header, bytes);
  data.set_line_base(header.data_line);
  check_ply_counts(path, header, data);
  PlyData elements = read_ply_elements(path, header, parts, data);

  RawModel raw;
  raw.format = "ply";
  if (data.trailing_data()) raw.warnings.push_back("Data after the last PLY element is ignored.");
  if (parts.face_indices) {
    raw.kind = ModelKind::Mesh;
    raw.mesh.vertices = std::move(elements.points);
    raw.mesh.triangles = std::move(elements.triangles);
  } else {
    raw.kind = ModelKind::PointCloud;
    raw.cloud.points = std::move(elements.points);
    raw.cloud.normals = std::move(elements.normals);
  }
  return raw;
}

}  // namespace prehend::io::detail
