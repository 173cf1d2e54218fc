// Mesh formats through read_model(): every file is written here, by code independent of the
// readers, from a solid whose volume and centroid are known in closed form (a 2 x 3 x 4 box,
// volume 24) or from geometry::make_torus, compared with mass_properties of the mesh written.
#include "../../src/io/readers.h"
#include "io_test_util.h"

#include "prehend/error.h"
#include "prehend/geometry/mass_properties.h"
#include "prehend/geometry/primitives.h"
#include "prehend/io/read_model.h"
#include "prehend/io/units.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace prehend::io {
namespace {

using geometry::Vec3;
using test::TempDir;

const Vec3 kBoxSize(2.0, 3.0, 4.0);
const Vec3 kBoxCenter(1.0, 2.0, 3.0);
constexpr double kBoxVolume = 24.0;

// The 8 corners of the box, index x + 2y + 4z, and its 6 faces as outward quads (0-based).
std::vector<Vec3> box_corners() {
  std::vector<Vec3> v;
  for (int i = 0; i < 8; ++i)
    v.push_back(
        kBoxCenter +
        0.5 * Vec3((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1).cwiseProduct(kBoxSize));
  return v;
}
const int kBoxQuads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};

geometry::MassProperties mass(const Model& m) {
  EXPECT_TRUE(m.repair.has_value());
  return geometry::mass_properties(m.mesh, m.repair && m.repair->closed);
}

void expect_box(const Model& m, double scale = 1.0) {
  ASSERT_EQ(m.kind, ModelKind::Mesh);
  ASSERT_TRUE(m.repair.has_value());
  EXPECT_TRUE(m.repair->closed);
  EXPECT_EQ(m.mesh.num_triangles(), 12u);
  EXPECT_EQ(m.mesh.num_vertices(), 8u);
  const geometry::MassProperties mp = mass(m);
  EXPECT_NEAR(mp.volume_m3, kBoxVolume * scale * scale * scale, 1e-9 * kBoxVolume);
  EXPECT_LT((mp.centroid_m - kBoxCenter * scale).norm(), 1e-9);
}

TEST(ReadStl, AsciiBoxHasItsVolumeAndCentroid) {
  TempDir dir;
  const std::string path =
      dir.write("box.stl", test::ascii_stl(geometry::make_box(kBoxSize, kBoxCenter)));
  const Model m = read_model(path);
  EXPECT_EQ(m.format, "stl");
  EXPECT_EQ(m.unit, "m");
  EXPECT_TRUE(m.warnings.empty()) << m.warnings.front();
  expect_box(m);
}

TEST(ReadStl, BinaryBoxHasItsVolumeAndCentroid) {
  TempDir dir;
  const std::string path = dir.write(
      "box.stl", test::binary_stl(geometry::make_box(kBoxSize, kBoxCenter), "binary box"));
  const Model m = read_model(path);
  EXPECT_EQ(m.format, "stl");
  EXPECT_TRUE(m.warnings.empty()) << m.warnings.front();
  expect_box(m);
}

TEST(ReadStl, BinaryWhoseHeaderStartsWithSolidIsReadAsBinary) {
  TempDir dir;
  const std::string bytes =
      test::binary_stl(geometry::make_box(kBoxSize, kBoxCenter), "solid box exported by CAD");
  ASSERT_EQ(bytes.rfind("solid", 0), 0u);
  expect_box(read_model(dir.write("box.stl", bytes)));
  // And without an extension, detection must find the same.
  expect_box(read_model(dir.write("box", bytes)));
  EXPECT_EQ(detail::detect_format(dir.file("box")), "stl");
}

TEST(ReadStl, TorusVolumeMatchesTheMeshWritten) {
  const geometry::TriangleMesh torus = geometry::make_torus(0.3, 0.1, 48, 24);
  const geometry::MassProperties expected = geometry::mass_properties(torus, true);
  TempDir dir;
  for (const bool binary : {false, true}) {
    const std::string path =
        dir.write(binary ? "torus_b.stl" : "torus_a.stl",
                  binary ? test::binary_stl(torus, "torus") : test::ascii_stl(torus));
    const Model m = read_model(path);
    ASSERT_TRUE(m.repair && m.repair->closed) << path;
    EXPECT_EQ(m.mesh.num_vertices(), torus.num_vertices());
    const geometry::MassProperties mp = mass(m);
    // Binary STL stores floats: relative error ~1e-7.
    EXPECT_NEAR(mp.volume_m3, expected.volume_m3, 1e-5 * expected.volume_m3) << path;
    EXPECT_LT((mp.centroid_m - expected.centroid_m).norm(), 1e-6) << path;
  }
}

TEST(ReadStl, UnitMmScalesToMetres) {
  TempDir dir;
  const std::string path =
      dir.write("box.stl", test::binary_stl(geometry::make_box(kBoxSize, kBoxCenter), "box"));
  ReadOptions options;
  options.unit = "millimetre";
  const Model m = read_model(path, options);
  EXPECT_EQ(m.unit, "mm");
  EXPECT_DOUBLE_EQ(m.metres_per_unit, 1e-3);
  EXPECT_FALSE(m.unit_from_file);
  expect_box(m, 1e-3);
}

TEST(ReadStl, ZeroNormalsLoadWithAWarning) {
  TempDir dir;
  const geometry::TriangleMesh box = geometry::make_box(kBoxSize, kBoxCenter);
  const Vec3 zero = Vec3::Zero();
  for (const std::string& path :
       {dir.write("a.stl", test::ascii_stl(box, "part", "part", true)),
        dir.write("b.stl", test::binary_stl(box, "zero normals", &zero))}) {
    const Model m = read_model(path);
    expect_box(m);
    ASSERT_EQ(m.warnings.size(), 1u) << path;
    EXPECT_NE(m.warnings[0].find("no normal"), std::string::npos) << m.warnings[0];
  }
}

TEST(ReadStl, WrongNormalsLoadWithAWarning) {
  TempDir dir;
  const Vec3 up(0, 0, 1);  // right for 2 of 12 facets only
  const Model m = read_model(
      dir.write("b.stl", test::binary_stl(geometry::make_box(kBoxSize, kBoxCenter), "x", &up)));
  expect_box(m);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("10 of 12"), std::string::npos) << m.warnings[0];
}

