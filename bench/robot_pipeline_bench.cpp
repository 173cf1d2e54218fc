// Issue 16's speed goal for seed 001's whole robot pipeline before physics: on a 20,000-point
// depth cloud of a held-out catalogue object, normals estimated from the points, recognition
// (modified SHOT at the recogniser's interest points, MKNN, the category's SVM, Eq. 2), the
// graspable points, the mirror completion of their hidden back (robot/completion.h), and the
// plan: the BH8-280 (PSO triplet, Eq. 7, fingers closed until contact, Ferrari-Canny epsilon;
// arg 0) or the Franka Hand (antipodal pair and a collision-free pose; arg 1). The recogniser is
// trained once, outside the timing, on 3 partial views each of the first 24 objects of the
// synthetic catalogue (seed 1); the object is that catalogue's mug or hammer seen from another
// view: a speed bench, not an accuracy figure (with held-out objects of the seed-2 catalogue
// this small recogniser took the mug for a tote and the hammer for a pipe, and the plan never
// ran). Everything is synthetic. Process CPU time is measured next to wall time (SHOT and
// the normals use all cores). docs/barrett-hand.md, "Speed".
#include "prehend/features/depth_camera.h"
#include "prehend/features/normals.h"
#include "prehend/geometry/random.h"
#include "prehend/recognize/recognize.h"
#include "prehend/recognize/scan.h"
#include "prehend/robot/completion.h"
#include "prehend/robot/hand_model.h"
#include "prehend/robot/parallel_jaw.h"
#include "prehend/robot/plan_hand.h"
#include "prehend/synth/catalogue.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

using namespace prehend;
using geometry::Vec3;

