#include "prehend/geometry/primitives.h"

#include "prehend/geometry/mass_properties.h"
#include "prehend/geometry/repair.h"

#include <gtest/gtest.h>

namespace prehend::geometry {
namespace {

// Every primitive is already clean: closed, manifold, consistently outward (repair changes
// nothing), and has the Euler characteristic V - E + F of its topology (E = 3F/2 when closed):
// 2 for the sphere-like solids, 0 for the torus, 4 for the two shells of the hollow box.
TEST(Primitives, AreCleanClosedOutwardWithTheRightTopology) {
  struct Case {
    const char* name;
    TriangleMesh mesh;
    long euler;
    std::size_t shells;
  };
  const std::vector<Case> cases = {
      {"box", make_box(Vec3(1, 2, 3)), 2, 1},
      {"subdivided box", make_subdivided_box(Vec3(1, 2, 3), 5, Vec3(1, 1, 1)), 2, 1},
      {"sphere", make_uv_sphere(0.5, 17, 9), 2, 1},
      {"cylinder", make_cylinder(0.5, 2.0, 13), 2, 1},
      {"torus", make_torus(1.0, 0.3, 19, 11), 0, 1},
      {"hollow box", make_hollow_box(Vec3(2, 2, 2), Vec3(1, 1, 1)), 4, 2},
  };
  for (const Case& c : cases) {
    TriangleMesh mesh = c.mesh;
    const RepairReport report = repair(mesh);
    EXPECT_TRUE(report.closed) << c.name;
    EXPECT_EQ(report.shells, c.shells) << c.name;
    EXPECT_EQ(report.flipped, 0u) << c.name;
    EXPECT_EQ(report.welded_vertices, 0u) << c.name;
    EXPECT_EQ(report.inconsistent_edges, 0u) << c.name;
    EXPECT_EQ(mesh.triangles, c.mesh.triangles) << c.name;
    const auto v = static_cast<long>(c.mesh.num_vertices());
    const auto f = static_cast<long>(c.mesh.num_triangles());
    EXPECT_EQ(v - 3 * f / 2 + f, c.euler) << c.name;
    EXPECT_GT(mass_properties(c.mesh, true).volume_m3, 0.0) << c.name;
  }
}

TEST(Primitives, HollowBoxVolumeIsOuterMinusInner) {
  const MassProperties mp =
      mass_properties(make_hollow_box(Vec3(2, 3, 4), Vec3(1, 1, 2), Vec3(5, 0, 0)), true);
  EXPECT_NEAR(mp.volume_m3, 24.0 - 2.0, 1e-12);
  EXPECT_LT((mp.centroid_m - Vec3(5, 0, 0)).norm(), 1e-12);
}

TEST(Primitives, AppendReverses) {
  TriangleMesh mesh = make_box(Vec3::Ones());
  append(mesh, make_box(Vec3::Ones(), Vec3(3, 0, 0)), /*reverse=*/true);
  ASSERT_EQ(mesh.num_triangles(), 24u);
  EXPECT_NEAR(mass_properties(mesh, true).volume_m3, 0.0, 1e-12);
  EXPECT_EQ(mesh.triangles[12], (Triangle{mesh.triangles[0][0] + 8, mesh.triangles[0][2] + 8,
                                          mesh.triangles[0][1] + 8}));
}

}  // namespace
}  // namespace prehend::geometry