TEST(ReadStl, EndsolidNameMismatchLoadsWithAWarning) {
  TempDir dir;
  const Model m = read_model(dir.write(
      "box.stl", test::ascii_stl(geometry::make_box(kBoxSize, kBoxCenter), "cube", "block")));
  expect_box(m);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("endsolid block"), std::string::npos) << m.warnings[0];
}

TEST(ReadStl, UppercaseKeywordsAndTwoSolidsInOneFile) {
  const geometry::TriangleMesh box = geometry::make_box(kBoxSize, kBoxCenter);
  geometry::TriangleMesh first = box, second = box;
  first.triangles.resize(6);
  second.triangles.erase(second.triangles.begin(), second.triangles.begin() + 6);
  std::string text = test::ascii_stl(first, "a", "a") + test::ascii_stl(second, "b", "b");
  for (char& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  TempDir dir;
  expect_box(read_model(dir.write("box.stl", text)));
}

TEST(ReadStl, OpenMeshLoadsWithAWarning) {
  geometry::TriangleMesh box = geometry::make_box(kBoxSize, kBoxCenter);
  box.triangles.pop_back();
  TempDir dir;
  const Model m = read_model(dir.write("open.stl", test::binary_stl(box, "open")));
  ASSERT_TRUE(m.repair.has_value());
  EXPECT_FALSE(m.repair->closed);
  ASSERT_FALSE(m.warnings.empty());
  EXPECT_NE(m.warnings.back().find("open"), std::string::npos) << m.warnings.back();
}

TEST(ReadStl, DegenerateFacetsAreRemovedWithAWarning) {
  geometry::TriangleMesh box = geometry::make_box(kBoxSize, kBoxCenter);
  box.triangles.push_back({0, 0, 1});
  TempDir dir;
  const Model m = read_model(dir.write("d.stl", test::binary_stl(box, "degenerate")));
  expect_box(m);
  bool found = false;
  for (const std::string& w : m.warnings) found |= w.find("degenerate") != std::string::npos;
  EXPECT_TRUE(found);
}

std::string box_obj() {
  std::string s = "# box\nmtllib missing.mtl\no box\n";
  for (const Vec3& v : box_corners()) s += "v " + test::xyz(v) + "\n";
  s += "vt 0 0\nvn 0 0 1\n";
  for (const auto& q : kBoxQuads) {
    s += "f";
    for (int k : q) s += std::to_string(k + 1).insert(0, 1, ' ') + "/1/1";
    s += "\n";
  }
  return s;
}

TEST(ReadObj, QuadBoxIsTriangulated) {
  TempDir dir;
  const Model m = read_model(dir.write("box.obj", box_obj()));
  EXPECT_EQ(m.format, "obj");
  expect_box(m);
}

TEST(ReadObj, NegativeIndicesAndNoExtension) {
  std::string s;
  for (const Vec3& v : box_corners()) s += "v " + test::xyz(v) + "\n";
  for (const auto& q : kBoxQuads) {
    s += "f";
    for (int k : q) s += std::to_string(k - 8).insert(0, 1, ' ');  // -8 is the first vertex
    s += "\n";
  }
  TempDir dir;
  const std::string path = dir.write("box_obj", s);
  EXPECT_EQ(detail::detect_format(path), "obj");
  expect_box(read_model(path));
}

TEST(ReadObj, OutOfRangeIndexIsAnInputErrorNamingTheLine) {
  TempDir dir;
  for (const char* face :
       {"f 1 2 9", "f 1 2 -9", "f 1 2 0", "f 1/5 2/1 3/1", "f 1//7 2//1 3//1", "f 1 2"}) {
    const std::string path = dir.write(
        "bad.obj", std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n") + face + "\n");
    try {
      read_model(path);
      ADD_FAILURE() << face;
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), path);
      EXPECT_NE(e.problem().find("line 6"), std::string::npos) << face << ": " << e.what();
    }
  }
}

