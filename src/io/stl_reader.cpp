// STL, ascii and binary, read by hand rather than through Assimp: Assimp 5.2 accepts facets with
// four vertices (silently dropping one), cannot tell us about missing or wrong normals or a
// name mismatch, and leaks or stops without an error on a two-vertex facet (docs/io.md).
#include "readers.h"
#include "text.h"

#include "prehend/error.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <string_view>

namespace prehend::io::detail {
namespace {

using geometry::Vec3;

constexpr std::size_t kHeaderBytes = 84;  // 80-byte header + uint32 facet count
constexpr std::size_t kFacetBytes = 50;   // normal, 3 vertices (12 floats) + uint16 attribute

// Counts facets whose stored normal is missing (zero) or disagrees with the vertex winding.
struct NormalCheck {
  std::size_t zero = 0;
  std::size_t wrong = 0;

  void add(const Vec3& normal, const Vec3& a, const Vec3& b, const Vec3& c) {
    if (normal == Vec3::Zero()) {
      ++zero;
      return;
    }
    const Vec3 winding = (b - a).cross(c - a);
    const double wn = winding.norm();
    const double nn = normal.norm();
    if (!(wn > 0.0)) return;  // degenerate facet: repair removes it and says so
    // More than 60 degrees off, or a non-finite or non-unit normal of nonsense length.
    if (!(winding.dot(normal) >= 0.5 * wn * nn)) ++wrong;
  }

  void report(std::size_t facets, std::vector<std::string>& warnings) const {
    if (zero > 0)
      warnings.push_back(
          std::to_string(zero) + " of " + std::to_string(facets) +
          " facets have no normal (zero vector); normals come from the vertex order.");
    if (wrong > 0)
      warnings.push_back(std::to_string(wrong) + " of " + std::to_string(facets) +
                         " facets have a normal that disagrees with their vertex order; the vertex "
                         "order is used.");
  }
};

float read_float_le(const char* p) {
  std::uint32_t bits = static_cast<std::uint32_t>(static_cast<unsigned char>(p[0])) |
                       static_cast<std::uint32_t>(static_cast<unsigned char>(p[1])) << 8 |
                       static_cast<std::uint32_t>(static_cast<unsigned char>(p[2])) << 16 |
                       static_cast<std::uint32_t>(static_cast<unsigned char>(p[3])) << 24;
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

Vec3 read_vec3_le(const char* p) {
  return Vec3(read_float_le(p), read_float_le(p + 4), read_float_le(p + 8));
}

std::uint32_t binary_facet_count(std::string_view bytes) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + 80);
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

RawModel read_binary(const std::string& path, std::string_view bytes) {
  const std::uint64_t n = binary_facet_count(bytes);
  RawModel raw;
  raw.kind = ModelKind::Mesh;
  raw.format = "stl";
  raw.mesh.vertices.reserve(3 * n);
  raw.mesh.triangles.reserve(n);
  NormalCheck normals;
  for (std::uint64_t f = 0; f < n; ++f) {
    const char* p = bytes.data() + kHeaderBytes + f * kFacetBytes;
    const Vec3 normal = read_vec3_le(p);
    const Vec3 a = read_vec3_le(p + 12), b = read_vec3_le(p + 24), c = read_vec3_le(p + 36);
    normals.add(normal, a, b, c);
    const auto base = static_cast<std::int32_t>(raw.mesh.vertices.size());
    raw.mesh.vertices.insert(raw.mesh.vertices.end(), {a, b, c});
    raw.mesh.triangles.push_back({base, base + 1, base + 2});
  }
  normals.report(n, raw.warnings);
  return raw;
}

// Ascii STL: `solid [name]` { `facet normal x y z` `outer loop` (`vertex x y z`)x3 `endloop`
// `endfacet` } `endsolid [name]`, possibly several solids in one file. Keywords in any case.
class AsciiParser {
 public:
  AsciiParser(const std::string& path, std::string_view text) : path_(path), lines_(text) {}

  RawModel parse() {
    raw_.kind = ModelKind::Mesh;
    raw_.format = "stl";
    std::string_view line;
    bool any_solid = false;
    while (next_tokens(line)) {
      if (iequals(tokens_[0], "solid")) {
        any_solid = true;
        parse_solid(rest_after_keyword(line));
      } else {
        fail("expected 'solid', found " + quoted(tokens_[0]));
      }
    }
    if (!any_solid) fail("no 'solid' line");
    normals_.report(raw_.mesh.triangles.size(), raw_.warnings);
    return std::move(raw_);
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(path_, "line " + std::to_string(lines_.line_number()) + ": " + problem);
  }
  [[noreturn]] void fail_eof(const std::string& inside) const {
    throw InputError(path_, "ascii STL ends inside " + inside + " (truncated file?)");
  }

  // Next non-blank line split into tokens_; false at the end of the file.
  bool next_tokens(std::string_view& line) {
    while (lines_.next(line)) {
      split_ws(line, tokens_);
      if (!tokens_.empty()) return true;
    }
    return false;
  }

  static std::string_view rest_after_keyword(std::string_view line) {
    line = trim(line);
    std::size_t i = 0;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    return trim(line.substr(i));
  }

  void expect(std::string_view keyword, std::size_t count, const char* inside) {
    std::string_view line;
    if (!next_tokens(line)) fail_eof(inside);
    if (!iequals(tokens_[0], keyword))
      fail("expected '" + std::string(keyword) + "', found " + quoted(tokens_[0]));
    if (tokens_.size() != count)
      fail(quoted(keyword) + " line has " + std::to_string(tokens_.size()) + " words, expected " +
           std::to_string(count));
  }

