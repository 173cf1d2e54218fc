// Classifier parameters on the command line (train, evaluate): KEY=VALUE pairs into JSON.
#pragma once

#include "prehend/error.h"

#include <nlohmann/json.hpp>

#include <string>

namespace prehend::cli {

/// "k=v" into params[k]: v as JSON when it parses (numbers, true/false), else as a string.
inline void add_param(nlohmann::json& params, const std::string& kv, const std::string& option) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(option, "expected KEY=VALUE, got '" + kv + "'");
  const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
  nlohmann::json v = nlohmann::json::parse(value, nullptr, false);
  if (v.is_discarded() || v.is_object() || v.is_array() || v.is_null()) v = value;
  params[key] = v;
}

}  // namespace prehend::cli