TEST(ReadObj, NonFiniteCoordinateNamesTheVertex) {
  TempDir dir;
  const std::string path = dir.write("nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
  try {
    read_model(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find("non-finite coordinate at vertex 2"), std::string::npos) << e.what();
  }
}

TEST(ReadOff, QuadBoxWithComments) {
  std::string s = "OFF\n# a box\n8 6 12\n";
  for (const Vec3& v : box_corners())
    s += std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  for (const auto& q : kBoxQuads)
    s += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
         " " + std::to_string(q[3]) + " 255 0 0\n";  // a face colour after the indices
  TempDir dir;
  const Model m = read_model(dir.write("box.off", s));
  EXPECT_EQ(m.format, "off");
  expect_box(m);
  EXPECT_EQ(detail::detect_format(dir.write("box.txt", s)), "off");
}

TEST(ReadOff, HeaderThatLiesIsAnInputError) {
  TempDir dir;
  EXPECT_THROW(read_model(dir.write("a.off", "OFF\n30 10 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")),
               InputError);
  EXPECT_THROW(read_model(dir.write("b.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")),
               InputError);
  EXPECT_THROW(read_model(dir.write("c.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n")),
               InputError);
}

enum class PlyEncoding { Ascii, Little, Big };

std::string box_ply(PlyEncoding enc) {
  const char* format = enc == PlyEncoding::Ascii    ? "ascii"
                       : enc == PlyEncoding::Little ? "binary_little_endian"
                                                    : "binary_big_endian";
  std::string s = std::string("ply\nformat ") + format +
                  " 1.0\ncomment a box\nelement vertex 8\nproperty double x\nproperty double y\n"
                  "property double z\nproperty uchar red\nelement face 6\n"
                  "property list uchar int vertex_indices\nproperty float quality\nend_header\n";
  for (const Vec3& v : box_corners()) {
    if (enc == PlyEncoding::Ascii) {
      s += std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) +
           " 200\n";
      continue;
    }
    for (int k = 0; k < 3; ++k)
      enc == PlyEncoding::Little ? test::put_le(s, v[k]) : test::put_be(s, v[k]);
    s.push_back(static_cast<char>(200));
  }
  for (const auto& q : kBoxQuads) {
    if (enc == PlyEncoding::Ascii) {
      s += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
           " " + std::to_string(q[3]) + " 0.5\n";
      continue;
    }
    s.push_back(4);
    for (int k : q)
      enc == PlyEncoding::Little ? test::put_le<std::int32_t>(s, k)
                                 : test::put_be<std::int32_t>(s, k);
    enc == PlyEncoding::Little ? test::put_le(s, 0.5f) : test::put_be(s, 0.5f);
  }
  return s;
}

