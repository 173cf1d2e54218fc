// The ordered schema migrations: migrations()[k] takes a database from user_version k to k + 1.
// Never edit a released migration; append a new one and raise kSchemaVersion.
#pragma once

#include <string>
#include <vector>

namespace prehend::data {

/// Written into PRAGMA application_id so that other SQLite files are recognised and refused.
inline constexpr int kApplicationId = 0x50524548;  // "PREH"

const std::vector<std::string>& migrations();

}  // namespace prehend::data
