// What `prehend predict` writes: the JSON of PRODUCT.md, the stdout table and the data of the
// HTML viewer (web/views/predict.js). All take a result already in the input's frame and unit
// (twohand::to_input_frame).
#pragma once

#include "prehend/geometry/frame.h"
#include "prehend/geometry/mesh.h"
#include "prehend/twohand/predict.h"

#include <nlohmann/json.hpp>

#include <string>

namespace prehend::twohand {

/// Where a result came from, for the report.
struct ReportContext {
  std::string model_path;       // the model file
  std::string unit = "m";       // the input's unit, which every position is in
  geometry::Frame frame;        // the input's up and front
  std::string classifier_name;  // registry name
  std::string classifier_file;  // model file
  std::size_t triangles = 0;
};

/// PRODUCT.md's `predict --json` fields (model, unit, frame, center_of_mass, closed, samples,
/// pairs_scored, classifier, seconds, grasps with rank, probability, right/left position and
/// normal, features) plus fit, warnings, the skipped-pair counts and the timings.
nlohmann::ordered_json result_json(const TwoHandResult& result, const ReportContext& context);

/// The human-readable table `prehend predict` prints (rank, probability, palms, spread).
std::string result_table(const TwoHandResult& result, const ReportContext& context);

/// result_json plus the mesh (input frame and unit, vertices rounded to 1e-6 of the model's
/// size) and the rank colours: the data of the HTML viewer.
nlohmann::ordered_json viewer_json(const nlohmann::ordered_json& result_json,
                                   const geometry::TriangleMesh& mesh_input_unit);

}  // namespace prehend::twohand
