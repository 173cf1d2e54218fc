// The revised NIOSH lifting equation (include/prehend/comfort/niosh.h).
#include "prehend/comfort/niosh.h"

#include <cmath>
#include <limits>

namespace prehend::comfort {

NioshResult niosh_lifting_index(const NioshInput& in) {
  NioshResult r;
  const double h = in.horizontal_cm, v = in.vertical_cm, d = in.travel_cm, a = std::abs(in.asymmetry_deg);
  r.hm = h <= 25 ? 1.0 : h > 63 ? 0.0 : 25.0 / h;
  r.vm = (v < 0 || v > 175) ? 0.0 : 1.0 - 0.003 * std::abs(v - 75);
  r.dm = d <= 25 ? 1.0 : d > 175 ? 0.0 : 0.82 + 4.5 / d;
  r.am = a > 135 ? 0.0 : 1.0 - 0.0032 * a;
  r.fm = in.frequency_multiplier;
  switch (in.coupling) {
    case Coupling::Good: r.cm = 1.0; break;
    case Coupling::Fair: r.cm = v < 75 ? 0.95 : 1.0; break;
    case Coupling::Poor: r.cm = 0.90; break;
  }
  r.rwl_kg = 23.0 * r.hm * r.vm * r.dm * r.am * r.fm * r.cm;
  if (r.rwl_kg > 0)
    r.lifting_index = in.load_kg / r.rwl_kg;
  else
    r.lifting_index = in.load_kg > 0 ? std::numeric_limits<double>::infinity() : 0.0;
  return r;
}

}  // namespace prehend::comfort
