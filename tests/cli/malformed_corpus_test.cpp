// A corpus of malformed model files, written here into a temporary folder, each run through
// `prehend info FILE` as a subprocess: unusable files must exit 2 with exactly one line on
// stderr naming the file; odd but usable ones exit 0 and list warnings in `info --json`.
// Nothing here depends on timing; the 60 s `timeout` only stops a hung reader.
#include "prehend/geometry/mesh.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "support/test_support.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using RunResult = prehend::test::CommandResult;
using prehend::test::slurp;

class MalformedCorpus : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string templ = (fs::temp_directory_path() / "prehend-corpus-XXXXXX").string();
    ASSERT_NE(mkdtemp(templ.data()), nullptr);
    dir_ = new fs::path(templ);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*dir_, ec);
    delete dir_;
  }

  static std::string path(const std::string& name) { return (*dir_ / name).string(); }
  static std::string write(const std::string& name, const std::string& bytes) {
    std::ofstream out(path(name), std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return path(name);
  }

  // Runs `timeout 60 prehend ARGS...`, stdout and stderr captured.
  static RunResult prehend(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {PREHEND_BIN};
    argv.insert(argv.end(), args.begin(), args.end());
    return prehend::test::run_command(argv, *dir_);
  }

  // Exit 2, one line on stderr, which names the file.
  static void expect_rejected(const std::string& file) {
    SCOPED_TRACE(file);
    const RunResult run = prehend({"info", file});
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_FALSE(run.err.empty() || run.err.back() != '\n') << run.err;
    EXPECT_NE(run.err.find(file), std::string::npos) << run.err;
    EXPECT_EQ(run.err.rfind("prehend: ", 0), 0u) << run.err;
  }

  // Exit 0, nothing on stderr, and a non-empty "warnings" array in `info --json`.
  static void expect_warned(const std::string& file) {
    SCOPED_TRACE(file);
    const RunResult run = prehend({"info", file, "--json"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_EQ(run.err, "");
    const nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << run.out;
    ASSERT_TRUE(j.contains("warnings")) << run.out;
    ASSERT_TRUE(j["warnings"].is_array());
    EXPECT_FALSE(j["warnings"].empty()) << run.out;
  }

  static fs::path* dir_;
};

fs::path* MalformedCorpus::dir_ = nullptr;

// ---- writers of the corpus' bytes -------------------------------------------------------------

using prehend::geometry::Vec3;

// A unit tetrahedron, outward.
const Vec3 kTet[4] = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
const int kTetFaces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

template <typename T>
void put(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s.append(b, sizeof(T));
}

std::string binary_stl(std::uint32_t stated_count, int facets, const std::string& header = "binary",
                       const Vec3& normal = Vec3(0, 0, 0), bool winding_normal = true) {
  std::string s = header;
  s.resize(80, ' ');
  put(s, stated_count);
  for (int f = 0; f < facets; ++f) {
    const int* t = kTetFaces[f % 4];
    Vec3 n = normal;
    if (winding_normal) n = (kTet[t[1]] - kTet[t[0]]).cross(kTet[t[2]] - kTet[t[0]]).normalized();
    for (int k = 0; k < 3; ++k) put(s, static_cast<float>(n[k]));
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) put(s, static_cast<float>(kTet[t[c]][k]));
    put(s, std::uint16_t{0});
  }
  return s;
}

std::string ascii_facet(const std::string& normal, const std::vector<std::string>& vertices) {
  std::string s = "  facet normal " + normal + "\n    outer loop\n";
  for (const std::string& v : vertices) s += "      vertex " + v + "\n";
  return s + "    endloop\n  endfacet\n";
}

std::string ascii_stl(const std::string& body, const std::string& name = "t",
                      const std::string& end_name = "t") {
  return "solid " + name + "\n" + body + "endsolid " + end_name + "\n";
}

std::string tet_ascii_body(const std::string& normal_override = "",
                           const char* bad_vertex = nullptr) {
  std::string body;
  for (int f = 0; f < 4; ++f) {
    const int* t = kTetFaces[f];
    const Vec3 n = (kTet[t[1]] - kTet[t[0]]).cross(kTet[t[2]] - kTet[t[0]]).normalized();
    std::vector<std::string> vs;
    for (int c = 0; c < 3; ++c) {
      const Vec3& p = kTet[t[c]];
      vs.push_back(std::to_string(p.x()) + " " + std::to_string(p.y()) + " " +
                   std::to_string(p.z()));
    }
    if (bad_vertex && f == 2) vs[1] = bad_vertex;
    body += ascii_facet(
        normal_override.empty()
            ? std::to_string(n.x()) + " " + std::to_string(n.y()) + " " + std::to_string(n.z())
            : normal_override,
        vs);
  }
  return body;
}

std::string garbage(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xff);
  return s;
}

