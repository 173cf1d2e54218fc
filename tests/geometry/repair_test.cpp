#include "prehend/geometry/repair.h"

#include "prehend/geometry/mass_properties.h"
#include "prehend/geometry/primitives.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

namespace prehend::geometry {
namespace {

using test::relative_error;

double volume(const TriangleMesh& mesh) {
  return mass_properties(mesh, true).volume_m3;
}

// Flips each triangle with probability `p`; returns how many were flipped.
std::size_t flip_randomly(TriangleMesh& mesh, double p, Random& rng) {
  std::size_t flipped = 0;
  for (Triangle& t : mesh.triangles)
    if (rng.uniform() < p) {
      std::swap(t[1], t[2]);
      ++flipped;
    }
  return flipped;
}

void reverse_all(TriangleMesh& mesh) {
  for (Triangle& t : mesh.triangles) std::swap(t[1], t[2]);
}

TEST(Repair, CleanMeshIsUnchanged) {
  TriangleMesh mesh = make_torus(0.4, 0.1, 32, 16);
  const TriangleMesh original = mesh;
  const RepairReport report = repair(mesh);
  EXPECT_EQ(mesh.vertices, original.vertices);
  EXPECT_EQ(mesh.triangles, original.triangles);
  EXPECT_EQ(report.welded_vertices, 0u);
  EXPECT_EQ(report.flipped, 0u);
  EXPECT_EQ(report.shells, 1u);
  EXPECT_EQ(report.closed_shells, 1u);
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.manifold);
  EXPECT_EQ(report.boundary_edges, 0u);
  EXPECT_EQ(report.inconsistent_edges, 0u);
}

TEST(Repair, SoupWeldsBackToTheIndexedMesh) {
  for (const TriangleMesh& original : {make_uv_sphere(0.3, 24, 12), make_torus(0.4, 0.1, 32, 16),
                                       make_subdivided_box(Vec3(1, 2, 3), 3)}) {
    TriangleMesh mesh = test::soup(original);
    ASSERT_EQ(mesh.num_vertices(), 3 * original.num_triangles());
    const RepairReport report = repair(mesh);
    EXPECT_EQ(report.input_vertices, 3 * original.num_triangles());
    EXPECT_EQ(mesh.num_vertices(), original.num_vertices());
    EXPECT_EQ(report.welded_vertices, 3 * original.num_triangles() - original.num_vertices());
    EXPECT_EQ(mesh.num_triangles(), original.num_triangles());
    EXPECT_TRUE(report.closed);
    EXPECT_EQ(report.shells, 1u);
    EXPECT_EQ(report.flipped, 0u);
    EXPECT_EQ(test::oriented_position_triangles(mesh), test::oriented_position_triangles(original));
  }
}

// Corners jittered by 1e-9 of the diagonal weld (tolerance 1e-7); corners 1e-5 apart do not.
TEST(Repair, WeldToleranceIsRelativeToTheDiagonal) {
  Random rng(3);
  const TriangleMesh original = make_uv_sphere(100.0, 16, 8);  // diagonal ~ 346 m
  TriangleMesh jittered = test::soup(original);
  for (Vec3& p : jittered.vertices)
    p += 346.0 * 1e-9 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  TriangleMesh mesh = jittered;
  RepairReport report = repair(mesh);
  EXPECT_EQ(mesh.num_vertices(), original.num_vertices());
  EXPECT_TRUE(report.closed);

  mesh = jittered;
  report = repair(mesh, {.weld_tolerance_rel = 1e-12});
  EXPECT_GT(mesh.num_vertices(), original.num_vertices());
  EXPECT_FALSE(report.closed);
}

// Pairs of points 0.9 x the tolerance apart weld and pairs 1.1 x apart do not, wherever they
// fall relative to the hash grid's cells (random places and directions). Each pair is joined by
// a sliver to a far corner, so a welded pair makes its triangle degenerate.
TEST(Repair, WeldsExactlyWithinTheTolerance) {
  Random rng(19);
  for (double factor : {0.9, 1.1}) {
    TriangleMesh mesh;
    mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(1, 0, 0)};
    mesh.triangles = {{0, 1, 2}};  // fixes the box diagonal at sqrt(3)
    const double tol = 1e-7 * std::sqrt(3.0);
    const int pairs = 2000;
    for (int i = 0; i < pairs; ++i) {
      const Vec3 p(rng.uniform(0.1, 0.9), rng.uniform(0.1, 0.9), rng.uniform(0.1, 0.9));
      const Vec3 dir = Vec3(rng.normal(), rng.normal(), rng.normal()).normalized();
      const auto base = static_cast<std::int32_t>(mesh.num_vertices());
      mesh.vertices.push_back(p);
      mesh.vertices.push_back(p + factor * tol * dir);
      mesh.vertices.push_back(p + Vec3(0.05, 0.03, -0.04));
      mesh.triangles.push_back({base, base + 1, base + 2});
    }
    const RepairReport report = repair(mesh);
    EXPECT_EQ(report.welded_vertices, factor < 1 ? pairs : 0u) << factor;
    EXPECT_EQ(report.degenerate_removed, factor < 1 ? pairs : 0u) << factor;
  }
}