TEST(ReadPly, QuadBoxInEveryEncoding) {
  TempDir dir;
  for (PlyEncoding enc : {PlyEncoding::Ascii, PlyEncoding::Little, PlyEncoding::Big}) {
    const Model m = read_model(dir.write("box.ply", box_ply(enc)));
    EXPECT_EQ(m.format, "ply");
    expect_box(m);
    EXPECT_TRUE(m.warnings.empty()) << m.warnings.front();
  }
}

TEST(ReadPly, ContentBeatsAWrongExtension) {
  TempDir dir;
  const std::string path = dir.write("really_a_ply.stl", box_ply(PlyEncoding::Little));
  EXPECT_EQ(detail::detect_format(path), "ply");
  expect_box(read_model(path));
}

// A box as glTF 2.0: float positions, ushort indices, one buffer; the mesh hangs under a
// translated parent node and is scaled by 2 itself, so the world box is twice as big, centred
// at 2 c + (10, 0, 0).
std::string box_buffer() {
  std::string bin;
  for (const Vec3& v : box_corners())
    for (int k = 0; k < 3; ++k) test::put_le(bin, static_cast<float>(v[k]));
  for (const auto& q : kBoxQuads)
    for (int k : {q[0], q[1], q[2], q[0], q[2], q[3]})
      test::put_le<std::uint16_t>(bin, static_cast<std::uint16_t>(k));
  return bin;  // 96 + 72 bytes
}

std::string box_gltf_json(const std::string& buffer) {
  const Vec3 lo = kBoxCenter - 0.5 * kBoxSize, hi = kBoxCenter + 0.5 * kBoxSize;
  auto arr = [](const Vec3& v) {
    return "[" + std::to_string(v.x()) + "," + std::to_string(v.y()) + "," + std::to_string(v.z()) +
           "]";
  };
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],)"
         R"("nodes":[{"children":[1],"translation":[10,0,0]},{"mesh":0,"scale":[2,2,2]}],)"
         R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"mode":4}]}],)"
         R"("buffers":[{"byteLength":168)" +
         buffer +
         R"(}],)"
         R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":96,"target":34962},)"
         R"({"buffer":0,"byteOffset":96,"byteLength":72,"target":34963}],)"
         R"("accessors":[{"bufferView":0,"componentType":5126,"count":8,"type":"VEC3","min":)" +
         arr(lo) + R"(,"max":)" + arr(hi) +
         R"(},)"
         R"({"bufferView":1,"componentType":5123,"count":36,"type":"SCALAR"}]})";
}

void expect_transformed_box(const Model& m) {
  EXPECT_EQ(m.format, "gltf");
  ASSERT_TRUE(m.repair && m.repair->closed);
  EXPECT_EQ(m.mesh.num_triangles(), 12u);
  const geometry::MassProperties mp = mass(m);
  EXPECT_NEAR(mp.volume_m3, 8 * kBoxVolume, 1e-4);
  EXPECT_LT((mp.centroid_m - (2 * kBoxCenter + Vec3(10, 0, 0))).norm(), 1e-5);
  EXPECT_EQ(m.unit, "m");
  EXPECT_TRUE(m.unit_from_file);
}