const char* const kStepHeader =
    "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('empty'),'2;1');\n"
    "FILE_NAME('empty.step','2024-01-01T00:00:00',('x'),('x'),'x','x','x');\n"
    "FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));\nENDSEC;\nDATA;\nENDSEC;\n"
    "END-ISO-10303-21;\n";

// ---- the tests --------------------------------------------------------------------------------

TEST_F(MalformedCorpus, PrehendBinaryExists) {
  ASSERT_TRUE(fs::exists(PREHEND_BIN)) << PREHEND_BIN;
}

TEST_F(MalformedCorpus, EmptyFile) {
  expect_rejected(write("empty.stl", ""));
  expect_rejected(write("empty.obj", ""));
  expect_rejected(write("empty", ""));
}

TEST_F(MalformedCorpus, MissingFileAndDirectory) {
  expect_rejected(path("does-not-exist.stl"));
  fs::create_directories(path("a_folder.stl"));
  expect_rejected(path("a_folder.stl"));
}

TEST_F(MalformedCorpus, TruncatedBinaryStl) {
  std::string s = binary_stl(4, 4);
  s.resize(s.size() - 20);
  expect_rejected(write("truncated.stl", s));
  expect_rejected(write("header_only.stl", binary_stl(4, 0)));
  expect_rejected(write("short.stl", std::string(40, '\x01')));
}

TEST_F(MalformedCorpus, BinaryStlFaceCountDisagreesWithSize) {
  expect_rejected(write("count_too_small.stl", binary_stl(3, 4)));
  expect_rejected(write("count_too_large.stl", binary_stl(400, 4)));
  expect_rejected(write("count_huge.stl", binary_stl(0xffffffffu, 4)));
  // A binary STL whose header starts with "solid" and whose count is wrong.
  expect_rejected(write("solid_header_bad_count.stl", binary_stl(5, 4, "solid tet")));
}

TEST_F(MalformedCorpus, AsciiStlFacetsWithTwoOrFourVertices) {
  const std::string two = ascii_stl(tet_ascii_body() + ascii_facet("0 0 1", {"0 0 0", "1 0 0"}));
  const std::string four =
      ascii_stl(tet_ascii_body() + ascii_facet("0 0 1", {"0 0 0", "1 0 0", "1 1 0", "0 1 0"}));
  expect_rejected(write("two_vertices.stl", two));
  expect_rejected(write("four_vertices.stl", four));
}

TEST_F(MalformedCorpus, AsciiStlTruncatedOrBroken) {
  std::string s = ascii_stl(tet_ascii_body());
  // Cut inside a facet (after the 7th vertex keyword); a cut between facets only loses the
  // endsolid line, which is a warning (see OddButUsableFilesLoadWithWarnings).
  std::size_t cut = 0;
  for (int i = 0; i < 7; ++i) cut = s.find("vertex", cut + 1);
  expect_rejected(write("ascii_truncated.stl", s.substr(0, cut + 10)));
  expect_rejected(write("ascii_truncated_in_loop.stl", s.substr(0, s.find("endloop", cut))));
  expect_rejected(write("ascii_bad_number.stl", ascii_stl(tet_ascii_body("", "0 zero 0"))));
  expect_rejected(write("ascii_no_facets.stl", ascii_stl("")));
}

TEST_F(MalformedCorpus, NanAndInfCoordinates) {
  expect_rejected(write("nan.stl", ascii_stl(tet_ascii_body("", "0 nan 0"))));
  expect_rejected(write("inf.stl", ascii_stl(tet_ascii_body("", "inf 0 0"))));
  expect_rejected(write("overflow.stl", ascii_stl(tet_ascii_body("", "1e999 0 0"))));
  std::string bin = binary_stl(4, 4);
  const float nan = std::nanf("");
  std::memcpy(&bin[84 + 50 * 2 + 12 + 4], &nan, 4);
  expect_rejected(write("nan_binary.stl", bin));
  expect_rejected(write("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 NaN 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\n"));
  expect_rejected(write("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 -inf\nf 1 3 2\nf 1 2 4\n"));
  expect_rejected(write("nan.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"));
  expect_rejected(write("inf.xyz", "0 0 0\n1 inf 0\n"));
}

TEST_F(MalformedCorpus, GarbageBytes) {
  std::uint32_t seed = 1;
  for (const char* name : {"garbage.stl", "garbage.obj", "garbage.ply", "garbage.step",
                           "garbage.pcd", "garbage", "garbage.off", "garbage.gltf", "garbage.glb",
                           "garbage.xyz", "garbage.iges", "garbage.brep"})
    expect_rejected(write(name, garbage(3000, seed++)));
  // Text that is none of the formats.
  expect_rejected(write("prose", "This is not a model.\nNeither is this line.\n"));
  expect_rejected(write("prose.obj", "This is not a model.\nNeither is this line.\n"));
}