  Vec3 numbers(std::size_t first) const {
    Vec3 v;
    for (int i = 0; i < 3; ++i) {
      if (!parse_double(tokens_[first + i], v[i]))
        fail("not a number: " + quoted(tokens_[first + i]));
    }
    return v;
  }

  void parse_solid(std::string_view name) {
    const std::string solid_name(name);
    std::string_view line;
    while (true) {
      if (!next_tokens(line)) {
        // Complete facets and no endsolid: usable, but say so.
        raw_.warnings.push_back("The ascii STL ends without 'endsolid'.");
        return;
      }
      if (iequals(tokens_[0], "endsolid")) {
        const std::string_view end_name = rest_after_keyword(line);
        if (!end_name.empty() && end_name != solid_name)
          raw_.warnings.push_back("'endsolid " + std::string(end_name.substr(0, 40)) +
                                  "' does not match 'solid " + solid_name.substr(0, 40) + "'.");
        return;
      }
      if (!iequals(tokens_[0], "facet"))
        fail("expected 'facet' or 'endsolid', found " + quoted(tokens_[0]));
      parse_facet();
    }
  }

  void parse_facet() {
    if (tokens_.size() != 5 || !iequals(tokens_[1], "normal"))
      fail("expected 'facet normal nx ny nz'");
    const Vec3 normal = numbers(2);
    const std::size_t facet_line = lines_.line_number();
    std::string_view line;
    if (!next_tokens(line)) fail_eof("a facet");
    if (!(tokens_.size() == 2 && iequals(tokens_[0], "outer") && iequals(tokens_[1], "loop")))
      fail("expected 'outer loop', found " + quoted(trim(line)));
    Vec3 corners[3];
    std::size_t count = 0;
    while (true) {
      if (!next_tokens(line)) fail_eof("a facet");
      if (iequals(tokens_[0], "endloop")) break;
      if (!iequals(tokens_[0], "vertex"))
        fail("expected 'vertex' or 'endloop', found " + quoted(tokens_[0]));
      if (tokens_.size() != 4) fail("expected 'vertex x y z'");
      const Vec3 v = numbers(1);
      if (count < 3) corners[count] = v;
      ++count;
    }
    if (count != 3)
      throw InputError(path_, "line " + std::to_string(facet_line) + ": facet with " +
                                  std::to_string(count) + " vertices (STL facets have 3)");
    expect("endfacet", 1, "a facet");
    normals_.add(normal, corners[0], corners[1], corners[2]);
    const auto base = static_cast<std::int32_t>(raw_.mesh.vertices.size());
    if (raw_.mesh.vertices.size() > static_cast<std::size_t>(INT32_MAX) - 3)
      fail("too many vertices");
    raw_.mesh.vertices.insert(raw_.mesh.vertices.end(), {corners[0], corners[1], corners[2]});
    raw_.mesh.triangles.push_back({base, base + 1, base + 2});
  }

  const std::string& path_;
  LineReader lines_;
  std::vector<std::string_view> tokens_;
  RawModel raw_;
  NormalCheck normals_;
};

bool starts_with_solid(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() &&
         (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\r' || bytes[i] == '\n'))
    ++i;
  return istarts_with(bytes.substr(i), "solid") &&
         (bytes.size() == i + 5 || std::isspace(static_cast<unsigned char>(bytes[i + 5])));
}

// True when the bytes after the 80-byte header hold something no ascii STL holds (NUL or
// other control bytes): a binary STL whose header merely starts with "solid".
bool looks_binary(std::string_view bytes) {
  const std::size_t n = std::min<std::size_t>(bytes.size(), 1024);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(bytes[i]);
    if (c < 0x09 || (c > 0x0d && c < 0x20) || c == 0x7f) return true;
  }
  return false;
}

bool is_binary_stl(std::string_view bytes) {
  return bytes.size() >= kHeaderBytes &&
         is_binary_stl_size(bytes.size(), binary_facet_count(bytes));
}

}  // namespace

bool is_binary_stl_size(std::uint64_t file_size, std::uint32_t facets) {
  return file_size >= kHeaderBytes &&
         file_size == kHeaderBytes + kFacetBytes * std::uint64_t{facets};
}

RawModel read_stl(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  if (bytes.empty()) throw InputError(path, "empty file");
  // A binary STL is exactly 84 + 50 n bytes; that decides even when the header says "solid".
  if (is_binary_stl(bytes)) return read_binary(path, bytes);
  const bool ascii = starts_with_solid(bytes) && !looks_binary(bytes);
  if (ascii) return AsciiParser(path, bytes).parse();
  if (bytes.size() < kHeaderBytes)
    throw InputError(path, "not an STL file: " + std::to_string(bytes.size()) +
                               " bytes is too short for a binary STL and it does not start "
                               "with 'solid'");
  const std::uint64_t n = binary_facet_count(bytes);
  const std::uint64_t expected = kHeaderBytes + kFacetBytes * n;
  if (expected > 2 * bytes.size() + 1000)
    throw InputError(path, "not an STL file: not ascii, and as binary its facet count " +
                               std::to_string(n) + " needs " + std::to_string(expected) +
                               " bytes, not " + std::to_string(bytes.size()));
  if (bytes.size() < expected)
    throw InputError(path, "truncated binary STL: the header says " + std::to_string(n) +
                               " facets (" + std::to_string(expected) + " bytes), the file has " +
                               std::to_string(bytes.size()) + " bytes");
  throw InputError(path, "binary STL facet count " + std::to_string(n) +
                             " disagrees with the file size (" + std::to_string(bytes.size()) +
                             " bytes, expected " + std::to_string(expected) + ")");
}

}  // namespace prehend::io::detail
