// Bad bytes never crash a reader: valid files of every format, cut at many lengths and with
// seeded random bytes overwritten, must each either load or throw InputError (nothing else).
// Run under the sanitizer build this also checks that no reader reads past its buffer.
#include "io_test_util.h"

#include "prehend/error.h"
#include "prehend/geometry/primitives.h"
#include "prehend/io/read_model.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

namespace prehend::io {
namespace {

using geometry::Vec3;

// Reads `bytes` as file `name`; fails the test on anything but success or InputError.
void expect_load_or_input_error(const test::TempDir& dir, const std::string& name,
                                const std::string& bytes, const std::string& what) {
  const std::string path = dir.write(name, bytes);
  try {
    const Model m = read_model(path);
    if (m.kind == ModelKind::Mesh) {
      for (const geometry::Triangle& t : m.mesh.triangles)
        for (int v : t) ASSERT_LT(static_cast<std::size_t>(v), m.mesh.num_vertices()) << what;
    }
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path) << what;
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << what << ": " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": not an InputError: " << e.what();
  }
}

void torture(const std::string& name, const std::string& bytes, int cuts, int mutations,
             std::uint32_t seed) {
  test::TempDir dir;
  std::mt19937 rng(seed);
  const std::size_t step = std::max<std::size_t>(1, bytes.size() / static_cast<std::size_t>(cuts));
  for (std::size_t n = 0; n < bytes.size(); n += step)
    expect_load_or_input_error(dir, name, bytes.substr(0, n),
                               name + " cut at " + std::to_string(n));
  for (int i = 0; i < mutations; ++i) {
    std::string b = bytes;
    const int flips = 1 + static_cast<int>(rng() % 8);
    for (int k = 0; k < flips; ++k) b[rng() % b.size()] = static_cast<char>(rng() & 0xff);
    expect_load_or_input_error(dir, name, b, name + " mutation " + std::to_string(i));
  }
}

geometry::TriangleMesh small_mesh() {
  return geometry::make_uv_sphere(1.0, 6, 4);
}

TEST(MalformedBytes, BinaryAndAsciiStl) {
  torture("m.stl", test::binary_stl(small_mesh(), "solid sphere"), 300, 300, 1);
  torture("m.stl", test::ascii_stl(small_mesh()), 300, 300, 2);
}

TEST(MalformedBytes, Ply) {
  const geometry::TriangleMesh mesh = small_mesh();
  std::string ascii = "ply\nformat ascii 1.0\nelement vertex " +
                      std::to_string(mesh.num_vertices()) +
                      "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                      std::to_string(mesh.num_triangles()) +
                      "\nproperty list uchar int vertex_indices\nend_header\n";
  std::string binary = ascii;
  binary.replace(binary.find("ascii"), 5, "binary_little_endian");
  for (const Vec3& v : mesh.vertices) {
    ascii += test::xyz(v) + "\n";
    for (int k = 0; k < 3; ++k) test::put_le(binary, static_cast<float>(v[k]));
  }
  for (const geometry::Triangle& t : mesh.triangles) {
    ascii += "3";
    binary.push_back(3);
    for (int v : t) {
      ascii += std::to_string(v).insert(0, 1, ' ');
      test::put_le<std::int32_t>(binary, v);
    }
    ascii += "\n";
  }
  torture("m.ply", ascii, 300, 300, 3);
  torture("m.ply", binary, 300, 300, 4);
}

TEST(MalformedBytes, PcdAndXyz) {
  const geometry::TriangleMesh mesh = small_mesh();
  const std::string head =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z normal_x normal_y normal_z\n"
      "SIZE 4 4 4 4 4 4\nTYPE F F F F F F\nCOUNT 1 1 1 1 1 1\nWIDTH " +
      std::to_string(mesh.num_vertices()) + "\nHEIGHT 1\nPOINTS " +
      std::to_string(mesh.num_vertices()) + "\nDATA ";
  std::string ascii = head + "ascii\n", binary = head + "binary\n", xyz;
  for (const Vec3& v : mesh.vertices) {
    ascii += test::xyz(v) + " " + test::xyz(v.normalized()) + "\n";
    xyz += test::xyz(v, ",") + "," + test::xyz(v.normalized(), ",") + "\n";
    for (int k = 0; k < 6; ++k)
      test::put_le(binary, static_cast<float>(k < 3 ? v[k] : v.normalized()[k - 3]));
  }
  torture("c.pcd", ascii, 300, 300, 5);
  torture("c.pcd", binary, 300, 300, 6);
  torture("c.xyz", xyz, 300, 300, 7);
}

TEST(MalformedBytes, OffAndObj) {
  const geometry::TriangleMesh mesh = small_mesh();
  std::string off = "OFF\n" + std::to_string(mesh.num_vertices()) + " " +
                    std::to_string(mesh.num_triangles()) + " 0\n";
  std::string obj = "# sphere\n";
  for (const Vec3& v : mesh.vertices) {
    off += test::xyz(v) + "\n";
    obj += "v " + test::xyz(v) + "\n";
  }
  for (const geometry::Triangle& t : mesh.triangles) {
    off += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) +
           "\n";
    obj += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
           std::to_string(t[2] + 1) + "\n";
  }
  torture("m.off", off, 300, 300, 8);
  torture("m.obj", obj, 60, 60, 9);  // through Assimp: slower per file
}

}  // namespace
}  // namespace prehend::io