TEST_F(MalformedCorpus, ObjWithOutOfRangeIndices) {
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  expect_rejected(write("oob.obj", v + "f 1 2 3\nf 1 2 4\n"));
  expect_rejected(write("oob_negative.obj", v + "f 1 2 -4\n"));
  expect_rejected(write("oob_zero.obj", v + "f 0 1 2\n"));
  expect_rejected(write("oob_huge.obj", v + "f 1 2 99999999999999999999\n"));
  expect_rejected(write("oob_normal.obj", v + "vn 0 0 1\nf 1//1 2//1 3//2\n"));
  expect_rejected(write("no_faces.obj", v));
}

TEST_F(MalformedCorpus, StepWithNoSolid) {
  expect_rejected(write("no_solid.step", kStepHeader));
  expect_rejected(write("no_solid_step", kStepHeader));  // found by content
}

TEST_F(MalformedCorpus, PlyWhoseHeaderLies) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 30\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  expect_rejected(write("lie_count.ply", head + "0 0 0\n1 0 0\n0 1 0\n"));
  std::string bin =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3000000000\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n";
  for (int i = 0; i < 9; ++i) put(bin, 1.0f);
  expect_rejected(write("lie_count_binary.ply", bin));
  expect_rejected(
      write("lie_properties.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nproperty float nx\nend_header\n0 0 0\n1 0 0\n0 1 0\n"));
  expect_rejected(
      write("lie_face.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
            "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n"));
  // Ascii face indices that are no vertex number: one past the int64 range (a fuzz finding:
  // the cast to an integer was undefined), and a fraction.
  const std::string face_head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n";
  expect_rejected(write("huge_face_index.ply", face_head + "3 0 " + std::string(100, '5') + " 1\n"));
  expect_rejected(write("fraction_face_index.ply", face_head + "3 0 1.5 2\n"));
  std::string list_lie =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 9; ++i) put(list_lie, 0.5f * i);
  list_lie.push_back(static_cast<char>(200));  // 200 indices follow, says the list: 2 do
  put(list_lie, std::int32_t{0});
  put(list_lie, std::int32_t{1});
  expect_rejected(write("lie_list_binary.ply", list_lie));
  expect_rejected(write("no_end_header.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"));
}

TEST_F(MalformedCorpus, PcdWhosePointsDisagreeWithTheData) {
  const std::string head =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
      "COUNT 1 1 1\n";
  expect_rejected(write("points_more.pcd",
                        head + "WIDTH 5\nHEIGHT 1\nPOINTS 5\nDATA ascii\n0 0 0\n1 0 0\n0 1 0\n"));
  expect_rejected(write("points_wh.pcd",
                        head + "WIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n0 0 0\n1 0 0\n0 1 0\n"));
  std::string bin = head + "WIDTH 4\nHEIGHT 1\nPOINTS 4\nDATA binary\n";
  for (int i = 0; i < 9; ++i) put(bin, 1.0f);
  expect_rejected(write("points_binary.pcd", bin));
  expect_rejected(write(
      "compressed.pcd",
      head + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary_compressed\n" + std::string(12, '\0')));
  expect_rejected(write("no_xyz.pcd",
                        "VERSION 0.7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                        "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n0 0 0\n"));
}

TEST_F(MalformedCorpus, OddButUsableFilesLoadWithWarnings) {
  expect_warned(write("zero_normals.stl", ascii_stl(tet_ascii_body("0 0 0"))));
  expect_warned(
      write("zero_normals_binary.stl", binary_stl(4, 4, "zero normals", Vec3::Zero(), false)));
  expect_warned(write("wrong_normals.stl", ascii_stl(tet_ascii_body("0 0 -1"))));
  expect_warned(
      write("wrong_normals_binary.stl", binary_stl(4, 4, "solid x", Vec3(1, 0, 0), false)));
  expect_warned(write("endsolid_mismatch.stl", ascii_stl(tet_ascii_body(), "part", "other")));
  expect_warned(write("no_endsolid.stl", "solid t\n" + tet_ascii_body()));
}

TEST_F(MalformedCorpus, AGoodFileHasNoWarnings) {
  const RunResult run = prehend({"info", write("good.stl", binary_stl(4, 4)), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_TRUE(j["warnings"].empty()) << run.out;
  EXPECT_NEAR(j["volume"].get<double>(), 1.0 / 6.0, 1e-6);
}

}  // namespace
