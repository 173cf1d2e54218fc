// Robot grasp planning (seed 001, issue 8): the contact-triplet search (DPSO and random search
// with as many evaluations), one hand configuration (Eq. 7) and one ELM wrist prediction, side
// by side; and, run once each, the studies whose figures are in docs/barrett-hand.md (DPSO vs
// exhaustive and random search on small sets, hand-configuration success over the catalogue's
// handles, seed 001's Table 2 protocol for the ELM). All objects are synthetic (the catalogue).
#include "prehend/geometry/random.h"
#include "prehend/geometry/primitives.h"
#include "prehend/geometry/sampling.h"
#include "prehend/simulation/lift.h"
#include "prehend/robot/hand_model.h"
#include "prehend/robot/plan_hand.h"
#include "robot/catalogue_parts.h"
#include "robot/pose_samples.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

using namespace prehend;
using namespace prehend::robot;
using geometry::Vec3;  // issue 18: no longer re-exported by prehend/robot headers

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

// The studies' parts: every object of the first 40 of the catalogue (seed 1) with a handle, i.e.
// two objects of each of the 12 families that have one.
const std::vector<GraspablePart>& study_parts() {
  static const std::vector<GraspablePart> p = robot::test::catalogue_parts(40);
  return p;
}

// Seed 001's Table 2 protocol: 30-40 starting triplets per component (issue 16); 40.
constexpr int kSeedsPerPart = 40;

