#include "prehend/io/units.h"

#include "prehend/error.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <string_view>

namespace prehend::io {
namespace {

struct UnitName {
  std::string_view name;       // lower-case spelling accepted on input
  std::string_view canonical;  // short name reported back
  double metres;               // metres per one unit
};

// Spellings from STEP (SI_UNIT / CONVERSION_BASED_UNIT names), IGES (global section field 14)
// and what people type on a command line.
constexpr std::array<UnitName, 32> kUnits = {{
    {"m", "m", 1.0},
    {"meter", "m", 1.0},
    {"meters", "m", 1.0},
    {"metre", "m", 1.0},
    {"metres", "m", 1.0},
    {"cm", "cm", 1e-2},
    {"centimeter", "cm", 1e-2},
    {"centimeters", "cm", 1e-2},
    {"centimetre", "cm", 1e-2},
    {"centimetres", "cm", 1e-2},
    {"mm", "mm", 1e-3},
    {"millimeter", "mm", 1e-3},
    {"millimeters", "mm", 1e-3},
    {"millimetre", "mm", 1e-3},
    {"millimetres", "mm", 1e-3},
    {"um", "um", 1e-6},
    {"micron", "um", 1e-6},
    {"microns", "um", 1e-6},
    {"micrometer", "um", 1e-6},
    {"micrometre", "um", 1e-6},
    {"km", "km", 1e3},
    {"in", "in", 0.0254},
    {"inch", "in", 0.0254},
    {"inches", "in", 0.0254},
    {"ft", "ft", 0.3048},
    {"foot", "ft", 0.3048},
    {"feet", "ft", 0.3048},
    {"yd", "yd", 0.9144},
    {"yard", "yd", 0.9144},
    {"mil", "mil", 0.0254e-3},
    {"dm", "dm", 0.1},
    {"decimetre", "dm", 0.1},
}};

const UnitName& find_unit(const std::string& unit, const std::string& source) {
  std::string key;
  for (char c : unit) {
    if (!std::isspace(static_cast<unsigned char>(c)))
      key.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  const auto it =
      std::find_if(kUnits.begin(), kUnits.end(), [&](const UnitName& u) { return u.name == key; });
  if (it == kUnits.end()) {
    std::string shown = unit.substr(0, 40);
    for (char& c : shown)
      if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
    throw InputError(
        source, "unknown length unit '" + shown + "' (use m, cm, mm, um, in, ft, yd, mil or km)");
  }
  return *it;
}

}  // namespace

double metres_per_unit(const std::string& unit, const std::string& source) {
  return find_unit(unit, source).metres;
}

std::string canonical_unit_name(const std::string& unit, const std::string& source) {
  return std::string(find_unit(unit, source).canonical);
}

}  // namespace prehend::io
