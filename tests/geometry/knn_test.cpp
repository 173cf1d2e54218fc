#include "prehend/geometry/knn.h"

#include "test_util.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace prehend::geometry {
namespace {

std::vector<Neighbor> brute_force(const std::vector<Vec3>& points, const Vec3& q) {
  std::vector<Neighbor> all;
  for (std::size_t i = 0; i < points.size(); ++i)
    all.push_back({static_cast<std::uint32_t>(i), (points[i] - q).squaredNorm()});
  std::sort(all.begin(), all.end(), [](const Neighbor& a, const Neighbor& b) {
    return a.sq_dist < b.sq_dist || (a.sq_dist == b.sq_dist && a.index < b.index);
  });
  return all;
}

// `got` holds the first `count` of the brute-force list `all`: the same distances in order and,
// where a distance is not tied with another in `all` (duplicate points), the same index.
void expect_prefix(const std::vector<Neighbor>& got, const std::vector<Neighbor>& all,
                   std::size_t count) {
  ASSERT_EQ(got.size(), count);
  for (std::size_t i = 0; i < count; ++i) {
    EXPECT_EQ(got[i].sq_dist, all[i].sq_dist) << i;
    const bool tie = (i > 0 && all[i - 1].sq_dist == all[i].sq_dist) ||
                     (i + 1 < all.size() && all[i + 1].sq_dist == all[i].sq_dist);
    if (!tie) {
      EXPECT_EQ(got[i].index, all[i].index) << i;
    }
  }
}

std::vector<Vec3> random_points(std::size_t n, Random& rng) {
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < n; ++i) {
    // Half in a unit cube, half in a tight cluster, some exact duplicates.
    if (i % 2 == 0)
      points.push_back(Vec3(rng.uniform(), rng.uniform(), rng.uniform()));
    else if (i % 7 == 1 && i > 2)
      points.push_back(points[rng.index(i)]);
    else
      points.push_back(Vec3(0.5, 0.5, 0.5) + 0.01 * Vec3(rng.normal(), rng.normal(), rng.normal()));
  }
  return points;
}

TEST(PointKdTree, AgreesWithBruteForce) {
  Random rng(31);
  for (std::size_t n : {1u, 2u, 10u, 100u, 1000u, 20000u}) {
    const std::vector<Vec3> points = random_points(n, rng);
    const PointKdTree tree(points);
    EXPECT_EQ(tree.size(), n);
    EXPECT_EQ(tree.points(), points);
    for (int q = 0; q < 50; ++q) {
      const Vec3 query =
          q % 3 == 0 ? points[rng.index(n)]
                     : Vec3(rng.uniform(-0.2, 1.2), rng.uniform(-0.2, 1.2), rng.uniform(-0.2, 1.2));
      const std::vector<Neighbor> all = brute_force(points, query);
      for (std::size_t k : {1u, 5u, 17u, 2000u, 30000u}) {
        const std::size_t kk = std::min(k, n);
        expect_prefix(tree.knn(query, k), all, kk);
      }
      for (double r : {0.0, 0.005, 0.05, 0.3}) {
        const auto within = std::count_if(all.begin(), all.end(),
                                          [&](const Neighbor& nb) { return nb.sq_dist <= r * r; });
        expect_prefix(tree.radius(query, r), all, static_cast<std::size_t>(within));
      }
    }
  }
}

// Points exactly at the radius are included (distance <= radius): on an integer grid, the six
// neighbours at distance 1 of a grid point.
TEST(PointKdTree, RadiusIsInclusive) {
  std::vector<Vec3> grid;
  for (int x = 0; x < 5; ++x)
    for (int y = 0; y < 5; ++y)
      for (int z = 0; z < 5; ++z) grid.push_back(Vec3(x, y, z));
  const PointKdTree tree(grid);
  const std::vector<Neighbor> found = tree.radius(Vec3(2, 2, 2), 1.0);
  ASSERT_EQ(found.size(), 7u);
  EXPECT_EQ(found[0].sq_dist, 0.0);
  for (std::size_t i = 1; i < 7; ++i) EXPECT_EQ(found[i].sq_dist, 1.0);
  EXPECT_EQ(tree.radius(Vec3(2, 2, 2), std::sqrt(2.0)).size(), 19u);
}

TEST(PointKdTree, EmptyAndMoved) {
  const PointKdTree empty(std::vector<Vec3>{});
  EXPECT_EQ(empty.size(), 0u);
  EXPECT_TRUE(empty.knn(Vec3::Zero(), 3).empty());
  EXPECT_TRUE(empty.radius(Vec3::Zero(), 1.0).empty());

  PointKdTree a(std::vector<Vec3>{Vec3(0, 0, 0), Vec3(1, 0, 0)});
  PointKdTree b = std::move(a);
  ASSERT_EQ(b.knn(Vec3(0.9, 0, 0), 1).size(), 1u);
  EXPECT_EQ(b.knn(Vec3(0.9, 0, 0), 1)[0].index, 1u);
  EXPECT_TRUE(b.knn(Vec3(0.9, 0, 0), 0).empty());
}

}  // namespace
}  // namespace prehend::geometry