const ConfigurationCollection& collection() {
  // The study parts x kSeedsPerPart seeds, each with up to 4 DPSO runs until Eq. 7 configures a triplet
  // not collected before on that part; the successful configurations.
  static const ConfigurationCollection c = [] {
    ConfigurationCollection r = collect_configurations(study_parts(), kSeedsPerPart, options(), 0);
    std::vector<int> per_part(study_parts().size(), 0);
    for (const auto& x : r.configurations) ++per_part[x.part];
    std::printf(
        "collection: %zu parts x %d seeds: %ld DPSO runs, %ld found a triplet, %ld of them"
        " duplicates, %ld configured\n",
        study_parts().size(), kSeedsPerPart, r.searches, r.found, r.duplicates, r.configured);
    for (std::size_t i = 0; i < per_part.size(); ++i)
      std::printf("  %-16s %4zu graspable points: %2d configurations\n",
                  study_parts()[i].name.c_str(), study_parts()[i].graspable.size(), per_part[i]);
    return r;
  }();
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

// The physics check of one grasp (issue 16 goal: under 1 s): MuJoCo, close 0.5 s, lift 10 cm in
// 1 s, hold 2 s at 2 ms steps (1,750 steps), the object as 12 convex pieces. Arg 0: the Franka
// Hand pinching a 5 x 5 x 10 cm box; arg 1: the BH8-280 closed on the 6 x 6 x 12 cm box.
void BM_PhysicsLift(benchmark::State& state) {
  const bool barrett = state.range(0) == 1;
  Eigen::Matrix3d r;
  const geometry::TriangleMesh box =
      barrett ? geometry::make_box(Vec3(0.06, 0.06, 0.12), Vec3(0, 0, 0.06))
              : geometry::make_box(Vec3(0.05, 0.05, 0.1), Vec3(0, 0, 0.05));
  robot::JawPose jaw_pose;
  robot::HandPose hand_pose;
  const robot::ParallelJawModel jaw = robot::load_hand("franka-hand").jaw;
  const robot::BarrettHandModel hand = robot::load_hand("bh8-280").barrett;
  if (barrett) {
    r.col(0) = -Vec3::UnitX();
    r.col(1) = Vec3::UnitY();
    r.col(2) = -Vec3::UnitZ();
    hand_pose.orientation = Eigen::Quaterniond(r);
    hand_pose.wrist_position_m = Vec3(0, 0, 0.13 + hand.palm_surface_m);
    geometry::Random rng(3);
    const auto cloud = geometry::sample_surface(box, 4000, {}, rng).points;
    hand_pose = robot::close_fingers(hand, hand_pose, cloud).pose;
  } else {
    r.col(0) = Vec3::UnitY();
    r.col(1) = Vec3::UnitX();
    r.col(2) = -Vec3::UnitZ();
    jaw_pose.orientation = Eigen::Quaterniond(r);
    jaw_pose.wrist_position_m = Vec3(0, 0, 0.07 + jaw.pad_centre_m);
    jaw_pose.half_opening_m = 0.03;
  }
  bool held = true;
  for (auto _ : state) {
    const simulation::LiftResult l = barrett ? simulation::lift_barrett(box, hand, hand_pose)
                                          : simulation::lift_parallel_jaw(box, jaw, jaw_pose);
    held &= l.held;
    benchmark::DoNotOptimize(l);
  }
  state.counters["held"] = held;
}
BENCHMARK(BM_PhysicsLift)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_ElmPrediction(benchmark::State& state) {
  std::vector<WristSample> samples;
  for (const auto& x : collection().configurations) samples.push_back(x.sample);
  const WristPositionElm elm = WristPositionElm::fit(samples);
  std::size_t i = 0;
  for (auto _ : state) {
    const WristSample& s = samples[i++ % samples.size()];
    benchmark::DoNotOptimize(elm.predict(s.orientation, s.contacts));
  }
  state.counters["training_samples"] = static_cast<double>(samples.size());
}
BENCHMARK(BM_ElmPrediction)->Unit(benchmark::kMicrosecond);

// One ELM wrist prediction against one Eq. 7 solve (BM_HandConfiguration) on the same triplet:
// the PSO's triplet on the part, oriented as Eq. 7 configured it. The ELM (default options: hand
// frame, no rotation inputs, L = 40) is trained on 180 random BH8 poses with their own
// fingertips as contacts (synthetic, the hand's kinematics; BM_ElmPrediction needs the
// collection of configurations instead, which takes far longer to build).
void BM_ElmPredictionVsEq7(benchmark::State& state) {
  const GraspablePart& part = parts()[state.range(0)];
  const TripletSearchResult r = dpso_triplet_search(part.graspable, options().search);
  const Triplet c = {part.graspable[r.best[0]], part.graspable[r.best[1]], part.graspable[r.best[2]]};
  const HandConfiguration h = configure_hand(c, part.cloud_m, options().hand);
  const Triplet fingers = {c[h.contact_of_finger[0]], c[h.contact_of_finger[1]],
                           c[h.contact_of_finger[2]]};
  const BarrettHandModel& hand = options().hand.hand;
  geometry::Random rng(7);
  std::vector<WristSample> train;
  for (int i = 0; i < 180; ++i) {
    const Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
    train.push_back(test::random_pose_sample(hand, rng, q.normalized()));  // tests/robot/pose_samples.h
  }
  const WristPositionElm elm = WristPositionElm::fit(train);
  Vec3 p = Vec3::Zero();
  for (auto _ : state) {
    p = elm.predict(h.pose.orientation, fingers);
    benchmark::DoNotOptimize(p);
  }
  state.counters["eq7_wrist_distance_m"] = (p - h.pose.wrist_position_m).norm();
  state.counters["eq7_success"] = h.success;
  state.SetLabel(part.name);
}
BENCHMARK(BM_ElmPredictionVsEq7)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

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

// plan_hand (DPSO + Eq. 7, up to 4 DPSO attempts) on every study part with 5 seeds.
void BM_StudyHandSuccess(benchmark::State& state) {
  for (auto _ : state) {
    int runs = 0, found = 0, success = 0, eq7 = 0, touching = 0;
    for (const GraspablePart& part : study_parts()) {
      int part_success = 0;
      for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        PlanHandOptions o = options();
        o.search.seed = seed * 100;
        const HandPlan p = plan_hand(part.graspable, part.cloud_m, o);
        ++runs;
        found += p.search.found();
        success += p.success;
        eq7 += p.hand.success;
        touching += p.closed.palm_clear && p.closed.fingers_touching == 3;
        part_success += p.success;
      }
      std::printf("  %-16s %4zu graspable points: %d of 5 plans succeed\n", part.name.c_str(),
                  part.graspable.size(), part_success);
    }
    std::printf(
        "hand study: %d plans on %zu parts, triplet found %d, Eq. 7 tips within 4 mm and no "
        "penetration %d, closed with 3 fingers touching %d, closed grasp in force closure %d\n",
        runs, study_parts().size(), found, eq7, touching, success);
    state.counters["eq7_rate"] = static_cast<double>(eq7) / runs;
    state.counters["plans"] = runs;
    state.counters["success_rate"] = static_cast<double>(success) / runs;
  }
}
BENCHMARK(BM_StudyHandSuccess)->Iterations(1)->Unit(benchmark::kSecond);

