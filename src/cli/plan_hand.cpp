// prehend plan-hand CLOUD_OR_MODEL [--friction MU] [--seed S] [--json OUT] [--html OUT]: seed
// 001's three-finger grasp on the graspable points: DPSO force-closure triplet, epsilon quality,
// BarrettHand pose by Eq. 7 (docs/barrett-hand.md). Lengths in metres, in the input's frame.
#include "json_util.h"
#include "model_options.h"
#include "prehend/cli/commands.h"
#include "prehend/grasp_file/grasp_file.h"  // issue 20
#include "prehend/error.h"
#include "prehend/geometry/primitives.h"
#include "prehend/geometry/random.h"
#include "prehend/geometry/sampling.h"
#include "prehend/io/html_report.h"
#include "prehend/features/normals.h"
#include "prehend/geometry/frame.h"
#include "prehend/io/read_model.h"
#include "prehend/recognize/recognize.h"
#include "prehend/recognize/scan.h"
#include "prehend/robot/completion.h"
#include "prehend/simulation/lift.h"
#include "prehend/twohand/render.h"
#include "prehend/robot/hand_mesh.h"
#include "prehend/robot/hand_model.h"
#include "prehend/robot/parallel_jaw.h"
#include "prehend/robot/plan_hand.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <fstream>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <memory>
#include <string>

