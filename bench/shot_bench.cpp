// SHOT (issue 7): descriptor time for 2000 interest points on clouds of 10k, 20k and 50k
// points, 1 and 2 threads: seed 001's modified configuration, the standard one at the same
// 0.5 d support radius, and PCL 1.13's SHOTEstimationOMP side by side on the very same cloud,
// normals, keypoints and radius. The clouds are synthetic: area-uniform samples of a torus
// (0.2 m / 0.05 m) with the faces' normals. Figures in docs/shot.md and docs/benchmarks.md.
#include "pcl/pcl_shot_reference.h"

#include "prehend/features/shot.h"
#include "prehend/geometry/primitives.h"
#include "prehend/geometry/sampling.h"

#include <benchmark/benchmark.h>

#include <map>

using namespace prehend;

namespace {

struct BenchCloud {
  geometry::PointCloud cloud;  // float-exact, so PCL sees the same values
  std::vector<std::size_t> keypoints;
  double diameter_m = 0.0;
};

const BenchCloud& bench_cloud(std::size_t n) {
  static std::map<std::size_t, BenchCloud> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  const geometry::TriangleMesh torus = geometry::make_torus(0.2, 0.05, 200, 60);
  geometry::Random rng(2024);
  const geometry::SurfaceSamples s = geometry::sample_surface(torus, n, {}, rng);
  BenchCloud b;
  for (std::size_t i = 0; i < s.size(); ++i) {
    b.cloud.points.push_back(s.points[i].cast<float>().cast<double>());
    b.cloud.normals.push_back(s.normals[i].cast<float>().cast<double>());
  }
  b.keypoints = features::random_keypoints(n, 2000, rng);
  b.diameter_m = features::diameter(b.cloud.points);
  return cache.emplace(n, std::move(b)).first->second;
}

void counters(benchmark::State& state, std::size_t n, unsigned threads) {
  state.counters["points"] = static_cast<double>(n);
  state.counters["keypoints"] = 2000;
  state.counters["threads"] = threads;
}

// Arguments: cloud size, threads.
void BM_ShotModified(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto threads = static_cast<unsigned>(state.range(1));
  const BenchCloud& b = bench_cloud(n);
  features::ShotOptions o = features::ShotOptions::modified(b.diameter_m);
  o.threads = threads;
  for (auto _ : state) {
    const features::ShotResult r = features::shot(b.cloud, b.keypoints, o);
    benchmark::DoNotOptimize(r.descriptors.data());
  }
  counters(state, n, threads);
}

void BM_ShotStandard(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto threads = static_cast<unsigned>(state.range(1));
  const BenchCloud& b = bench_cloud(n);
  features::ShotOptions o = features::ShotOptions::standard(0.5 * b.diameter_m);
  o.threads = threads;
  o.pcl_cosine_wrap = true;  // PCL's exact binning, as compared below
  for (auto _ : state) {
    const features::ShotResult r = features::shot(b.cloud, b.keypoints, o);
    benchmark::DoNotOptimize(r.descriptors.data());
  }
  counters(state, n, threads);
}

// PCL: LRF estimation + SHOTEstimationOMP, both at 0.5 d (what PCL does by default), with
// PCL's default unsorted k-d tree search.
void BM_PclShotStandard(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto threads = static_cast<unsigned>(state.range(1));
  const BenchCloud& b = bench_cloud(n);
  const test::PclClouds clouds = test::to_pcl(b.cloud);
  const double radius = 0.5 * b.diameter_m;
  for (auto _ : state) {
    const features::ShotResult r =
        test::pcl_shot(clouds, b.keypoints, radius, radius, threads, /*sorted_search=*/false);
    benchmark::DoNotOptimize(r.descriptors.data());
  }
  counters(state, n, threads);
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int n : {10000, 20000, 50000})
    for (int t : {1, 2}) b->Args({n, t});
  b->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
}

}  // namespace

BENCHMARK(BM_ShotModified)->Apply(sizes);
BENCHMARK(BM_ShotStandard)->Apply(sizes);
BENCHMARK(BM_PclShotStandard)->Apply(sizes);
