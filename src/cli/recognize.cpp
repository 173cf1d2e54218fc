// Seed 001 part 1 on the command line: train-recognizer, categorize, segment and the Table 1
// protocol (evaluate-recognition). docs/recognition.md.
#include "json_util.h"
#include "model_options.h"
#include "prehend/cli/commands.h"
#include "prehend/error.h"
#include "prehend/io/read_model.h"
#include "prehend/io/write_mesh.h"
#include "prehend/geometry/frame.h"
#include "prehend/recognize/recognize.h"
#include "prehend/recognize/scan.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>

namespace prehend::cli {
namespace {

using json = nlohmann::ordered_json;

struct CloudArgs {
  ModelArgs model;
  std::size_t points = 5000;  // a mesh is sampled to this many points
  std::vector<double> view;   // given: a mesh is seen by the virtual depth camera from here
  std::uint64_t seed = 1;
  unsigned threads = 0;
};

void add_cloud_options(CLI::App& cmd, CloudArgs& a) {
  add_model_options(cmd, a.model);
  cmd.add_option("--points", a.points, "points sampled from a mesh (default 5000)")->check(CLI::Range(10, 10000000));
  cmd.add_option("--view", a.view,
                 "a mesh is seen by the virtual depth camera from this direction (x y z, object to "
                 "camera; --up is the image's up), normals estimated from the points, as plan-hand "
                 "--recognizer sees it, instead of being sampled all over")
      ->expected(3);
  add_seed_option(cmd, a.seed, "random seed (sampling and interest points)");  // issue 18: shared group
  add_threads_option(cmd, a.threads, "SHOT threads (0: all cores)");
}

// The model as a cloud with normals (metres, the file's frame): a mesh is sampled.
geometry::PointCloud read_cloud(const CloudArgs& a, geometry::Random& rng) {
  const io::Model m = io::read_model(a.model.path, read_options(a.model));
  if (m.kind == io::ModelKind::PointCloud) {
    if (!a.view.empty()) throw InputError("--view", "needs a mesh to scan, not a point cloud");
    if (!m.cloud.has_normals()) throw InputError(a.model.path, "point cloud has no normals (SHOT needs them)");
    return m.cloud;
  }
  if (a.view.empty()) return recognize::sample_cloud(m.mesh, a.points, rng).cloud;
  // As plan-hand --recognizer: the same camera, seed order and minimum.
  const geometry::Vec3 up = geometry::parse_axis(a.model.up, "--up").normalized();
  const recognize::ObjectScan scan =
      recognize::scan_object(m.mesh, geometry::Vec3(a.view[0], a.view[1], a.view[2]), up, rng);
  recognize::require_recognisable(scan, a.model.path);
  return scan.cloud;
}

// Through the commands' one writer, so `--json -` is stdout as everywhere else (docs/cli.md).
void write_json(const json& j, const std::string& path) { write_output(path, j.dump(1) + "\n"); }

json votes_json(const std::map<std::string, int>& votes) {
  json v = json::object();
  for (const auto& [c, n] : votes) v[c] = n;
  return v;
}

// train-recognizer
void add_train_recognizer(CLI::App& app) {
  auto* cmd = app.add_subcommand("train-recognizer",
                                 "train seed 001's MKNN categoriser and graspable-point SVMs on a synth catalogue");
  struct Args {
    std::string objects, out;
    recognize::TrainOptions train;
    recognize::CloudOptions cloud;
    int views = 1;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--objects", a->objects, "folder written by prehend synth objects")->required();
  add_output_option(*cmd, "--out", a->out, "model file to write", false)->required();
  cmd->add_option("--k", a->train.k, "neighbours per kNN (default 3)")->check(CLI::PositiveNumber);
  cmd->add_option("--interest-points", a->train.describe.interest_points, "interest points per object (2000)")
      ->check(CLI::Range(2, 100000));
  cmd->add_option("--points", a->cloud.points, "points per cloud (5000)")->check(CLI::Range(10, 10000000));
  cmd->add_flag("--partial", a->cloud.partial, "train on virtual depth-camera views instead of complete clouds");
  cmd->add_option("--views", a->views,
                  "with --partial: this many views per object, from all round (azimuth 360 deg), "
                  "normals estimated from the points as plan-hand --recognizer does (default 1: one "
                  "view from the front half, the mesh's normals)")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--median-radius", a->train.median_radius_rel, "Eq. 2 radius x the cloud's diameter (0.05)")
      ->check(CLI::PositiveNumber);
  add_seed_option(*cmd, a->train.seed, "random seed");  // issue 18: shared group
  cmd->callback([a] {
    const auto catalogue = recognize::read_catalogue(a->objects);
    geometry::Random rng(a->train.seed);
    std::vector<recognize::TrainingObject> objects;
    if (a->views > 1 && !a->cloud.partial) throw InputError("--views", "needs --partial");
    recognize::CloudOptions cloud = a->cloud;
    if (a->views > 1) cloud.azimuth_range_rad = std::numbers::pi, cloud.estimate_normals = true;
    for (const auto& o : catalogue)
      for (int v = 0; v < a->views; ++v) objects.push_back(recognize::make_cloud(o, cloud, rng));
    const auto rec = recognize::train_recognizer(objects, a->train);
    recognize::save_recognizer(a->out, rec, {{"objects", objects.size()}});
    std::cout << "trained on " << objects.size() << " objects, " << rec.graspable.size()
              << " categories with graspable parts; wrote " << a->out << "\n";
  });
}

// categorize
void add_categorize(CLI::App& app) {
  auto* cmd = app.add_subcommand("categorize", "the category of an object by seed 001's multiple kNN");
  struct Args {
    CloudArgs cloud;
    std::string recognizer, json_out;
  };
  auto a = std::make_shared<Args>();
  add_cloud_options(*cmd, a->cloud);
  cmd->add_option("--recognizer", a->recognizer, "model file from prehend train-recognizer")->required();
  add_output_option(*cmd, "--json", a->json_out, "write the result as JSON");
  cmd->callback([a] {
    recognize::Recognizer rec = recognize::load_recognizer(a->recognizer);
    rec.describe.threads = a->cloud.threads;
    geometry::Random rng(a->cloud.seed);
    const auto cloud = read_cloud(a->cloud, rng);
    const auto d = recognize::describe(cloud, rec.describe, rng);
    const auto p = rec.mknn.predict(d.signature);
    if (!stdout_taken({a->json_out}))
      std::cout << a->cloud.model.path << ": " << p.category << " (" << p.votes.at(p.category) << " of "
              << 15 * rec.mknn.k() << " votes)\n";
    if (!a->json_out.empty())
      write_json({{"model", a->cloud.model.path}, {"category", p.category}, {"votes", votes_json(p.votes)},
                  {"diameter_m", d.diameter_m}, {"interest_points", d.keypoints.size()},
                  {"valid_interest_points", d.shot.num_valid()}, {"cloud_points", cloud.size()},
                  {"cloud", a->cloud.view.empty() ? "sampled" : "depth view, normals estimated"}},
                 a->json_out);
  });
}

// segment --category: the category's SVM and Eq. 2 without categorising.
recognize::Recognition recognize_as(const recognize::Recognizer& rec, const std::string& category,
                                    const geometry::PointCloud& cloud, geometry::Random& rng) {
  recognize::Recognition r;
  r.description = recognize::describe(cloud, rec.describe, rng);
  r.category = category;
  const auto& d = r.description;
  geometry::RowMatrix X(static_cast<Eigen::Index>(d.keypoints.size()), d.shot.descriptors.cols());
  X = d.shot.descriptors;
  r.raw = rec.graspable.at(category).predict(X);
  std::vector<geometry::Vec3> pts;
  for (std::size_t i : d.keypoints) pts.push_back(cloud.points[i]);
  for (std::size_t i = 0; i < r.raw.size(); ++i)
    if (!d.shot.valid[i]) r.raw[i] = 0;
  r.filtered = recognize::median_filter(pts, r.raw, rec.median_radius_rel * d.diameter_m);
  return r;
}

// segment
void add_segment(CLI::App& app) {
  auto* cmd = app.add_subcommand("segment", "per-point graspable labels (seed 001 SVM + Eq. 2 median filter)");
  struct Args {
    CloudArgs cloud;
    std::string recognizer, out, html, json_out, category;
    double median_radius_rel = 0;
  };
  auto a = std::make_shared<Args>();
  add_cloud_options(*cmd, a->cloud);
  cmd->add_option("--recognizer", a->recognizer, "model file from prehend train-recognizer")->required();
  add_output_option(*cmd, "--out", a->out, "coloured PLY of the interest points (red: graspable)", false)
      ->required();
  add_output_option(*cmd, "--html", a->html, "interactive 3-D view");
  add_output_option(*cmd, "--json", a->json_out, "labels as JSON");
  cmd->add_option("--category", a->category, "skip categorisation: use this category's SVM");
  cmd->add_option("--median-radius", a->median_radius_rel, "Eq. 2 radius x diameter (default: the model's)")
      ->check(CLI::PositiveNumber);
  cmd->callback([a] {
    recognize::Recognizer rec = recognize::load_recognizer(a->recognizer);
    rec.describe.threads = a->cloud.threads;
    if (a->median_radius_rel > 0) rec.median_radius_rel = a->median_radius_rel;
    geometry::Random rng(a->cloud.seed);
    const auto cloud = read_cloud(a->cloud, rng);
    if (!a->category.empty() && !rec.graspable.count(a->category))
      throw InputError("--category", "the recogniser has no graspable model for \"" + a->category + "\"");
    recognize::Recognition r;
    if (a->category.empty()) {
      r = recognize::recognize(rec, cloud, rng);
    } else {
      r = recognize_as(rec, a->category, cloud, rng);  // the category forced
    }
    const auto& d = r.description;
    geometry::PointCloud out;
    std::vector<std::uint8_t> rgb;
    std::size_t graspable = 0;
    json points = json::array();
    for (std::size_t i = 0; i < d.keypoints.size(); ++i) {
      out.points.push_back(cloud.points[d.keypoints[i]]);
      out.normals.push_back(cloud.normals[d.keypoints[i]]);
      const bool g = !r.filtered.empty() && r.filtered[i] != 0;
      graspable += g;
      rgb.insert(rgb.end(), g ? std::initializer_list<std::uint8_t>{220, 40, 40}
                              : std::initializer_list<std::uint8_t>{170, 170, 170});
      points.push_back({to_json(cloud.points[d.keypoints[i]]), g ? 1 : 0, r.raw.empty() ? 0 : r.raw[i]});
    }
    io::write_ply_points(out, rgb, a->out);
    if (!stdout_taken({a->json_out, a->html}))
      std::cout << a->cloud.model.path << ": " << r.category << ", " << graspable << " of " << d.keypoints.size()
              << " interest points graspable"
              << (rec.graspable.count(r.category) ? "" : " (the category has no graspable model)") << "; wrote "
              << a->out << "\n";
    const json result{{"model", a->cloud.model.path}, {"category", r.category}, {"votes", votes_json(r.votes)},
                      {"graspable_points", graspable}, {"interest_points", d.keypoints.size()},
                      {"cloud_points", cloud.size()},
                      {"cloud", a->cloud.view.empty() ? "sampled" : "depth view, normals estimated"},
                      {"points", points}, {"columns", {"position_m", "graspable", "svm_raw"}}};
    if (!a->json_out.empty()) write_json(result, a->json_out);
    if (!a->html.empty())
      write_html_output(a->html, "Prehend segment: " + a->cloud.model.path, "segment",
                        nlohmann::json::parse(result.dump()));
  });
}

// evaluate-recognition (seed 001 Table 1)
void add_evaluate_recognition(CLI::App& app) {
  auto* cmd = app.add_subcommand("evaluate-recognition", "seed 001's Table 1 protocol on a synth catalogue");
  auto o = std::make_shared<recognize::ProtocolOptions>();
  auto dir = std::make_shared<std::string>();
  auto json_out = std::make_shared<std::string>();
  cmd->add_option("--objects", *dir, "folder written by prehend synth objects")->required();
  cmd->add_option("--families", o->families, "categories (10)")->check(CLI::Range(2, 1000));
  cmd->add_option("--per-family", o->per_family, "objects per category (6)")->check(CLI::Range(2, 1000));
  cmd->add_option("--train", o->train, "of which for training (4)")->check(CLI::PositiveNumber);
  cmd->add_option("--trials", o->trials, "random splits (10)")->check(CLI::Range(1, 1000));
  cmd->add_option("--points", o->cloud.points, "points per cloud (5000)")->check(CLI::Range(10, 10000000));
  cmd->add_option("--interest-points", o->train_options.describe.interest_points, "per object (2000)")
      ->check(CLI::Range(2, 100000));
  cmd->add_option("--k", o->train_options.k, "neighbours per kNN (3)")->check(CLI::PositiveNumber);
  cmd->add_flag("--partial", o->cloud.partial, "virtual depth-camera views instead of complete clouds");
  auto all_round = std::make_shared<bool>(false);
  cmd->add_flag("--all-round", *all_round,
                "with --partial: each object in a random pose about the vertical (the view's azimuth "
                "uniform in 360 deg) and the normals estimated from the points, as plan-hand "
                "--recognizer sees it (default: a view from the front half, the mesh's normals)");
  add_seed_option(*cmd, o->seed, "random seed");  // issue 18: shared group
  add_output_option(*cmd, "--json", *json_out, "write the result as JSON");
  cmd->callback([o, dir, json_out, all_round] {
    if (*all_round && !o->cloud.partial) throw InputError("--all-round", "needs --partial");
    if (*all_round) o->cloud.azimuth_range_rad = std::numbers::pi, o->cloud.estimate_normals = true;
    const auto catalogue = recognize::read_catalogue(*dir);
    const auto r = recognize::run_table1_protocol(catalogue, *o);
    if (!stdout_taken({*json_out})) {
      std::printf("%s clouds, %zu families, %zu trials: MKNN %.1f +/- %.1f %%, Random Forest %.1f +/- %.1f %%\n",
                  o->cloud.partial ? "partial" : "complete", r.families.size(), o->trials,
                  100 * r.mknn_mean, 100 * r.mknn_sd, 100 * r.forest_mean, 100 * r.forest_sd);
      std::printf("graspable points: precision %.3f recall %.3f before Eq. 2, %.3f / %.3f after\n",
                  r.raw_precision, r.raw_recall, r.filtered_precision, r.filtered_recall);
    }
    if (!json_out->empty())
      write_json({{"synthetic", true}, {"partial", o->cloud.partial},
                  {"normals", o->cloud.estimate_normals ? "estimated from the points" : "mesh"},
                  {"view_azimuth_range_deg", o->cloud.partial ? o->cloud.azimuth_range_rad * 180 / std::numbers::pi : 0.0},
                  {"families", r.families},
                  {"trials", o->trials}, {"per_family", o->per_family}, {"train", o->train},
                  {"mknn", {{"mean", r.mknn_mean}, {"sd", r.mknn_sd}, {"per_trial", r.mknn_accuracy}}},
                  {"random_forest", {{"mean", r.forest_mean}, {"sd", r.forest_sd}, {"per_trial", r.forest_accuracy}}},
                  {"graspable", {{"raw_precision", r.raw_precision}, {"raw_recall", r.raw_recall},
                                 {"filtered_precision", r.filtered_precision}, {"filtered_recall", r.filtered_recall}}}},
                 *json_out);
  });
}

}  // namespace

void add_recognize_commands(CLI::App& app) {
  add_train_recognizer(app);
  add_categorize(app);
  add_segment(app);
  add_evaluate_recognition(app);
}

}  // namespace prehend::cli
