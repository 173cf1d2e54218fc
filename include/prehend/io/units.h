// Length units by name.
#pragma once

#include <string>

namespace prehend::io {

/// Metres per one `unit` ("m", "cm", "mm", "um", "in", "ft", also "meter", "millimetre", "inch"...).
/// Throws InputError naming `source` for an unknown unit.
double metres_per_unit(const std::string& unit, const std::string& source = "--unit");
/// The canonical short name of a unit ("millimetre" -> "mm"); throws like metres_per_unit.
std::string canonical_unit_name(const std::string& unit, const std::string& source = "--unit");

}  // namespace prehend::io
