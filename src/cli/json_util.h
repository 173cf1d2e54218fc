// Small helpers to put geometry types into JSON.
#pragma once

#include "prehend/geometry/mesh.h"

#include <nlohmann/json.hpp>

namespace prehend::cli {

inline nlohmann::ordered_json to_json(const geometry::Vec3& v) { return {v.x(), v.y(), v.z()}; }

inline nlohmann::ordered_json to_json(const geometry::BoundingBox& box) {
  if (box.empty()) return nullptr;
  return {{"min", to_json(box.min)}, {"max", to_json(box.max)}, {"size", to_json(box.size())}};
}

}  // namespace prehend::cli