namespace prehend::cli {
namespace {

using json = nlohmann::ordered_json;

struct PlanHandArgs {
  ModelArgs model;
  double friction = 0.6;
  std::uint64_t seed = 1;
  std::size_t samples = 1500;
  std::string labels;
  double tip_tolerance_m = 0.004;
  std::string hand = "bh8-280";
  bool physics = true;
  std::string recognizer;  // seed 001's pipeline: scan, categorise, segment, then plan
  std::string complete = "mirror";  // issue 16: the hidden back of the graspable part (or "none")
  double shadow_depth_m = 0.04;  // issue 16: the occlusion shadow's depth (0: no shadow)
  std::vector<double> view;  // direction from the object to the depth camera; empty: default_view
  // (a.model.up, "+y" by default as in every command: the project's frame, the catalogue's)
  std::string json_out, html_out;
  std::string hdf5_out;  // issue 20: --hdf5
  std::string png_out;   // issue 16: a picture of the object and the planned hand
};

// One label name per triangle ("handle" or "body", as `prehend synth objects` writes them).
std::vector<bool> read_handle_labels(const std::string& path, std::size_t triangles) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the labels file");
  std::vector<bool> handle;
  std::string word;
  while (in >> word) {
    if (word == "handle")
      handle.push_back(true);
    else if (word == "body")
      handle.push_back(false);
    else
      throw InputError(path, "label " + std::to_string(handle.size() + 1) + " is '" + word +
                                 "', expected 'handle' or 'body'");
  }
  if (handle.size() != triangles)
    throw InputError(path, std::to_string(handle.size()) + " labels for " +
                               std::to_string(triangles) + " triangles");
  return handle;
}

struct Input {
  std::vector<robot::Contact> graspable;
  std::vector<geometry::Vec3> cloud;
  std::string kind;
  geometry::TriangleMesh mesh;  // meshes only: the physics check's object
  robot::SupportPlane table;    // meshes only: the table under the object's lowest point (--up)
  geometry::Vec3 camera = geometry::Vec3::Zero();  // from the object towards the depth camera
  geometry::Vec3 eye = geometry::Vec3::Zero();     // the depth camera's centre (a scan only)
  json stages = json::array();  // the recogniser pipeline's stages (scan, recognise)
};

// The model's up axis (--up): gravity along -up in the physics check, the depth camera's image up.
geometry::Vec3 up_axis(const PlanHandArgs& a) { return geometry::parse_axis(a.model.up, "--up").normalized(); }

// The table the object stands on: the plane through its lowest vertex, normal up (as in the
// physics check).
robot::SupportPlane table_under(const geometry::TriangleMesh& mesh, const geometry::Vec3& up) {
  double lowest = 1e300;
  for (const auto& v : mesh.vertices) lowest = std::min(lowest, v.dot(up));
  return {up, lowest};
}

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The completion stage (--complete): the graspable part's hidden back as the mirror image of its
// visible side (a heuristic, robot/completion.h), added to the graspable points and the cloud.
// Only for a depth scan (a view axis); a cloud read from a file has no known camera.
void complete_back(const PlanHandArgs& a, const geometry::Vec3& view_axis, Input& in) {
  const auto t = std::chrono::steady_clock::now();
  if (a.complete == "none" || view_axis.squaredNorm() == 0) {
    in.stages.push_back({{"stage", "complete"}, {"ok", true}, {"seconds", since(t)}, {"method", "none"},
                         {"why", a.complete == "none" ? "--complete none" : "no camera: the cloud was read from a file"}});
    return;
  }
  robot::ShadowOptions so;
  so.depth_m = a.shadow_depth_m;
  robot::ScanCompletion done = robot::complete_scan(in.graspable, in.cloud, in.eye, view_axis, in.table, so);
  const robot::MirrorCompletion& c = done.mirror;
  const robot::OcclusionShadow& shadow = done.shadow;
  in.stages.push_back({{"stage", "complete"}, {"ok", true}, {"seconds", since(t)}, {"method", "mirror"},
                       {"heuristic", "the hidden back assumed to mirror the visible side about the plane "
                                     "perpendicular to the table and to the view's horizontal part, at the "
                                     "far silhouette"},
                       {"mirrored_points", c.mirrored}, {"plane_depth_m", c.plane_depth_m},
                       {"plane_normal", to_json(c.axis)},
                       {"graspable_points", c.graspable.size()},
                       {"shadow", {{"heuristic", "the space behind each seen point not on the graspable part, along "
                                                 "its camera ray, taken as occupied for depth_m (never below the table); "
                                                 "added to the cloud the hand must clear"},
                                   {"depth_m", a.shadow_depth_m}, {"voxel_m", so.voxel_m},
                                   {"casting_points", shadow.casting}, {"points", shadow.points.size()}}}});
  in.graspable = std::move(done.mirror.graspable);
  in.cloud = std::move(done.mirror.cloud);
}

// Seed 001's front end: the mesh seen by a virtual Kinect-like depth camera (partial, noisy),
// normals estimated from the points (turned towards the camera), the category by MKNN and the
// graspable interest points by the category's SVM and Eq. 2; then (issue 16, unless --complete
// none) the graspable component's hidden back completed by the mirror heuristic
// (robot/completion.h).
Input load_recognized(const PlanHandArgs& a) {
  const recognize::Recognizer rec = recognize::load_recognizer(a.recognizer);
  io::ReadOptions ro = read_options(a.model);
  const io::Model model = io::read_model(a.model.path, ro);
  Input in;
  geometry::Random rng(a.seed);
  auto t = std::chrono::steady_clock::now();
  geometry::PointCloud cloud;
  geometry::Vec3 view_axis = geometry::Vec3::Zero();  // camera -> object; zero: no camera
  if (model.kind == io::ModelKind::Mesh) {
    in.kind = "mesh";
    in.mesh = model.mesh;
    const geometry::Vec3 up = up_axis(a);
    in.table = table_under(model.mesh, up);
    const geometry::Vec3 dir = a.view.empty() ? recognize::default_view(up) : geometry::Vec3(a.view[0], a.view[1], a.view[2]);
    const recognize::ObjectScan scan = recognize::scan_object(model.mesh, dir, up, rng);
    recognize::require_recognisable(scan, a.model.path);
    cloud = scan.cloud;
    view_axis = -dir.normalized();
    in.camera = dir.normalized();
    in.eye = scan.eye_m;
    in.stages.push_back({{"stage", "scan"}, {"ok", true}, {"seconds", since(t)},
                         {"points", cloud.size()}, {"rays", scan.rays},
                         {"camera_eye", to_json(scan.eye_m)}, {"normals", "estimated from the points (16 neighbours)"}});
  } else {
    in.kind = "point_cloud";
    cloud = model.cloud;
    if (!cloud.has_normals()) cloud.normals = features::estimate_normals(cloud.points);
    in.stages.push_back({{"stage", "scan"}, {"ok", true}, {"seconds", since(t)},
                         {"points", cloud.size()}, {"normals", model.cloud.has_normals() ? "from the file" : "estimated from the points (16 neighbours)"}});
  }
  t = std::chrono::steady_clock::now();
  const recognize::Recognition r = recognize::recognize(rec, cloud, rng);
  const geometry::PointCloud g = recognize::graspable_points(r, cloud);
  for (std::size_t i = 0; i < g.size(); ++i) in.graspable.push_back({g.points[i], g.normals[i]});
  in.cloud = cloud.points;
  in.stages.push_back({{"stage", "recognize"}, {"ok", true}, {"seconds", since(t)},
                       {"category", r.category}, {"interest_points", r.description.keypoints.size()},
                       {"graspable_points", in.graspable.size()}});
  if (!rec.graspable.count(r.category))
    throw InputError(a.model.path, "recognised as '" + r.category +
                                       "', a category with no graspable component in " + a.recognizer);
  if (in.graspable.size() < 3)
    throw InputError(a.model.path, "no graspable component found (" + std::to_string(in.graspable.size()) +
                                       " graspable interest points of " + std::to_string(r.description.keypoints.size()) +
                                       ", category '" + r.category + "')");
  complete_back(a, view_axis, in);
  return in;
}

Input load(const PlanHandArgs& a) {
  io::ReadOptions ro = read_options(a.model);
  if (!a.labels.empty()) ro.repair = false;  // keep the file's triangle order for the labels
  const io::Model model = io::read_model(a.model.path, ro);
  Input in;
  geometry::Random rng(a.seed);
  if (model.kind == io::ModelKind::Mesh) {
    in.kind = "mesh";
    in.mesh = model.mesh;
    in.table = table_under(model.mesh, up_axis(a));
    std::vector<bool> handle;
    if (!a.labels.empty()) handle = read_handle_labels(a.labels, model.mesh.num_triangles());
    const geometry::SurfaceSamples s = geometry::sample_surface(model.mesh, a.samples, {}, rng);
    in.cloud = s.points;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (handle.empty() || handle[s.face_ids[i]]) in.graspable.push_back({s.points[i], s.normals[i]});
    }
    if (!handle.empty() && in.graspable.size() < 3)
      throw InputError(a.labels, "fewer than 3 samples fall on 'handle' triangles");
  } else {
    in.kind = "point_cloud";
    const geometry::PointCloud& c = model.cloud;
    if (!c.has_normals())
      throw InputError(a.model.path, "the point cloud has no normals (plan-hand needs them)");
    if (!a.labels.empty()) throw InputError("--labels", "applies to meshes only");
    in.cloud = c.points;
    const std::size_t n = c.size(), m = std::min(n, a.samples);
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t k = i * n / m;
      const double len = c.normals[k].norm();
      if (!(len > 0.5 && len < 2.0))
        throw InputError(a.model.path, "normal of point " + std::to_string(k) + " is not a unit vector");
      in.graspable.push_back({c.points[k], c.normals[k] / len});
    }
  }
  if (in.graspable.size() < 3)
    throw InputError(a.model.path, "fewer than 3 points to place fingertips on");
  return in;
}