// Repairing a repaired mesh changes nothing.
TEST(Repair, IsIdempotent) {
  Random rng(13);
  TriangleMesh mesh = test::soup(make_hollow_box(Vec3(1, 1, 1), Vec3(0.5, 0.5, 0.5)));
  flip_randomly(mesh, 0.5, rng);
  repair(mesh);
  const TriangleMesh once = mesh;
  const RepairReport again = repair(mesh);
  EXPECT_EQ(mesh.vertices, once.vertices);
  EXPECT_EQ(mesh.triangles, once.triangles);
  EXPECT_EQ(again.welded_vertices + again.flipped + again.degenerate_removed, 0u);
  EXPECT_NEAR(volume(mesh), 1.0 - 0.125, 1e-12);
}

TEST(Repair, RandomlyFlippedFacesAreFixed) {
  Random rng(11);
  for (const TriangleMesh& original : {make_uv_sphere(0.3, 24, 12), make_torus(0.4, 0.1, 32, 16)}) {
    for (int trial = 0; trial < 3; ++trial) {
      TriangleMesh mesh = original;
      const std::size_t flipped = flip_randomly(mesh, 0.3, rng);
      ASSERT_GT(flipped, 0u);
      const RepairReport report = repair(mesh);
      EXPECT_EQ(report.flipped, flipped);
      EXPECT_EQ(report.inconsistent_edges, 0u);
      EXPECT_EQ(mesh.triangles, original.triangles);
      EXPECT_GT(volume(mesh), 0.0);
      EXPECT_LT(relative_error(volume(mesh), volume(original)), 1e-12);
    }
  }
}

// Mostly-inward winding still ends outward: the volume sign decides for closed shells.
TEST(Repair, InsideOutShellIsTurnedOutward) {
  Random rng(5);
  const TriangleMesh original = make_uv_sphere(0.3, 24, 12);
  TriangleMesh mesh = original;
  reverse_all(mesh);
  const std::size_t back = flip_randomly(mesh, 0.2, rng);  // 20% turned back the right way
  ASSERT_LT(volume(mesh), 0.0);
  const RepairReport report = repair(mesh);
  EXPECT_EQ(report.flipped, mesh.num_triangles() - back);
  EXPECT_EQ(mesh.triangles, original.triangles);
  EXPECT_GT(volume(mesh), 0.0);
}

TEST(Repair, OrientationCanBeSwitchedOff) {
  Random rng(5);
  TriangleMesh mesh = make_uv_sphere(0.3, 24, 12);
  flip_randomly(mesh, 0.3, rng);
  const TriangleMesh flipped = mesh;
  const RepairReport report = repair(mesh, {.orient_outward = false});
  EXPECT_EQ(mesh.triangles, flipped.triangles);
  EXPECT_EQ(report.flipped, 0u);
  EXPECT_GT(report.inconsistent_edges, 0u);
  EXPECT_TRUE(report.closed);
}

