// Robot grasp planning (seed 001, issue 8): the contact-triplet search (DPSO and random search
// with as many evaluations), one hand configuration (Eq. 7) and one ELM wrist prediction, side
// by side; and, run once each, the studies whose figures are in docs/barrett-hand.md (DPSO vs
// exhaustive and random search on small sets, hand-configuration success over the catalogue's
// handles, seed 001's Table 2 protocol for the ELM). All objects are synthetic (the catalogue).
#include "prehend/geometry/random.h"
#include "prehend/robot/plan_hand.h"
#include "robot/catalogue_parts.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <vector>

using namespace prehend;
using namespace prehend::robot;

namespace {

const std::vector<GraspablePart>& parts() {
  static const std::vector<GraspablePart> p = robot::test::catalogue_parts(16);
  return p;
}

const PlanHandOptions& options() {
  static const PlanHandOptions o = resolved(PlanHandOptions{});
  return o;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

const std::vector<CollectedConfiguration>& collected() {
  // The catalogue parts with a handle x 40 DPSO seeds, each configured by Eq. 7; the successful
  // ones.
  static const std::vector<CollectedConfiguration> c =
      collect_configurations(parts(), 40, options(), 0);
  return c;
}

void BM_TripletSearchDpso(benchmark::State& state) {
  const GraspablePart& part = parts()[state.range(0)];
  TripletSearchOptions o = options().search;
  long evaluations = 0, runs = 0;
  for (auto _ : state) {
    o.seed = 1 + static_cast<std::uint64_t>(runs++);
    const TripletSearchResult r = dpso_triplet_search(part.graspable, o);
    evaluations += r.evaluations;
    benchmark::DoNotOptimize(r.best);
  }
  state.counters["points"] = static_cast<double>(part.graspable.size());
  state.counters["evaluations"] = static_cast<double>(evaluations) / runs;
  state.SetLabel(part.name);
}
BENCHMARK(BM_TripletSearchDpso)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_TripletSearchRandom(benchmark::State& state) {
  const GraspablePart& part = parts()[state.range(0)];
  TripletSearchOptions o = options().search;
  const long evaluations = 20L * 41;  // DPSO's usual count: 20 particles, ~40 iterations
  long runs = 0;
  for (auto _ : state) {
    o.seed = 1 + static_cast<std::uint64_t>(runs++);
    benchmark::DoNotOptimize(random_triplet_search(part.graspable, evaluations, o).best);
  }
  state.counters["evaluations"] = static_cast<double>(evaluations);
  state.SetLabel(part.name);
}
BENCHMARK(BM_TripletSearchRandom)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_HandConfiguration(benchmark::State& state) {
  const GraspablePart& part = parts()[state.range(0)];
  const TripletSearchResult r = dpso_triplet_search(part.graspable, options().search);
  const Triplet c = {part.graspable[r.best[0]], part.graspable[r.best[1]], part.graspable[r.best[2]]};
  long evaluations = 0, runs = 0, ok = 0;
  for (auto _ : state) {
    const HandConfiguration h = configure_hand(c, part.cloud_m, options().hand);
    evaluations += h.evaluations;
    ok += h.success;
    ++runs;
  }
  state.counters["evaluations"] = static_cast<double>(evaluations) / runs;
  state.counters["success"] = static_cast<double>(ok) / runs;
  state.SetLabel(part.name);
}
BENCHMARK(BM_HandConfiguration)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_ElmPrediction(benchmark::State& state) {
  const auto& c = collected();
  std::vector<WristSample> samples;
  for (const auto& x : c) samples.push_back(x.sample);
  const WristPositionElm elm = WristPositionElm::fit(samples);
  std::size_t i = 0;
  for (auto _ : state) {
    const WristSample& s = samples[i++ % samples.size()];
    benchmark::DoNotOptimize(elm.predict(s.orientation, s.contacts));
  }
  state.counters["training_samples"] = static_cast<double>(samples.size());
}
BENCHMARK(BM_ElmPrediction)->Unit(benchmark::kMicrosecond);

// ---- studies (one iteration each; figures printed and as counters) -------------------------

// Small sets: 40 graspable points of each part, 10 DPSO seeds each, against the exhaustive
// optimum (9,880 triplets) and random search with DPSO's own number of evaluations.
void BM_StudyDpsoVsExhaustive(benchmark::State& state) {
  for (auto _ : state) {
    std::vector<double> iterations, evaluations;
    int runs = 0, dpso_opt = 0, random_opt = 0;
    double dpso_gap = 0, random_gap = 0;
    geometry::Random rng(3);
    for (const GraspablePart& part : parts()) {
      if (part.graspable.size() < 40) continue;
      std::vector<Contact> small;
      for (int i = 0; i < 40; ++i) small.push_back(part.graspable[rng.index(part.graspable.size())]);
      TripletSearchOptions o = options().search;
      o.threads = 0;
      const double optimum = exhaustive_triplet_search(small, o).cost.total;
      o.threads = 1;
      for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        o.seed = seed;
        const TripletSearchResult d = dpso_triplet_search(small, o);
        const TripletSearchResult r = random_triplet_search(small, d.evaluations, o);
        ++runs;
        iterations.push_back(d.converged_iteration);
        evaluations.push_back(static_cast<double>(d.evaluations));
        dpso_opt += d.cost.total <= optimum + 1e-12;
        random_opt += r.cost.total <= optimum + 1e-12;
        dpso_gap += d.cost.total - optimum;
        random_gap += r.cost.total - optimum;
      }
    }
    std::printf("DPSO study: %d runs; median iterations to converge %.1f, median evaluations %.0f;"
                " optimum reached DPSO %d, random %d; mean gap DPSO %.4g, random %.4g\n",
                runs, median(iterations), median(evaluations), dpso_opt, random_opt,
                dpso_gap / runs, random_gap / runs);
    state.counters["runs"] = runs;
    state.counters["median_iterations"] = median(iterations);
    state.counters["dpso_optimum_share"] = static_cast<double>(dpso_opt) / runs;
    state.counters["random_optimum_share"] = static_cast<double>(random_opt) / runs;
    state.counters["dpso_mean_gap"] = dpso_gap / runs;
    state.counters["random_mean_gap"] = random_gap / runs;
  }
}
BENCHMARK(BM_StudyDpsoVsExhaustive)->Iterations(1)->Unit(benchmark::kSecond);

// plan_hand (DPSO + Eq. 7, up to 4 DPSO attempts) on every part with 5 seeds.
void BM_StudyHandSuccess(benchmark::State& state) {
  for (auto _ : state) {
    int runs = 0, found = 0, success = 0;
    for (const GraspablePart& part : parts()) {
      int part_success = 0;
      for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        PlanHandOptions o = options();
        o.search.seed = seed * 100;
        const HandPlan p = plan_hand(part.graspable, part.cloud_m, o);
        ++runs;
        found += p.search.found();
        success += p.success;
        part_success += p.success;
      }
      std::printf("  %-14s %4zu graspable points: %d of 5 plans succeed\n", part.name.c_str(),
                  part.graspable.size(), part_success);
    }
    std::printf("hand study: %d plans on %zu parts, triplet found %d, hand configured %d\n", runs,
                parts().size(), found, success);
    state.counters["plans"] = runs;
    state.counters["success_rate"] = static_cast<double>(success) / runs;
  }
}
BENCHMARK(BM_StudyHandSuccess)->Iterations(1)->Unit(benchmark::kSecond);