// What every plan's JSON starts with, whatever the hand.
json plan_header(const PlanHandArgs& a, const Input& in, bool success) {
  json out;
  out["model"] = a.model.path;
  out["kind"] = in.kind;
  out["lengths_in"] = "m";
  out["friction"] = a.friction;
  out["seed"] = a.seed;
  out["graspable_points"] = in.graspable.size();
  out["cloud_points"] = in.cloud.size();
  out["success"] = success;
  return out;
}

// What the BarrettHand's plan refused on the way, by stage (issue 16).
json rejections_json(const robot::PlanRejections& r) {
  return {{"starts_below_table", r.starts_below_table}, {"triplets_below_table", r.triplets_below_table},
          {"configurations_checked", r.configurations}, {"palm_inside", r.palm_inside},
          {"closed_below_table", r.closed_below_table}, {"fingers_not_touching", r.fingers_not_touching},
          {"not_force_closure", r.not_force_closure}};
}

// Issue 16: how far the plan got through the checks on the scan (robot::plan_checks).
json checks_json(const robot::PlanChecks& c) {
  return {{"triplet", c.triplet}, {"configured_above_table", c.configured}, {"palm_clear", c.palm_clear},
          {"closed_above_table", c.closed_above_table}, {"three_fingers_touching", c.three_fingers_touching},
          {"closed_force_closure", c.closed_force_closure}, {"passed", c.passed}, {"of", 6}};
}

// Why the plan is not a grasp, the checks it passed and which Eq. 7 solution it is; true when
// it can be placed (palm clear, closed hand above the table).
bool add_checks(json& d, const robot::HandPlan& plan, double tolerance_m) {
  d["why_not"] = robot::failure_reason(plan, tolerance_m);
  const robot::PlanChecks checks = robot::plan_checks(plan, tolerance_m);
  d["checks"] = checks_json(checks);
  d["configuration"] = plan.configuration;  // of the triplet's Eq. 7 solutions, 0: Eq. 7's best
  return checks.closed_above_table;
}