TEST(Repair, DegenerateAndDuplicateFacesAreRemovedAndCounted) {
  const TriangleMesh original = make_torus(0.4, 0.1, 32, 16);
  TriangleMesh mesh = original;
  const auto n = static_cast<std::int32_t>(mesh.num_vertices());
  mesh.triangles.push_back({0, 0, 5});  // repeated index
  mesh.triangles.push_back({3, 7, 3});  // repeated index
  // Collinear corners: zero area.
  mesh.vertices.push_back(Vec3(0, 0, 0));
  mesh.vertices.push_back(Vec3(1, 1, 1));
  mesh.vertices.push_back(Vec3(3, 3, 3));
  mesh.triangles.push_back({n, n + 1, n + 2});
  // Distinct indices whose corners weld together: degenerate after welding.
  mesh.vertices.push_back(mesh.vertices[10] + Vec3(1e-12, 0, 0));
  mesh.triangles.push_back({10, n + 3, 11});
  // Duplicates, same and opposite winding.
  mesh.triangles.push_back(original.triangles[20]);
  const Triangle& t = original.triangles[40];
  mesh.triangles.push_back({t[0], t[2], t[1]});

  const RepairReport report = repair(mesh);
  EXPECT_EQ(report.degenerate_removed, 4u);
  EXPECT_EQ(report.duplicate_removed, 2u);
  EXPECT_EQ(report.welded_vertices, 1u);
  EXPECT_EQ(report.unreferenced_removed, 3u);
  EXPECT_EQ(mesh.triangles, original.triangles);
  EXPECT_EQ(mesh.vertices, original.vertices);
  EXPECT_TRUE(report.closed);
}

TEST(Repair, InvalidTrianglesAreRemovedAndCounted) {
  TriangleMesh mesh = make_box(Vec3::Ones());
  mesh.triangles.push_back({0, 1, 99});
  mesh.triangles.push_back({-1, 1, 2});
  mesh.vertices.push_back(Vec3(std::nan(""), 0, 0));
  mesh.triangles.push_back({0, 1, static_cast<std::int32_t>(mesh.num_vertices() - 1)});
  const RepairReport report = repair(mesh);
  EXPECT_EQ(report.invalid_removed, 3u);
  EXPECT_EQ(mesh.num_triangles(), 12u);
  EXPECT_EQ(mesh.num_vertices(), 8u);
  EXPECT_TRUE(report.closed);
}

// A unit box without its +z face: the square's four edges are boundary edges.
TEST(Repair, OpenBoxReportsBoundaryEdges) {
  Random rng(2);
  TriangleMesh mesh = make_box(Vec3::Ones());
  std::erase_if(mesh.triangles, [&](const Triangle& t) {
    return mesh.vertices[t[0]].z() > 0 && mesh.vertices[t[1]].z() > 0 &&
           mesh.vertices[t[2]].z() > 0;
  });
  const TriangleMesh original = mesh;
  flip_randomly(mesh, 0.3, rng);
  const RepairReport report = repair(mesh);
  EXPECT_EQ(report.boundary_edges, 4u);
  EXPECT_EQ(report.non_manifold_edges, 0u);
  EXPECT_FALSE(report.closed);
  EXPECT_TRUE(report.manifold);
  EXPECT_EQ(report.shells, 1u);
  EXPECT_EQ(report.closed_shells, 0u);
  EXPECT_EQ(report.inconsistent_edges, 0u);
  // Winding is made consistent (the majority's); either way every face agrees with the original
  // up to one global flip.
  std::size_t same = 0;
  for (std::size_t i = 0; i < mesh.num_triangles(); ++i)
    same += mesh.triangles[i] == original.triangles[i];
  EXPECT_TRUE(same == 0 || same == mesh.num_triangles());
}

// Three triangles on the edge (0, 1): one non-manifold edge, six boundary edges, one shell.
TEST(Repair, ThreeTrianglesOnOneEdgeAreNonManifold) {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(-1, 0.5, 0),
                   Vec3(-1, -0.5, 0)};
  mesh.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const RepairReport report = repair(mesh);
  EXPECT_EQ(report.non_manifold_edges, 1u);
  EXPECT_EQ(report.boundary_edges, 6u);
  EXPECT_FALSE(report.manifold);
  EXPECT_FALSE(report.closed);
  EXPECT_EQ(report.shells, 1u);
}