namespace {

constexpr std::size_t kCloudPoints = 20000;

recognize::CatalogueObject catalogue_object(const synth::SynthObject& o) {
  recognize::CatalogueObject c;
  c.name = o.spec.name;
  c.family = o.spec.family;
  c.mesh = o.mesh;
  for (synth::PartLabel l : o.labels) c.graspable.push_back(l == synth::PartLabel::Handle ? 1 : 0);
  return c;
}

// The recogniser of scripts/robot-e2e-study at a smaller scale: 400 interest points, partial
// clouds of 3,000 points with estimated normals, one view per object all round.
const recognize::Recognizer& recognizer() {
  static const recognize::Recognizer r = [] {
    synth::CatalogueOptions co;
    co.count = 24;
    std::vector<recognize::TrainingObject> train;
    geometry::Random rng(1);
    recognize::CloudOptions cloud;
    cloud.points = 3000;
    cloud.partial = true;
    cloud.azimuth_range_rad = 3.14159265358979323846;
    cloud.estimate_normals = true;
    for (const synth::ObjectSpec& spec : synth::draw_catalogue(co)) {
      const recognize::CatalogueObject object = catalogue_object(synth::build_object(spec));
      for (int view = 0; view < 3; ++view) train.push_back(recognize::make_cloud(object, cloud, rng));
    }
    recognize::TrainOptions to;
    to.describe.interest_points = 400;
    return recognize::train_recognizer(train, to);
  }();
  return r;
}

// A catalogue object (seed 1) and its 20,000-point cloud: the Kinect v1 noise model from
// the default view at 0.55 m, at 2.5 times Kinect v1's resolution (1600 x 1200: at 640 x 480 a mug
// gives fewer than 20,000 returns, the hammer at 1280 x 960 too), every k-th point.
struct Scene {
  std::string name;
  std::vector<Vec3> points;
  Vec3 eye = Vec3::Zero(), view_axis = Vec3::Zero();
  robot::SupportPlane table;
};

const Scene& scene(const std::string& family) {
  static std::vector<Scene> scenes;
  for (const Scene& s : scenes)
    if (s.name.rfind(family, 0) == 0) return s;
  synth::CatalogueOptions co;
  co.count = 24;
  for (const synth::ObjectSpec& spec : synth::draw_catalogue(co)) {
    if (spec.family != family) continue;
    const synth::SynthObject o = synth::build_object(spec);
    Vec3 lo = o.mesh.vertices[0], hi = lo;
    for (const Vec3& v : o.mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    features::DepthCameraOptions cam = features::DepthCameraOptions::kinect_v1();
    cam.target_m = 0.5 * (lo + hi);
    cam.eye_m = cam.target_m + 0.55 * recognize::default_view(Vec3::UnitY());
    cam.width_px = 1600;
    cam.height_px = 1200;
    geometry::Random rng(5);
    const features::DepthScan scan = features::depth_scan(o.mesh, cam, rng);
    Scene s;
    s.name = spec.name;
    s.eye = cam.eye_m;
    s.view_axis = (cam.target_m - cam.eye_m).normalized();
    s.table = {Vec3::UnitY(), lo.y()};
    const std::size_t n = scan.cloud.size();
    for (std::size_t i = 0; i < kCloudPoints && n >= kCloudPoints; ++i) s.points.push_back(scan.cloud.points[i * n / kCloudPoints]);
    std::printf("%s: the depth camera sees %zu points, %zu used\n", spec.name.c_str(), n, s.points.size());
    std::fflush(stdout);
    if (s.points.empty()) throw std::runtime_error(spec.name + ": fewer than 20,000 points seen");
    scenes.push_back(std::move(s));
    return scenes.back();
  }
  throw std::runtime_error("no " + family + " among the catalogue's first 24 objects");
}

// Normals, recognition, graspable points and their completion: what both hands plan on.
struct Front {
  std::vector<robot::Contact> graspable;
  std::vector<Vec3> cloud;
  std::string category;
};

Front front_end(const Scene& s, geometry::Random& rng) {
  geometry::PointCloud cloud;
  cloud.points = s.points;
  cloud.normals = features::estimate_normals(cloud.points);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.normals[i].dot(s.eye - cloud.points[i]) < 0) cloud.normals[i] = -cloud.normals[i];
  const recognize::Recognition r = recognize::recognize(recognizer(), cloud, rng);
  const geometry::PointCloud g = recognize::graspable_points(r, cloud);
  std::vector<robot::Contact> visible;
  for (std::size_t i = 0; i < g.size(); ++i) visible.push_back({g.points[i], g.normals[i]});
  // plan-hand's completion stage: the occlusion shadow (--shadow-depth 0.04) and the mirror.
  robot::ScanCompletion c = robot::complete_scan(visible, cloud.points, s.eye, s.view_axis, s.table);
  return {std::move(c.mirror.graspable), std::move(c.mirror.cloud), r.category};
}

void BM_PipelineBeforePhysics(benchmark::State& state) {
  const bool gripper = state.range(1) == 1;
  const Scene& s = scene(state.range(0) == 0 ? "mug" : "hammer");
  const robot::HandModel hand = robot::load_hand(gripper ? "franka-hand" : "bh8-280");
  (void)recognizer();
  long runs = 0, success = 0, graspable = 0;
  std::string category;
  for (auto _ : state) {
    geometry::Random rng(1 + static_cast<std::uint64_t>(runs));
    const Front f = front_end(s, rng);
    category = f.category;
    graspable += static_cast<long>(f.graspable.size());
    bool ok = false;
    if (f.graspable.size() >= 3 && gripper) {
      robot::JawPlanOptions o;
      o.table = s.table;
      ok = robot::plan_parallel_jaw(f.graspable, f.cloud, hand.jaw, o).success;
    } else if (f.graspable.size() >= 3) {
      robot::PlanHandOptions o;
      o.hand.hand = hand.barrett;
      o.table = s.table;
      o.search.seed = 1 + static_cast<std::uint64_t>(runs);
      ok = robot::plan_hand(f.graspable, f.cloud, robot::resolved(o)).success;
    }
    success += ok;
    ++runs;
  }
  state.counters["cloud_points"] = static_cast<double>(s.points.size());
  state.counters["graspable"] = static_cast<double>(graspable) / static_cast<double>(runs);
  state.counters["plan_success"] = static_cast<double>(success) / static_cast<double>(runs);
  state.SetLabel(s.name + " as " + category + (gripper ? ", franka-hand" : ", bh8-280"));
}
BENCHMARK(BM_PipelineBeforePhysics)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