TEST(ReadGltf, EmbeddedBase64BufferAndNodeTransforms) {
  TempDir dir;
  const std::string json = box_gltf_json(R"(,"uri":"data:application/octet-stream;base64,)" +
                                         test::base64(box_buffer()) + "\"");
  expect_transformed_box(read_model(dir.write("box.gltf", json)));
  EXPECT_EQ(detail::detect_format(dir.write("box_gltf", json)), "gltf");
}

TEST(ReadGltf, BinaryGlb) {
  std::string json = box_gltf_json("");
  while (json.size() % 4) json.push_back(' ');
  const std::string bin = box_buffer();  // 168 bytes, a multiple of 4
  std::string glb = "glTF";
  test::put_le<std::uint32_t>(glb, 2);
  test::put_le<std::uint32_t>(glb,
                              static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  test::put_le<std::uint32_t>(glb, static_cast<std::uint32_t>(json.size()));
  glb += "JSON" + json;
  test::put_le<std::uint32_t>(glb, static_cast<std::uint32_t>(bin.size()));
  glb += std::string("BIN\0", 4) + bin;
  TempDir dir;
  expect_transformed_box(read_model(dir.write("box.glb", glb)));
  expect_transformed_box(read_model(dir.write("box.bin", glb)));  // by magic
}

TEST(ReadGltf, MetresByTheSpecSoUnitIsIgnoredWithAWarning) {
  TempDir dir;
  ReadOptions options;
  options.unit = "mm";
  const Model m = read_model(
      dir.write("box.gltf", box_gltf_json(R"(,"uri":"data:application/octet-stream;base64,)" +
                                          test::base64(box_buffer()) + "\"")),
      options);
  expect_transformed_box(m);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("--unit mm is ignored"), std::string::npos) << m.warnings[0];
}

TEST(ReadModel, PathProblemsAreInputErrors) {
  TempDir dir;
  EXPECT_THROW(read_model(dir.file("missing.stl")), InputError);
  EXPECT_THROW(read_model(dir.path().string()), InputError);
  EXPECT_THROW(read_model(dir.write("empty.stl", "")), InputError);
  try {
    read_model(dir.file("missing.stl"));
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), dir.file("missing.stl"));
    EXPECT_EQ(e.problem(), "no such file");
  }
}

TEST(ReadModel, RepairCanBeSwitchedOff) {
  TempDir dir;
  ReadOptions options;
  options.repair = false;
  const Model m = read_model(
      dir.write("box.stl", test::binary_stl(geometry::make_box(kBoxSize, kBoxCenter), "box")),
      options);
  EXPECT_FALSE(m.repair.has_value());
  EXPECT_EQ(m.mesh.num_vertices(), 36u);  // the soup as stored
}

TEST(Units, NamesAndFactors) {
  EXPECT_DOUBLE_EQ(metres_per_unit("mm"), 1e-3);
  EXPECT_DOUBLE_EQ(metres_per_unit("Millimetre"), 1e-3);
  EXPECT_DOUBLE_EQ(metres_per_unit("inch"), 0.0254);
  EXPECT_DOUBLE_EQ(metres_per_unit("ft"), 0.3048);
  EXPECT_DOUBLE_EQ(metres_per_unit("cm"), 0.01);
  EXPECT_DOUBLE_EQ(metres_per_unit("um"), 1e-6);
  EXPECT_EQ(canonical_unit_name("meters"), "m");
  EXPECT_EQ(canonical_unit_name("INCHES"), "in");
  try {
    metres_per_unit("furlong", "--unit");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "--unit");
    EXPECT_NE(e.problem().find("furlong"), std::string::npos);
  }
}

}  // namespace
}  // namespace prehend::io