double mean(const std::vector<double>& v) {
  return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}
double sd(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// "Still grasp" for a predicted wrist: the joints re-solved there (configure_fingers, with the
// test configuration's orientation and finger order), then the collection's own test, the
// fingers closed until contact from there making a force-closure grasp (close_and_check). Until
// session 9 it was configure_fingers' fingertips-within-4-mm test, which the collected
// configurations themselves need not pass (3 of 20 true wrists passed it).
bool still_grasps(const Vec3& wrist, const WristSample& t, int part) {
  const std::vector<Vec3>& cloud = study_parts()[static_cast<std::size_t>(part)].cloud_m;
  const HandConfiguration f = configure_fingers(wrist, t.orientation, t.contacts, {0, 1, 2}, cloud, options().hand);
  return close_and_check(f.pose, cloud, options()).success;
}

// Seed 001's Table 2: train on 60, 120, 180 configurations, test on 20 others. Repeated over 5
// splits of the collection (shuffle seeds 11-15; the ELM's hidden layer seeded with the split).
void BM_StudyElmTable2(benchmark::State& state) {
  constexpr int kSplits = 5;
  for (auto _ : state) {
    const std::vector<CollectedConfiguration>& all = collection().configurations;
    std::printf("ELM study: %zu successful configurations collected\n", all.size());
    if (all.size() < 200) {
      state.SkipWithError("fewer than 200 configurations");
      break;
    }
    // Reference without learning: the training wrists' mean offset from the contacts' centroid
    // in the hand frame, o = mean R^T (p - c), predicted as c + R o.
    auto offset_baseline = [](const std::vector<CollectedConfiguration>& c, int n) {
      Vec3 o = Vec3::Zero();
      for (int i = 0; i < n; ++i) {
        const WristSample& s = c[20 + i].sample;
        const Vec3 centroid =
            (s.contacts[0].position_m + s.contacts[1].position_m + s.contacts[2].position_m) / 3;
        o += s.orientation.conjugate() * (s.wrist_position_m - centroid);
      }
      return Vec3(o / n);
    };
    for (int n : {60, 120, 180}) {
      std::vector<double> errors, grasps;
      for (int split = 0; split < kSplits; ++split) {
        std::vector<CollectedConfiguration> c = all;
        geometry::Random rng(11 + static_cast<std::uint64_t>(split));
        for (std::size_t i = c.size(); i > 1; --i) std::swap(c[i - 1], c[rng.index(i)]);
        const Vec3 o = offset_baseline(c, n);
        double error = 0;
        int grasp = 0;
        for (int i = 0; i < 20; ++i) {
          const WristSample& t = c[i].sample;
          const Vec3 centroid =
              (t.contacts[0].position_m + t.contacts[1].position_m + t.contacts[2].position_m) / 3;
          const Vec3 p = centroid + t.orientation * o;
          error += (p - t.wrist_position_m).norm();
          grasp += still_grasps(p, t, c[i].part);
        }
        errors.push_back(error / 20);
        grasps.push_back(grasp);
      }
      std::printf(
          "offset baseline, %3d training: mean wrist error %.4f +- %.4f m, still grasp "
          "%.1f +- %.1f of 20 (%d splits)\n",
          n, mean(errors), sd(errors), mean(grasps), sd(grasps), kSplits);
      state.counters["b" + std::to_string(n) + "_error_m"] = mean(errors);
    }
    // What wrist error the fingers alone absorb: the true wrist (r = 0: a check of the test itself)
    // and the true wrist moved by r in a random direction, joints re-solved by configure_fingers.
    for (double r : {0.0, 0.0025, 0.005, 0.0105, 0.02}) {
      std::vector<double> grasps;
      geometry::Random dir_rng(21);
      for (int split = 0; split < kSplits; ++split) {
        std::vector<CollectedConfiguration> c = all;
        geometry::Random rng(11 + static_cast<std::uint64_t>(split));
        for (std::size_t i = c.size(); i > 1; --i) std::swap(c[i - 1], c[rng.index(i)]);
        int grasp = 0;
        for (int i = 0; i < 20; ++i) {
          const WristSample& t = c[i].sample;
          const Vec3 d = Vec3(dir_rng.normal(), dir_rng.normal(), dir_rng.normal()).normalized();
          grasp += still_grasps(t.wrist_position_m + r * d, t, c[i].part);
        }
        grasps.push_back(grasp);
      }
      std::printf("true wrist moved by %.4f m: still grasp %.1f +- %.1f of 20 (%d splits)\n", r,
                  mean(grasps), sd(grasps), kSplits);
    }
    // The ELM's size with 180 training configurations (centred inputs), other settings default.
    for (int hidden : {10, 20, 80, 160}) {
      std::vector<double> errors, grasps;
      for (int split = 0; split < kSplits; ++split) {
        std::vector<CollectedConfiguration> c = all;
        geometry::Random rng(11 + static_cast<std::uint64_t>(split));
        for (std::size_t i = c.size(); i > 1; --i) std::swap(c[i - 1], c[rng.index(i)]);
        std::vector<WristSample> train;
        for (int i = 0; i < 180; ++i) train.push_back(c[20 + i].sample);
        WristElmOptions eo;
        eo.hand_frame = false;  // the sweep is of the centred object-frame inputs
        eo.elm.hidden_nodes = hidden;
        eo.elm.seed = 1 + static_cast<std::uint64_t>(split);
        const WristPositionElm elm = WristPositionElm::fit(train, eo);
        double error = 0;
        int grasp = 0;
        for (int i = 0; i < 20; ++i) {
          const WristSample& t = c[i].sample;
          const Vec3 p = elm.predict(t.orientation, t.contacts);
          error += (p - t.wrist_position_m).norm();
          grasp += still_grasps(p, t, c[i].part);
        }
        errors.push_back(error / 20);
        grasps.push_back(grasp);
      }
      std::printf(
          "centred  inputs, 180 training, L = %3d: mean wrist error %.4f +- %.4f m, still "
          "grasp %.1f +- %.1f of 20 (%d splits)\n",
          hidden, mean(errors), sd(errors), mean(grasps), sd(grasps), kSplits);
    }
    struct Inputs {
      const char* name;
      const char* key;
      bool centred, hand_frame, rotation_inputs;
    };
    // Hand frame without the 9 rotation inputs is the default since issue 16; "hand fr.+R" is
    // the earlier hand-frame mode that also took them.
    for (const Inputs& in :
         {Inputs{"centred ", "c", true, false, true}, Inputs{"absolute", "a", false, false, true},
          Inputs{"hand fr.", "h", true, true, false}, Inputs{"hand fr.+R", "hr", true, true, true}}) {
      for (int n : {60, 120, 180}) {
        std::vector<double> errors, grasps;
        for (int split = 0; split < kSplits; ++split) {
          std::vector<CollectedConfiguration> c = all;
          geometry::Random rng(11 + static_cast<std::uint64_t>(split));
          for (std::size_t i = c.size(); i > 1; --i) std::swap(c[i - 1], c[rng.index(i)]);
          std::vector<WristSample> train;
          for (int i = 0; i < n; ++i) train.push_back(c[20 + i].sample);
          WristElmOptions eo;
          eo.centred = in.centred;
          eo.hand_frame = in.hand_frame;
          eo.rotation_inputs = in.rotation_inputs;
          eo.elm.seed = 1 + static_cast<std::uint64_t>(split);
          const WristPositionElm elm = WristPositionElm::fit(train, eo);
          double error = 0;
          int grasp = 0;
          for (int i = 0; i < 20; ++i) {
            const CollectedConfiguration& t = c[i];
            const Vec3 p = elm.predict(t.sample.orientation, t.sample.contacts);
            error += (p - t.sample.wrist_position_m).norm();
            grasp += still_grasps(p, t.sample, t.part);
          }
          errors.push_back(error / 20);
          grasps.push_back(grasp);
          std::printf(
              "  %s inputs, %3d training, split %d: mean wrist error %.4f m, %d of 20 still"
              " grasp\n",
              in.name, n, split, error / 20, grasp);
        }
        std::printf(
            "%s inputs, %3d training: mean wrist error %.4f +- %.4f m, still grasp %.1f +- "
            "%.1f of 20 (%d splits, mean +- sd)\n",
            in.name, n, mean(errors), sd(errors), mean(grasps), sd(grasps), kSplits);
        const std::string key = std::string(in.key) + std::to_string(n);
        state.counters[key + "_error_m"] = mean(errors);
        state.counters[key + "_grasp"] = mean(grasps);
      }
    }
  }
}
BENCHMARK(BM_StudyElmTable2)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
