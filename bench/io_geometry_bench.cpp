// Foundation benchmarks: read + mass properties + 10,000 surface samples, for a
// 100,000-triangle mesh (a synthetic torus written as binary STL) and for STEP parts (the
// bundled example and Debian's occt-misc screw.step). Run by `make bench`; figures in
// docs/benchmarks.md.
#include "prehend/geometry/mass_properties.h"
#include "prehend/geometry/primitives.h"
#include "prehend/geometry/repair.h"
#include "prehend/geometry/sampling.h"
#include "prehend/io/read_model.h"
#include "prehend/io/write_mesh.h"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

namespace fs = std::filesystem;
using namespace prehend;

namespace {

// 250 x 200 x 2 = 100,000 triangles.
const std::string& torus_stl() {
  static const std::string path = [] {
    const fs::path p = fs::temp_directory_path() / "prehend_bench_torus_100k.stl";
    io::write_stl_binary(geometry::make_torus(0.2, 0.05, 250, 200), p.string());
    return p.string();
  }();
  return path;
}

std::string step_part(const std::string& name) {
  if (name == "housing") return std::string(PREHEND_SOURCE_DIR) + "/examples/housing.step";
  return std::string(PREHEND_TEST_CACHE) + "/occt-misc/usr/share/opencascade/data/step/" + name;
}

void report(benchmark::State& state, const io::Model& model) {
  state.counters["triangles"] = static_cast<double>(model.mesh.num_triangles());
}

// The whole foundation path of one model: read, mass properties, 10,000 samples.
void read_mass_sample(benchmark::State& state, const std::string& path, bool blue_noise) {
  io::Model model;
  for (auto _ : state) {
    model = io::read_model(path);
    const auto mp = geometry::mass_properties(model.mesh, model.repair->closed);
    geometry::Random rng(1);
    const auto samples = geometry::sample_surface(model.mesh, 10000, {.blue_noise = blue_noise}, rng);
    benchmark::DoNotOptimize(mp.volume_m3);
    benchmark::DoNotOptimize(samples.points.data());
  }
  report(state, model);
}

void BM_ReadMassSample_Stl100k(benchmark::State& state) {
  read_mass_sample(state, torus_stl(), false);
}
void BM_ReadMassSample_Stl100k_BlueNoise(benchmark::State& state) {
  read_mass_sample(state, torus_stl(), true);
}
void BM_ReadMassSample_StepHousing(benchmark::State& state) {
  read_mass_sample(state, step_part("housing"), false);
}
void BM_ReadMassSample_StepScrew(benchmark::State& state) {
  const std::string path = step_part("screw.step");
  if (!fs::exists(path)) {
    state.SkipWithError("screw.step missing: run scripts/fetch-test-models");
    return;
  }
  read_mass_sample(state, path, false);
}

// The stages alone, on the 100k-triangle mesh.
void BM_Read_Stl100k(benchmark::State& state) {
  io::Model model;
  for (auto _ : state) model = io::read_model(torus_stl());
  report(state, model);
}
void BM_MassProperties_100k(benchmark::State& state) {
  const io::Model model = io::read_model(torus_stl());
  for (auto _ : state)
    benchmark::DoNotOptimize(geometry::mass_properties(model.mesh, true).volume_m3);
  report(state, model);
}
void BM_Sample10k_100k(benchmark::State& state) {
  const io::Model model = io::read_model(torus_stl());
  const bool blue_noise = state.range(0) != 0;
  for (auto _ : state) {
    geometry::Random rng(1);
    benchmark::DoNotOptimize(
        geometry::sample_surface(model.mesh, 10000, {.blue_noise = blue_noise}, rng).points.data());
  }
  report(state, model);
}

// Repair of a 1,000,000-triangle soup (every triangle its own three vertices) with every third
// triangle flipped: welding, topology, orientation.
void BM_Repair_Soup1M(benchmark::State& state) {
  const geometry::TriangleMesh welded = geometry::make_torus(0.2, 0.05, 1000, 500);
  geometry::TriangleMesh soup;
  for (std::size_t t = 0; t < welded.num_triangles(); ++t) {
    const auto& tri = welded.triangles[t];
    const auto base = static_cast<std::int32_t>(soup.vertices.size());
    for (int k = 0; k < 3; ++k) soup.vertices.push_back(welded.vertices[tri[k]]);
    soup.triangles.push_back(t % 3 == 0 ? geometry::Triangle{base, base + 2, base + 1}
                                        : geometry::Triangle{base, base + 1, base + 2});
  }
  for (auto _ : state) {
    state.PauseTiming();
    geometry::TriangleMesh mesh = soup;
    state.ResumeTiming();
    const geometry::RepairReport report = geometry::repair(mesh);
    if (!report.closed) state.SkipWithError("the repaired torus is not closed");
  }
  state.counters["triangles"] = static_cast<double>(soup.num_triangles());
}

}  // namespace

BENCHMARK(BM_Repair_Soup1M)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_ReadMassSample_Stl100k)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadMassSample_Stl100k_BlueNoise)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadMassSample_StepHousing)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadMassSample_StepScrew)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Read_Stl100k)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MassProperties_100k)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sample10k_100k)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
