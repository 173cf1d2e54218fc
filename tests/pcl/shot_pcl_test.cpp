// Our standard SHOT against PCL 1.13's SHOTEstimationOMP on the same float-exact cloud, normals,
// keypoints and radius (docs/shot.md, "Parity with PCL").
#include "features/shot_test_util.h"
#include "pcl/pcl_shot_reference.h"

#include "prehend/features/shot.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace prehend {
namespace {

struct Comparison {
  std::size_t compared = 0;  // keypoints valid in both
  std::size_t validity_differs = 0;
  double max_lrf_diff = 0.0;
  double max_desc_diff = 0.0;
  std::size_t over_tolerance = 0;  // keypoints with any value more than 1e-4 apart
};

Comparison compare(const features::ShotResult& ours, const features::ShotResult& theirs,
                   double tolerance) {
  Comparison c;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    if (ours.valid[i] != theirs.valid[i]) {
      ++c.validity_differs;
      continue;
    }
    if (!ours.valid[i]) continue;
    ++c.compared;
    const auto row = static_cast<Eigen::Index>(i);
    const double lrf = (ours.lrf.row(row) - theirs.lrf.row(row)).cwiseAbs().maxCoeff();
    const double desc =
        (ours.descriptors.row(row) - theirs.descriptors.row(row)).cwiseAbs().maxCoeff();
    c.max_lrf_diff = std::max(c.max_lrf_diff, lrf);
    c.max_desc_diff = std::max(c.max_desc_diff, desc);
    if (lrf > tolerance || desc > tolerance) ++c.over_tolerance;
  }
  return c;
}

struct Case {
  double lrf_fraction;      // LRF radius / diameter
  double support_fraction;  // support radius / diameter
};

class ShotPcl : public ::testing::TestWithParam<Case> {};

// The standard configuration at several radii (fractions of the diameter), with the LRF radius
// equal to the support radius (PCL's default) and with seed 001's 0.05 d LRF under a 0.5 d support.
TEST_P(ShotPcl, StandardConfigurationMatchesPclWithin1e4) {
  const Case c = GetParam();
  const geometry::PointCloud cloud = test::bumpy_cloud(6000, 11, /*float_exact=*/true);
  const double d = features::diameter(cloud.points);
  geometry::Random rng(5);
  const std::vector<std::size_t> keypoints = features::random_keypoints(cloud.size(), 400, rng);

  features::ShotOptions options = features::ShotOptions::standard(c.support_fraction * d);
  options.lrf_radius_m = c.lrf_fraction * d;
  options.pcl_cosine_wrap = true;
  options.threads = 2;
  const features::ShotResult ours = features::shot(cloud, keypoints, options);
  const features::ShotResult theirs = test::pcl_shot(
      test::to_pcl(cloud), keypoints, options.lrf_radius_m, options.support_radius_m, 2);

  const Comparison cmp = compare(ours, theirs, 1e-4);
  std::printf(
      "LRF %.2f d, support %.2f d: %zu compared, validity differs %zu, max |dLRF| %.3g, "
      "max |dSHOT| %.3g, %zu over 1e-4\n",
      c.lrf_fraction, c.support_fraction, cmp.compared, cmp.validity_differs, cmp.max_lrf_diff,
      cmp.max_desc_diff, cmp.over_tolerance);
  EXPECT_EQ(cmp.validity_differs, 0u);
  EXPECT_EQ(cmp.compared, keypoints.size());
  EXPECT_EQ(cmp.over_tolerance, 0u);
  EXPECT_LT(cmp.max_lrf_diff, 1e-4);
  EXPECT_LT(cmp.max_desc_diff, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Radii, ShotPcl,
                         ::testing::Values(Case{0.05, 0.05}, Case{0.15, 0.15}, Case{0.5, 0.5},
                                           Case{0.05, 0.5}));

// Our default bins the cosines without PCL's early wrap (bin 9's upper vote goes to bin 10,
// not bin 0): the frames stay identical, the descriptors differ visibly. docs/shot.md.
TEST(ShotPclQuirks, WithoutTheCosineWrapOnlyTheDescriptorsDiffer) {
  const geometry::PointCloud cloud = test::bumpy_cloud(4000, 12, /*float_exact=*/true);
  const double radius = 0.3 * features::diameter(cloud.points);
  geometry::Random rng(6);
  const std::vector<std::size_t> keypoints = features::random_keypoints(cloud.size(), 100, rng);
  const features::ShotResult ours =
      features::shot(cloud, keypoints, features::ShotOptions::standard(radius));
  const features::ShotResult theirs =
      test::pcl_shot(test::to_pcl(cloud), keypoints, radius, radius, 1);
  const Comparison cmp = compare(ours, theirs, 1e-4);
  std::printf("no wrap: max |dLRF| %.3g, max |dSHOT| %.3g, %zu of %zu over 1e-4\n",
              cmp.max_lrf_diff, cmp.max_desc_diff, cmp.over_tolerance, cmp.compared);
  EXPECT_LT(cmp.max_lrf_diff, 1e-4);
  EXPECT_GT(cmp.max_desc_diff, 1e-3);
}

}  // namespace
}  // namespace prehend
