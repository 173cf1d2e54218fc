// Helpers shared by the io tests: a temporary folder and writers for the bytes of test files,
// written here independently of the readers under test.
#pragma once

#include "prehend/geometry/mesh.h"
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace prehend::io::test {

/// A fresh folder for one test (support/test_support.h), with a writer for raw bytes.
class TempDir : public prehend::test::TempDir {
 public:
  TempDir() : prehend::test::TempDir("prehend_io_") {}

  std::string file(const std::string& name) const { return prehend::test::TempDir::path(name); }
  /// Writes `bytes` to `name` in the folder and returns its path.
  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string p = file(name);
    std::ofstream out(p, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return p;
  }
  const std::filesystem::path& path() const { return dir(); }
};

/// Appends the little-endian bytes of `value`.
template <typename T>
void put_le(std::string& out, T value) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  out.append(b, sizeof(T));
}
/// Appends the big-endian bytes of `value`.
template <typename T>
void put_be(std::string& out, T value) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  for (std::size_t i = sizeof(T); i-- > 0;) out.push_back(b[i]);
}

/// Binary STL bytes: `header` (padded to 80 bytes), facet count, facets with the winding's
/// normal, or `normal` for all when given.
inline std::string binary_stl(const geometry::TriangleMesh& mesh, const std::string& header,
                              const geometry::Vec3* normal = nullptr) {
  std::string out = header.substr(0, 80);
  out.resize(80, ' ');
  put_le<std::uint32_t>(out, static_cast<std::uint32_t>(mesh.num_triangles()));
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const geometry::Vec3 n = normal ? *normal : geometry::triangle_normal(mesh, t);
    for (int k = 0; k < 3; ++k) put_le<float>(out, static_cast<float>(n[k]));
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k)
        put_le<float>(out, static_cast<float>(mesh.vertices[mesh.triangles[t][c]][k]));
    put_le<std::uint16_t>(out, 0);
  }
  return out;
}

/// Ascii STL text; `end_name` is written after endsolid.
inline std::string ascii_stl(const geometry::TriangleMesh& mesh, const std::string& name = "part",
                             const std::string& end_name = "part", bool zero_normals = false) {
  std::string out = "solid " + name + "\n";
  char buf[256];
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const geometry::Vec3 n =
        zero_normals ? geometry::Vec3::Zero() : geometry::triangle_normal(mesh, t);
    std::snprintf(buf, sizeof buf, "  facet normal %.9g %.9g %.9g\n    outer loop\n", n.x(), n.y(),
                  n.z());
    out += buf;
    for (int c = 0; c < 3; ++c) {
      const geometry::Vec3& v = mesh.vertices[mesh.triangles[t][c]];
      std::snprintf(buf, sizeof buf, "      vertex %.17g %.17g %.17g\n", v.x(), v.y(), v.z());
      out += buf;
    }
    out += "    endloop\n  endfacet\n";
  }
  out += "endsolid " + end_name + "\n";
  return out;
}

/// "x y z" with full precision.
inline std::string xyz(const geometry::Vec3& v, const char* sep = " ") {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.17g%s%.17g%s%.17g", v.x(), sep, v.y(), sep, v.z());
  return buf;
}

/// Standard base64 (RFC 4648) with padding.
inline std::string base64(const std::string& bytes) {
  static const char* const kAlphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = static_cast<std::uint8_t>(bytes[i]) << 16 |
                            static_cast<std::uint8_t>(bytes[i + 1]) << 8 |
                            static_cast<std::uint8_t>(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out.push_back(kAlphabet[(v >> s) & 63]);
  }
  if (i + 1 == bytes.size()) {
    const std::uint32_t v = static_cast<std::uint8_t>(bytes[i]) << 16;
    out += {kAlphabet[(v >> 18) & 63], kAlphabet[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const std::uint32_t v =
        static_cast<std::uint8_t>(bytes[i]) << 16 | static_cast<std::uint8_t>(bytes[i + 1]) << 8;
    out += {kAlphabet[(v >> 18) & 63], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63], '='};
  }
  return out;
}

}  // namespace prehend::io::test