json plan_json(const PlanHandArgs& a, const Input& in, const robot::HandPlan& p,
               const robot::PlanHandOptions& o, double seconds) {
  json out = plan_header(a, in, p.success);
  const robot::HandGeometry g = robot::forward_kinematics(o.hand.hand, p.hand.pose);
  json contacts = json::array();
  for (int k = 0; k < 3; ++k) {
    const int finger = [&] {
      for (int f = 0; f < 3; ++f)
        if (p.hand.contact_of_finger[f] == k) return f;
      return 0;
    }();
    contacts.push_back({{"index", p.triplet[k]},
                        {"position", to_json(p.contacts[k].position_m)},
                        {"normal", to_json(p.contacts[k].normal_out)},
                        {"finger", "F" + std::to_string(finger + 1)},
                        {"fingertip_error_m", p.hand.tip_errors_m[finger]}});
  }
  out["contacts"] = contacts;
  const robot::TripletCost& c = p.search.cost;
  out["triplet"] = {{"force_closure", c.closure == 0},
                    {"cost", c.total},
                    {"shape_cost_rad", c.shape},
                    {"counter_overlapping_pairs", c.counter_overlapping},
                    {"area_m2", c.area_m2},
                    {"area_range_m2", {o.search.cost.min_area_m2, o.search.cost.max_area_m2}},
                    {"longest_side_m", c.longest_side_m},
                    {"max_side_m", o.search.cost.max_side_m},
                    {"area_ok", c.area == 0}};
  out["quality"] = {{"force_closure", p.quality.force_closure},
                    {"epsilon", p.quality.epsilon},
                    {"cone_edges", o.cone_edges},
                    {"hull_facets", p.quality.facets}};
  out["dpso"] = {{"attempts", p.attempts},
                 {"iterations", p.search.iterations},
                 {"converged_iteration", p.search.converged_iteration},
                 {"evaluations", p.search.evaluations},
                 {"best_cost_per_iteration", p.search.best_cost_per_iteration}};
  const Eigen::Quaterniond& q = p.hand.pose.orientation;
  const robot::HandJoints& j = p.hand.pose.joints;
  json distal = json::array();
  for (double x : j.proximal_rad) distal.push_back(o.hand.hand.distal_ratio * x);
  json chains = json::array();
  for (const robot::FingerChain& f : g.fingers) {
    chains.push_back({to_json(f.base_m), to_json(f.knuckle_m), to_json(f.distal_m),
                      to_json(f.tip_end_m), to_json(f.fingertip_m)});
  }
  out["hand"] = {{"wrist_position", to_json(p.hand.pose.wrist_position_m)},
                 {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                 {"spread_rad", j.spread_rad},
                 {"proximal_rad", j.proximal_rad},
                 {"distal_rad", distal},
                 {"fingertip_errors_m", p.hand.tip_errors_m},
                 {"objective_m", p.hand.objective_m},
                 {"wrist_mahalanobis2", p.hand.wrist_mahalanobis2},
                 {"penetrating_points", p.hand.collisions.penetrating_points},
                 {"max_penetration_m", p.hand.collisions.max_depth_m},
                 {"success", p.hand.success},
                 {"starts", p.hand.starts},
                 {"finger_chains", chains},
                 {"rejected", rejections_json(p.rejected)},
                 {"palm_center", to_json(g.palm_center_m)},
                 {"approach", to_json(g.approach)},
                 {"palm_radius_m", o.hand.hand.palm_radius_m},
                 {"link_radius_m", o.hand.hand.link_radius_m}};
  {
    const robot::ClosedHand& closed = p.closed;
    const robot::HandGeometry cg = robot::forward_kinematics(o.hand.hand, closed.pose);
    json fingers = json::array();
    for (int k = 0; k < 3; ++k) {
      const robot::FingerClosure& f = closed.fingers[k];
      const robot::FingerChain& ch = cg.fingers[k];
      fingers.push_back({{"finger", "F" + std::to_string(k + 1)},
                         {"touched_by", robot::to_string(f.touched)},
                         {"broke_away", f.broke_away},
                         {"blocked_open", f.blocked_open},
                         {"contact_points", f.contacts.size()},
                         {"proximal_rad", closed.pose.joints.proximal_rad[k]},
                         {"distal_rad", o.hand.hand.distal_ratio * closed.pose.joints.proximal_rad[k] +
                                            closed.pose.joints.distal_extra_rad[k]},
                         {"chain", {to_json(ch.base_m), to_json(ch.knuckle_m), to_json(ch.distal_m),
                                    to_json(ch.tip_end_m), to_json(ch.fingertip_m)}}});
    }
    json points = json::array();
    for (const robot::Contact& x : closed.contacts)
      points.push_back({{"position", to_json(x.position_m)}, {"normal", to_json(x.normal_out)}});
    out["closed"] = {{"palm_clear", closed.palm_clear},
                     {"fingers_touching", closed.fingers_touching},
                     {"fingers", fingers},
                     {"contacts", points},
                     {"penetrating_points", closed.final_collisions.penetrating_points},
                     {"below_table_m", p.below_table_m < -1e299 ? json(nullptr) : json(p.below_table_m)},
                     {"max_penetration_m", closed.final_collisions.max_depth_m},
                     {"force_closure", p.closed_quality.force_closure},
                     {"epsilon", p.closed_quality.epsilon},
                     {"success", p.closed_success}};
  }
  out["tolerances_m"] = {{"fingertip", o.hand.tip_tolerance_m},
                         {"penetration", o.hand.penetration_tolerance_m}};
  out["seconds"] = seconds;
  return out;
}

json jaw_json(const PlanHandArgs& a, const Input& in, const robot::HandModel& hand,
              const robot::JawPlan& p, const robot::JawPlanOptions& o, double seconds) {
  json out = plan_header(a, in, p.success);
  out["hand_name"] = hand.name;
  out["hand_file"] = hand.file;
  out["hand_kind"] = "parallel_jaw";
  json contacts = json::array();  // none when no antipodal pair was found (nothing to report)
  for (int k = 0; k < (p.pair_found ? 2 : 0); ++k) {
    contacts.push_back({{"index", p.pair[k]},
                        {"position", to_json(p.contacts[k].position_m)},
                        {"normal", to_json(p.contacts[k].normal_out)},
                        {"finger", k == 0 ? "right" : "left"}});
  }
  out["contacts"] = contacts;
  out["pair"] = {{"found", p.pair_found},
                 {"antipodal_angle_rad", p.antipodal_angle_rad},
                 {"cone_half_angle_rad", std::atan(o.friction.mu)},
                 {"width_m", (p.contacts[1].position_m - p.contacts[0].position_m).norm()},
                 {"search", "uniform random pairs"},
                 {"evaluations", p.evaluations}};
  const Eigen::Quaterniond& q = p.pose.orientation;
  json boxes = json::array();
  for (const robot::OrientedBox& b : robot::jaw_boxes(hand.jaw, p.pose)) {
    json axes = json::array();
    for (int c = 0; c < 3; ++c) axes.push_back(to_json(geometry::Vec3(b.axes.col(c))));
    boxes.push_back({{"centre", to_json(b.centre_m)}, {"axes", axes}, {"half", to_json(b.half_m)}});
  }
  out["gripper"] = {{"wrist_position", to_json(p.pose.wrist_position_m)},
                    {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                    {"half_opening_m", p.pose.half_opening_m},
                    {"penetrating_points", p.collisions.penetrating_points},
                    {"max_penetration_m", p.collisions.max_depth_m},
                    {"below_table_m", p.below_table_m < -1e299 ? json(nullptr) : json(p.below_table_m)},
                    {"poses_tried", p.poses_tried},
                    {"rejected_by_table", {{"poses", p.poses_below_table}, {"pairs", p.pairs_below_table}}},
                    {"pairs_above_table_tried", p.pairs_above_table},
                    {"boxes", boxes}};
  out["tolerances_m"] = {{"penetration", o.penetration_tolerance_m}, {"clearance", o.clearance_m}};
  out["seconds"] = seconds;
  return out;
}

simulation::LiftOptions lift_options(const PlanHandArgs& a) {
  simulation::LiftOptions o;
  o.friction = a.friction;
  o.seed = a.seed;
  o.up = up_axis(a);
  return o;
}

// The physics stage: ran only for a mesh input and a grasp that touches the object.
template <class Lift>
json physics_stage(const PlanHandArgs& a, const Input& in, bool grasp_ok, const std::string& why_not,
                   Lift lift) {
  if (!a.physics) return {{"ran", false}, {"why", "--physics false"}};
  if (in.kind != "mesh")
    return {{"ran", false}, {"why", "the input is a point cloud: the check needs the object's mesh"}};
  if (!grasp_ok) return {{"ran", false}, {"why", why_not}};
  const auto start = std::chrono::steady_clock::now();
  const simulation::LiftResult r = lift();
  const simulation::LiftOptions o = lift_options(a);
  return {{"ran", true},
          {"engine", "MuJoCo"},
          {"held", r.held},
          {"object_rise_m", r.object_rise_m},
          {"offset_change_m", r.offset_change_m},
          {"hold_drift_m", r.hold_drift_m},
          {"turned_deg", r.turned_deg},
          {"contacts_at_end", r.contacts_at_end},
          {"table_contacts_at_end", r.table_contacts_at_end},
          {"start_penetration_m", r.start_penetration_m},
          {"problem", r.problem},
          {"lift_m", o.lift_m},
          {"hold_s", o.hold_s},
          {"object_mass_kg", o.object_mass_kg},
          {"convex_pieces", o.convex_pieces},
          {"peak_contacts", r.peak_contacts},
          {"contact_buffer", r.contact_buffer},
          {"contacts_dropped", r.contacts_dropped},
          {"simulated_s", r.simulated_s},
          {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
}

void print_physics(const json& d) {
  const auto& p = d["physics"];
  if (!p["ran"].get<bool>()) {
    std::cout << "physics     not run: " << p["why"].get<std::string>() << "\n";
    return;
  }
  std::printf("physics     %s (MuJoCo: lift %.2f m, hold %.1f s; object rose %.3f m, moved %.3f m in the hand)%s%s\n",
              p["held"].get<bool>() ? "held" : "NOT held", p["lift_m"].get<double>(),
              p["hold_s"].get<double>(), p["object_rise_m"].get<double>(),
              p["offset_change_m"].get<double>(), p["held"].get<bool>() ? "" : ": ",
              p["problem"].get<std::string>().c_str());
}

// "success     yes", or "success     no: " and the first failed stage in one line.
void print_success(const json& d) {
  const bool ok = d["success"].get<bool>();
  std::cout << "success     " << (ok ? "yes" : "no");
  if (!ok && !d.value("why_not", std::string()).empty()) std::cout << ": " << d["why_not"].get<std::string>();
  std::cout << "\n";
}

void print_jaw_summary(const json& d) {
  std::cout << "model       " << d["model"].get<std::string>() << " (" << d["graspable_points"]
            << " graspable of " << d["cloud_points"] << " points)\n";
  std::cout << "hand        " << d["hand_name"].get<std::string>() << " (parallel jaw)\n";
  for (const auto& c : d["contacts"]) {
    const auto& p = c["position"];
    std::printf("contact %-5s %.4f %.4f %.4f m\n", c["finger"].get<std::string>().c_str(),
                p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  }
  std::printf("pair        %s, antipodal angle %.1f deg (cone %.1f deg), width %.4f m\n",
              d["pair"]["found"].get<bool>() ? "antipodal" : "none antipodal within the stroke",
              d["pair"]["antipodal_angle_rad"].get<double>() * 180 / std::numbers::pi,
              d["pair"]["cone_half_angle_rad"].get<double>() * 180 / std::numbers::pi,
              d["pair"]["width_m"].get<double>());
  const auto& g = d["gripper"];
  const auto& w = g["wrist_position"];
  const auto& q = g["orientation_wxyz"];
  std::printf("wrist       %.4f %.4f %.4f m   quaternion (w x y z) %.4f %.4f %.4f %.4f\n",
              w[0].get<double>(), w[1].get<double>(), w[2].get<double>(), q[0].get<double>(),
              q[1].get<double>(), q[2].get<double>(), q[3].get<double>());
  std::printf("opening     %.4f m per pad, %d cloud points inside the gripper\n",
              g["half_opening_m"].get<double>(), g["penetrating_points"].get<int>());
  print_success(d);
}

void print_summary(const json& d) {
  std::cout << "model       " << d["model"].get<std::string>() << " (" << d["graspable_points"]
            << " graspable of " << d["cloud_points"] << " points)\n";
  for (const auto& c : d["contacts"]) {
    const auto& p = c["position"];
    std::printf("contact %s  %.4f %.4f %.4f m   fingertip error %.4f m\n",
                c["finger"].get<std::string>().c_str(), p[0].get<double>(), p[1].get<double>(),
                p[2].get<double>(), c["fingertip_error_m"].get<double>());
  }
  std::printf("closure     %s (seed's test), epsilon %.4f (Qhull, %d cone edges)\n",
              d["triplet"]["force_closure"].get<bool>() ? "yes" : "no",
              d["quality"]["epsilon"].get<double>(), d["quality"]["cone_edges"].get<int>());
  const auto& h = d["hand"];
  const auto& w = h["wrist_position"];
  const auto& q = h["orientation_wxyz"];
  std::printf("wrist       %.4f %.4f %.4f m   quaternion (w x y z) %.4f %.4f %.4f %.4f\n",
              w[0].get<double>(), w[1].get<double>(), w[2].get<double>(), q[0].get<double>(),
              q[1].get<double>(), q[2].get<double>(), q[3].get<double>());
  const auto& cl = d["closed"];
  std::string by;
  for (const auto& f : cl["fingers"]) by += (by.empty() ? "" : ", ") + f["touched_by"].get<std::string>();
  std::printf("closed      %d of 3 fingers touching (%s), palm %s, epsilon %.4f on the real contacts\n",
              cl["fingers_touching"].get<int>(), by.c_str(),
              cl["palm_clear"].get<bool>() ? "clear" : "in the object", cl["epsilon"].get<double>());
  const auto& pr = h["proximal_rad"];
  std::printf("joints      spread %.1f deg, proximal %.1f %.1f %.1f deg\n",
              h["spread_rad"].get<double>() * 180 / std::numbers::pi, pr[0].get<double>() * 180 / std::numbers::pi,
              pr[1].get<double>() * 180 / std::numbers::pi, pr[2].get<double>() * 180 / std::numbers::pi);
  print_success(d);
}

// --png: the object's mesh and the planned hand (the pose where the plan ended, also a failed
// one) by the offscreen renderer of `predict` (twohand/render.h), turned so that --up is up in
// the picture and seen from the depth camera (or the renderer's default direction).
void write_picture(const PlanHandArgs& a, const Input& in, const geometry::TriangleMesh& hand_shape) {
  if (a.png_out.empty()) return;
  const Eigen::Matrix3d turn =
      Eigen::Quaterniond::FromTwoVectors(up_axis(a), geometry::Vec3::UnitY()).toRotationMatrix();
  geometry::TriangleMesh scene = in.mesh;
  geometry::append(scene, hand_shape);
  for (geometry::Vec3& v : scene.vertices) v = turn * v;
  twohand::RenderOptions ro;
  ro.width_px = 640;  // small enough for a page of pictures (docs/barrett-hand.md)
  ro.height_px = 480;
  if (in.camera.squaredNorm() > 0) ro.view_from = turn * in.camera;
  twohand::write_png(a.png_out, twohand::render_grasps(scene, {}, ro));
}

// The command's work, after the options are parsed: validate, load, plan, check in physics,
// write and print.
// The numeric options, before any work.
void check_options(const PlanHandArgs& a) {
  if (!(std::isfinite(a.friction) && a.friction >= 0 && a.friction <= 10))
    throw InputError("--friction", "must be a number in [0, 10]");
  if (!(std::isfinite(a.tip_tolerance_m) && a.tip_tolerance_m > 0 && a.tip_tolerance_m < 1))
    throw InputError("--tip-tolerance", "must be a length in (0, 1) metres");
  (void)up_axis(a);  // a bad --up is an InputError before any work
}

void run_plan_hand(const PlanHandArgs& a) {
  check_options(a);
  const auto start = std::chrono::steady_clock::now();
  if (!a.recognizer.empty() && !a.labels.empty())
    throw InputError("--labels", "not with --recognizer (the recogniser finds the graspable points)");
  const robot::HandModel hand = robot::load_hand(a.hand);
  if (hand.kind == robot::HandKind::kParallelJaw && !a.html_out.empty())
    throw InputError("--html", "the 3-D view draws the BarrettHand only (not '" + hand.name + "')");
  const Input in = a.recognizer.empty() ? load(a) : load_recognized(a);
  if (!a.png_out.empty() && in.kind != "mesh")
    throw InputError("--png", "draws a mesh input only (the object is a point cloud here)");
  const auto plan_start = std::chrono::steady_clock::now();
  json d;
  if (hand.kind == robot::HandKind::kParallelJaw) {
    robot::JawPlanOptions jo;
    jo.friction.mu = a.friction;
    jo.seed = a.seed;
    jo.table = in.table;
    const robot::JawPlan plan = robot::plan_parallel_jaw(in.graspable, in.cloud, hand.jaw, jo);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    d = jaw_json(a, in, hand, plan, jo, seconds);
    d["why_not"] = robot::failure_reason(plan);
    d["physics"] = physics_stage(a, in, plan.success, d["why_not"].get<std::string>(), [&] {
      return simulation::lift_parallel_jaw(in.mesh, hand.jaw, plan.pose, lift_options(a));
    });
    // The gripper only where a pose was placed (every pair refused by the table: none, pose = default).
    write_picture(a, in, plan.pair_found && plan.poses_tried > 0 ? robot::jaw_mesh(hand.jaw, plan.pose) : geometry::TriangleMesh{});
  } else {
    robot::PlanHandOptions o;
    o.friction.mu = a.friction;
    o.search.seed = a.seed;
    o.hand.tip_tolerance_m = a.tip_tolerance_m;
    o.hand.hand = hand.barrett;
    o.table = in.table;
    o = robot::resolved(o);
    const robot::HandPlan plan = robot::plan_hand(in.graspable, in.cloud, o);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    d = plan_json(a, in, plan, o, seconds);
    d["hand_name"] = hand.name;
    d["hand_file"] = hand.file;
    d["hand_kind"] = "three_finger";
    // The physics check is the judge: it runs on every closed hand that is placeable (a
    // triplet, the palm clear, above the table), also when the closed grasp is not in force
    // closure on the cloud: on a partial scan the fingers closing behind the object touch
    // nothing the camera saw, while the mesh in the simulator is there.
    const bool placeable = add_checks(d, plan, o.hand.penetration_tolerance_m);
    d["physics"] = physics_stage(a, in, placeable, d["why_not"].get<std::string>(), [&] {
      return simulation::lift_barrett(in.mesh, o.hand.hand, plan.closed.pose, lift_options(a));
    });
    write_picture(a, in, plan.search.found() && plan.hand.starts > 0 ? robot::hand_mesh(o.hand.hand, plan.closed.pose)
                                                                       : geometry::TriangleMesh{});
  }
  const double plan_seconds = d["seconds"].get<double>() - std::chrono::duration<double>(plan_start - start).count();
  if (!a.recognizer.empty()) {
    // Every stage's result and time (the recogniser's stages, then planning and physics).
    json stages = in.stages;
    stages.push_back({{"stage", "plan"}, {"ok", d["success"]}, {"seconds", plan_seconds},
                      {"why", d["why_not"]}});
    stages.push_back({{"stage", "physics"}, {"ok", d["physics"].value("held", false)},
                      {"seconds", d["physics"].value("seconds", 0.0)},
                      {"why", d["physics"].value("why", d["physics"].value("problem", std::string()))}});
    d["stages"] = stages;
    d["graspable_from"] = "recogniser: " + a.recognizer;
  }
  // issue 20 (docs/grasp-poses.md): the wrist pose and joint values, and the HDF5 grasp file
  grasp_file::add_robot_pose_fields(d);
  if (!a.hdf5_out.empty()) grasp_file::write_robot_hdf5(a.hdf5_out, d);
  if (!a.json_out.empty()) {
    if (a.json_out == "-") {
      std::cout << d.dump(2) << "\n";
    } else {
      std::ofstream f(a.json_out);
      if (!f) throw InputError(a.json_out, "cannot write the JSON file");
      f << d.dump(2) << "\n";
    }
  }
  if (!a.html_out.empty()) {
    json view = d;
    json pts = json::array(), flags = json::array();
    const std::size_t n = in.cloud.size(), m = std::min<std::size_t>(n, 6000);
    for (std::size_t i = 0; i < m; ++i) pts.push_back(to_json(in.cloud[i * n / m]));
    json graspable = json::array();
    const std::size_t gn = in.graspable.size(), gm = std::min<std::size_t>(gn, 3000);
    for (std::size_t i = 0; i < gm; ++i) graspable.push_back(to_json(in.graspable[i * gn / gm].position_m));
    view["cloud"] = pts;
    view["graspable"] = graspable;
    io::write_html_report(a.html_out, "prehend plan-hand: " + a.model.path, "plan_hand", view);
  }
  if (a.json_out != "-") {
    if (hand.kind == robot::HandKind::kParallelJaw)
      print_jaw_summary(d);
    else
      print_summary(d);
    print_physics(d);
  }
}

}  // namespace

void add_plan_hand_command(CLI::App& app) {
  auto a = std::make_shared<PlanHandArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plan-hand", "three-finger BarrettHand grasp: force-closure triplet and hand pose (seed 001)");
  // Issue 18 (cli helper): MODEL, --unit, --deflection from the shared group (model_options.h).
  add_model_file_options(*cmd, a->model, "point cloud with normals (PLY, PCD, XYZ) or model (STEP, STL, OBJ, ...)");
  // issue 16 (robot): the physics check's gravity (along -up), the table under the object and
  // the depth camera's image up come from the model's up axis.
  add_up_option(*cmd, a->model);
  cmd->add_option("--friction", a->friction, "Coulomb friction coefficient mu")->capture_default_str();
  cmd->add_option("--seed", a->seed, "random seed (surface samples, DPSO)")->capture_default_str();
  cmd->add_option("--samples", a->samples, "surface samples of a mesh / points used of a cloud")
      ->check(CLI::Range(std::size_t{3}, std::size_t{1000000}))
      ->capture_default_str();
  cmd->add_option("--labels", a->labels,
                  "per-triangle labels (handle/body, as prehend synth objects writes): "
                  "fingertips only on handle triangles");
  cmd->add_option("--tip-tolerance", a->tip_tolerance_m,
                  "success: fingertip-to-contact distance at most this, metres")
      ->capture_default_str();
  cmd->add_option("--hand", a->hand,
                  "hand: a bundled name (bh8-280, franka-hand) or a URDF file (docs/barrett-hand.md)")
      ->capture_default_str();
  cmd->add_option("--recognizer", a->recognizer,
                  "seed 001's whole pipeline: a mesh is seen by the virtual depth camera, the cloud "
                  "categorised and segmented with this model (prehend train-recognizer), the hand "
                  "planned on the graspable points");
  cmd->add_option("--shadow-depth", a->shadow_depth_m,
                  "with --complete mirror: how deep (m) the unseen space behind each seen point off the "
                  "graspable part counts as occupied for the hand's collision checks (a heuristic; 0: off)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--complete", a->complete,
                  "with --recognizer on a mesh: 'mirror' completes the graspable part's hidden back as "
                  "the mirror image of its visible side (a heuristic, docs/barrett-hand.md), 'none' plans on "
                  "the visible points alone")
      ->check(CLI::IsMember({"mirror", "none"}))
      ->capture_default_str();
  cmd->add_option("--view", a->view,
                  "direction from the object to the depth camera (x y z; default: from the front, 35 "
                  "degrees above the horizon)")
      ->expected(3);
  cmd->add_option("--physics", a->physics,
                  "check the grasp in MuJoCo: close, lift 10 cm, hold 2 s (meshes only; z is up)")
      ->capture_default_str();
  cmd->add_option("--json", a->json_out, "write the plan as JSON to this file ('-': stdout)");
  cmd->add_option("--html", a->html_out, "write a 3-D view of hand and object (one HTML file)");
  cmd->add_option("--png", a->png_out,
                  "write a picture of the object and the planned hand (PNG; mesh inputs; --up is up)");
  cmd->add_option("--hdf5", a->hdf5_out, "write the grasp's wrist pose and joints as an HDF5 grasp file");  // issue 20
  cmd->callback([a] { run_plan_hand(*a); });
}

}  // namespace prehend::cli