// Seed 001's Table 2: train on 60, 120, 180 configurations, test on the same 20 others.
void BM_StudyElmTable2(benchmark::State& state) {
  for (auto _ : state) {
    std::vector<CollectedConfiguration> c = collected();
    geometry::Random rng(11);
    for (std::size_t i = c.size(); i > 1; --i) std::swap(c[i - 1], c[rng.index(i)]);
    std::printf("ELM study: %zu successful configurations collected\n", c.size());
    if (c.size() < 200) {
      state.SkipWithError("fewer than 200 configurations");
      break;
    }
    const std::vector<CollectedConfiguration> test(c.begin(), c.begin() + 20);
    for (bool centred : {true, false}) {
      for (int n : {60, 120, 180}) {
        std::vector<WristSample> train;
        for (int i = 0; i < n; ++i) train.push_back(c[20 + i].sample);
        WristElmOptions eo;
        eo.centred = centred;
        const WristPositionElm elm = WristPositionElm::fit(train, eo);
        double error = 0;
        int grasp = 0;
        for (const CollectedConfiguration& t : test) {
          const Vec3 p = elm.predict(t.sample.orientation, t.sample.contacts);
          error += (p - t.sample.wrist_position_m).norm();
          const GraspablePart& part = parts()[t.part];
          const HandConfiguration f =
              configure_fingers(p, t.sample.orientation, t.sample.contacts, {0, 1, 2}, part.cloud_m,
                                options().hand);
          grasp += f.success;
        }
        std::printf("  %s inputs, %3d training: mean wrist error %.4f m, %d of 20 still grasp\n",
                    centred ? "centred " : "absolute", n, error / 20, grasp);
        state.counters[std::string(centred ? "c" : "a") + std::to_string(n) + "_error_m"] = error / 20;
        state.counters[std::string(centred ? "c" : "a") + std::to_string(n) + "_grasp"] = grasp;
      }
    }
  }
}
BENCHMARK(BM_StudyElmTable2)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
