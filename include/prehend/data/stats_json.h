// The database's statistics as JSON: one layout for `prehend db stats --json` and the server's
// admin page.
#pragma once

#include "prehend/data/grasp_database.h"

#include <nlohmann/json.hpp>

namespace prehend::data {

/// models, annotators, labels {good, bad, flagged, total}, region_labels, mean_seconds,
/// per_model [...], per_annotator [...], agreement {...}.
nlohmann::json stats_json(const DatabaseStats& stats);

}  // namespace prehend::data