// Two closed boxes glued along one edge share it among four triangles: non-manifold, so the
// mesh is not closed even though no edge is a boundary.
TEST(Repair, BoxesSharingAnEdgeAreNonManifold) {
  TriangleMesh mesh = make_box(Vec3::Ones(), Vec3(0.5, 0.5, 0));
  append(mesh, make_box(Vec3::Ones(), Vec3(-0.5, -0.5, 0)));
  const RepairReport report = repair(mesh);
  EXPECT_EQ(report.welded_vertices, 2u);
  EXPECT_EQ(report.non_manifold_edges, 1u);
  EXPECT_EQ(report.boundary_edges, 0u);
  EXPECT_FALSE(report.closed);
  EXPECT_EQ(report.shells, 1u);
}

// A box with a cavity: the inner shell ends inward whatever its input winding, volume outer -
// inner; a solid box inside the cavity (depth 2) is outward again and adds its volume.
TEST(Repair, NestedShellsAreOrientedByDepth) {
  Random rng(17);
  const Vec3 outer(1.0, 0.8, 0.6), inner(0.6, 0.5, 0.4), core(0.2, 0.2, 0.2);
  const Vec3 c(0.3, -0.2, 0.1);
  for (int trial = 0; trial < 4; ++trial) {
    TriangleMesh mesh = make_subdivided_box(outer, 3, c);
    TriangleMesh cavity = make_subdivided_box(inner, 2, c + Vec3(0.05, 0.0, -0.02));
    if (trial % 2 == 0) reverse_all(cavity);
    append(mesh, cavity);
    if (trial >= 2) append(mesh, make_box(core, c + Vec3(0.05, 0.01, 0.0)));
    flip_randomly(mesh, 0.3, rng);
    if (trial == 1) reverse_all(mesh);
    const RepairReport report = repair(mesh);
    EXPECT_TRUE(report.closed);
    EXPECT_EQ(report.shells, trial >= 2 ? 3u : 2u);
    EXPECT_EQ(report.closed_shells, report.shells);
    const double expected = outer.prod() - inner.prod() + (trial >= 2 ? core.prod() : 0.0);
    EXPECT_LT(relative_error(volume(mesh), expected), 1e-12) << trial;
  }
}

// Two separate solids side by side are both outward (no nesting).
TEST(Repair, DisjointShellsAreBothOutward) {
  TriangleMesh mesh = make_uv_sphere(0.3, 24, 12);
  TriangleMesh other = make_torus(0.4, 0.1, 32, 16);
  for (Vec3& p : other.vertices) p += Vec3(2, 0, 0);
  append(mesh, other, /*reverse=*/true);
  const double expected =
      volume(make_uv_sphere(0.3, 24, 12)) + volume(make_torus(0.4, 0.1, 32, 16));
  const RepairReport report = repair(mesh);
  EXPECT_EQ(report.shells, 2u);
  EXPECT_LT(relative_error(volume(mesh), expected), 1e-12);
}

TEST(Repair, EmptyMesh) {
  TriangleMesh mesh;
  const RepairReport report = repair(mesh);
  EXPECT_FALSE(report.closed);
  EXPECT_EQ(report.shells, 0u);
}

// About one million triangles as a soup with a third of the faces flipped: welds, closes and
// orients in seconds (an accidental O(n^2) step would take hours).
TEST(Repair, MillionTriangleSoup) {
  Random rng(23);
  const TriangleMesh original = make_uv_sphere(0.25, 1000, 501);
  ASSERT_GT(original.num_triangles(), 999'000u);
  TriangleMesh mesh = test::soup(original);
  flip_randomly(mesh, 0.33, rng);
  const auto start = std::chrono::steady_clock::now();
  const RepairReport report = repair(mesh);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  RecordProperty("repair_seconds", std::to_string(seconds));
  std::printf("repair of %zu soup triangles: %.3f s\n", original.num_triangles(), seconds);
  EXPECT_TRUE(report.closed);
  EXPECT_EQ(mesh.num_vertices(), original.num_vertices());
  EXPECT_EQ(report.inconsistent_edges, 0u);
  EXPECT_LT(relative_error(volume(mesh), volume(original)), 1e-12);
}

}  // namespace
}  // namespace prehend::geometry
