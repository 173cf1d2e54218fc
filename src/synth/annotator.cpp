// The simulated annotator (docs/annotator.md has every formula and constant).
#include "prehend/synth/annotator.h"

#include "prehend/error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

namespace prehend::synth {
namespace {

const Vec3 kUp = Vec3::UnitY();
const Vec3 kRight = Vec3::UnitX();  // the person's right (they face -z)
const Vec3 kAway = -Vec3::UnitZ();  // away from the person, into the object

// 0 at a, 1 at b, cubic in between (Hermite smoothstep); a < b.
double smoothstep(double x, double a, double b) {
  const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// 1 up to `ok`, falling smoothly to 0 at `max`.
double falloff(double x, double ok, double max) {
  return 1.0 - smoothstep(x, ok, max);
}

// How much a force f at a palm with inward normal nu lies inside the friction cone of
// coefficient mu: mu (f . nu) - |tangential part|; >= 0 inside. Concave in f.
double cone_margin(const Vec3& f, const Vec3& nu, double mu) {
  const double normal = f.dot(nu);
  return mu * normal - (f - normal * nu).norm();
}

// The smallest |F| such that f1 = a1 - F u and f2 = a2 + F u both lie in their friction
// cones, or infinity when no F in [-limit, limit] does. h(F) = min of the two margins is
// concave, so its maximum is found by golden-section search and the feasible set is one
// interval around it.
double min_squeeze(const Vec3& a1, const Vec3& a2, const Vec3& u, const Vec3& nu1, const Vec3& nu2,
                   double mu, double limit) {
  auto h = [&](double F) {
    return std::min(cone_margin(a1 - F * u, nu1, mu), cone_margin(a2 + F * u, nu2, mu));
  };
  if (h(0.0) >= 0.0) return 0.0;
  const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
  double lo = -limit, hi = limit;
  double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
  double h1 = h(x1), h2 = h(x2);
  for (int i = 0; i < 100 && hi - lo > 1e-9; ++i) {
    if (h1 < h2) {
      lo = x1;
      x1 = x2;
      h1 = h2;
      x2 = lo + phi * (hi - lo);
      h2 = h(x2);
    } else {
      hi = x2;
      x2 = x1;
      h2 = h1;
      x1 = hi - phi * (hi - lo);
      h1 = h(x1);
    }
  }
  const double peak = 0.5 * (lo + hi);
  if (h(peak) < 0.0) return std::numeric_limits<double>::infinity();
  // h(0) < 0 <= h(peak): h rises monotonically from 0 to the peak; bisect for the crossing.
  double a = 0.0, b = peak;
  for (int i = 0; i < 80; ++i) {
    const double m = 0.5 * (a + b);
    (h(m) >= 0.0 ? b : a) = m;
  }
  return std::abs(b);
}

// Comfort of a palm facing `nu` (the direction it pushes) for a hand whose midline side is
// `medial`: the six cardinal facings mixed by squared direction cosines.
double facing_comfort(const Vec3& nu, const Vec3& medial, const AnnotatorModel& m) {
  const double c_med = nu.dot(medial), c_up = nu.dot(kUp), c_away = nu.dot(kAway);
  const double sq_med = c_med * c_med, sq_up = c_up * c_up, sq_away = c_away * c_away;
  const double total = sq_med + sq_up + sq_away;  // 1 for a unit vector
  const double q = sq_med * (c_med >= 0 ? m.facing_medial : m.facing_lateral) +
                   sq_up * (c_up >= 0 ? m.facing_up : m.facing_down) +
                   sq_away * (c_away >= 0 ? m.facing_forward : m.facing_back);
  return q / total;
}

}  // namespace

ObjectScene make_scene(std::string name, geometry::TriangleMesh mesh,
                       const Vec3& centre_of_mass_m) {
  if (mesh.empty() || mesh.vertices.empty())
    throw InputError(name, "the annotator needs a mesh with triangles");
  if (!centre_of_mass_m.allFinite()) throw InputError(name, "the centre of mass is not finite");
  ObjectScene scene;
  scene.name = std::move(name);
  scene.box = geometry::bounding_box(mesh.vertices);
  scene.mesh = std::move(mesh);
  scene.centre_of_mass_m = centre_of_mass_m;
  return scene;
}

std::vector<Annotator> draw_annotators(std::size_t n, geometry::Random& rng,
                                       const PopulationOptions& o,
                                       const std::string& handle_prefix) {
  if (!(o.careless_share >= 0.0 && o.careless_share <= 1.0))
    throw InputError("careless share", "must lie in [0, 1]");
  // Exactly round(share n) careless people, at random positions (partial Fisher-Yates).
  const auto careless_count =
      static_cast<std::size_t>(std::llround(o.careless_share * static_cast<double>(n)));
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (std::size_t i = 0; i < careless_count; ++i)
    std::swap(order[i], order[i + static_cast<std::size_t>(rng.index(n - i))]);
  std::vector<bool> careless(n, false);
  for (std::size_t i = 0; i < careless_count; ++i) careless[order[i]] = true;

  const int width = std::max(2, static_cast<int>(std::to_string(n).size()));
  std::vector<Annotator> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    Annotator a;
    std::string index = std::to_string(i + 1);
    index.insert(0, static_cast<std::size_t>(std::max(0, width - static_cast<int>(index.size()))),
                 '0');
    a.handle = handle_prefix + index;
    a.person = body::draw_person(rng);
    a.careless = careless[i];
    a.threshold_shift = o.threshold_shift_sd * rng.normal();
    a.score_noise_sd = rng.uniform(o.score_noise_min, o.score_noise_max);
    a.right_higher_bias_rad =
        o.right_higher_bias_mean_rad + o.right_higher_bias_sd_rad * rng.normal();
    a.tolerance = std::exp(o.tolerance_log_sd * rng.normal());
    const double z_time = rng.normal();
    if (a.careless) {
      a.median_seconds = o.careless_median_seconds * std::exp(o.careless_median_log_sd * z_time);
      a.seconds_log_sd = o.careless_log_sd;
    } else {
      a.median_seconds = o.diligent_median_seconds * std::exp(o.diligent_median_log_sd * z_time);
      a.seconds_log_sd = o.diligent_log_sd;
    }
    a.activity = std::exp(o.activity_log_sd * rng.normal());
    a.lapse_rate = o.lapse_rate;
    out.push_back(std::move(a));
  }
  return out;
}

BodyPlacement place_object(const body::Person& p, const ObjectScene& scene,
                           const AnnotatorModel& m) {
  const double knuckle = body::knuckle_height_m(p);
  const double elbow = p.shoulder_height_m - p.upper_arm_m;  // radiale height, arms hanging
  BodyPlacement b;
  b.carry_height_m = knuckle + m.carry_lift * (elbow - knuckle);
  const Vec3& c = scene.centre_of_mass_m;
  b.floor_y_m = c.y() - b.carry_height_m;
  b.torso_front_z_m = scene.box.max.z() + m.body_gap_m;
  const double shoulder_y = b.floor_y_m + p.shoulder_height_m - body::kShoulderJointBelowAcromion_m;
  const double shoulder_z = b.torso_front_z_m + m.shoulder_behind_chest_m;
  const double half_span = 0.5 * body::shoulder_span_m(p);
  b.right_shoulder_m = Vec3(c.x() + half_span, shoulder_y, shoulder_z);
  b.left_shoulder_m = Vec3(c.x() - half_span, shoulder_y, shoulder_z);
  return b;
}

Judgement judge_noise_free(const Annotator& annotator, const ObjectScene& scene,
                           const features::PalmContact& right, const features::PalmContact& left,
                           const AnnotatorModel& m) {
  const Vec3& p1 = right.position_m;
  const Vec3& p2 = left.position_m;
  if (!p1.allFinite() || !p2.allFinite() || !right.normal.allFinite() || !left.normal.allFinite() ||
      right.normal.norm() == 0.0 || left.normal.norm() == 0.0)
    throw InputError("pair", "palm positions and normals must be finite and non-zero");
  const Vec3 d = p1 - p2;
  const double s = d.norm();
  if (s < 1e-3) throw InputError("pair", "the palms are closer than 1 mm");
  const Vec3 u = d / s;  // from the left palm to the right palm
  const Vec3 n1 = right.normal.normalized(), n2 = left.normal.normalized();
  const Vec3& c = scene.centre_of_mass_m;
  const body::Person& person = annotator.person;
  const double tol = annotator.tolerance;
  Judgement j;

  // Reach: grip centres against each shoulder joint.
  const BodyPlacement body = place_object(person, scene, m);
  const double reach = body::reach_m(person);
  auto arm = [&](const Vec3& grip, const Vec3& shoulder, double& ratio, double& lever) {
    const Vec3 r = (grip - shoulder) / reach;
    ratio = r.norm();
    lever = std::hypot(r.x(), r.z());
    return falloff(ratio, m.reach_ok, m.reach_max) * falloff(lever, m.lever_ok, m.lever_max) *
           falloff(r.y(), 0.0, m.raise_max);
  };
  j.reach =
      arm(p1 + m.palm_offset_m * n1, body.right_shoulder_m, j.reach_ratio_right,
          j.lever_ratio_right) *
      arm(p2 + m.palm_offset_m * n2, body.left_shoulder_m, j.reach_ratio_left, j.lever_ratio_left);

  // Spread: against the shoulder span, and not too close for the object's width along u.
  const double span = body::shoulder_span_m(person);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec3& v : scene.mesh.vertices) {
    const double t = v.dot(u);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  const double width = hi - lo;
  const double near = m.spread_near_fraction * std::min(width, span);
  j.spread_m = s;
  j.spread = falloff(s / span, tol * m.spread_wide_ok, tol * m.spread_wide_max) *
             smoothstep(s, 0.5 * near, near);

  // Statics per unit weight: the palms supply +y in total and the moment G about their
  // midpoint. Its part along u needs palm torsion (the tipping lever); the rest fixes the
  // difference D of the two palm forces.
  const Vec3 mid = 0.5 * (p1 + p2);
  const Vec3 G = (c - mid).cross(kUp);
  const double G_along = G.dot(u);
  const Vec3 G_perp = G - G_along * u;
  const Vec3 D = (2.0 / s) * G_perp.cross(u);
  j.imbalance = D.norm();
  j.balance = falloff(j.imbalance, tol * m.imbalance_ok, tol * m.imbalance_max);

  // Tipping about the palm line, worse when the centre of mass sits above it.
  double above = 0.0;
  const Vec3 up_perp = kUp - kUp.dot(u) * u;
  if (up_perp.norm() > 1e-9) {
    const Vec3 foot = p2 + (c - p2).dot(u) * u;
    above = std::max(0.0, (c - foot).dot(up_perp.normalized()));
  }
  j.tip_lever_m = std::abs(G_along) + above * std::sin(m.sway_rad);
  j.tipping = falloff(j.tip_lever_m, tol * m.tip_lever_ok_m, tol * m.tip_lever_max_m);

  // Holding: f1 = (y + D)/2 - F u, f2 = (y - D)/2 + F u inside the friction cones about the
  // inward normals; the squeeze F needed.
  j.squeeze = min_squeeze(0.5 * (kUp + D), 0.5 * (kUp - D), u, -n1, -n2, m.palm_friction,
                          4.0 * m.squeeze_max);
  j.hold =
      std::isfinite(j.squeeze) ? falloff(j.squeeze, tol * m.squeeze_ok, tol * m.squeeze_max) : 0.0;

  // Palm approach: the right palm's midline side is -x, the left palm's +x.
  j.approach = facing_comfort(-n1, -kRight, m) * facing_comfort(-n2, kRight, m);

  // Crossed arms and the tilt of the palm line (seed 000: the right hand tends to be higher).
  j.crossing = falloff(p2.x() - p1.x(), m.cross_ok_m, m.cross_max_m);
  j.tilt_rad = std::asin(std::clamp(u.dot(kUp), -1.0, 1.0));
  const double bias = annotator.right_higher_bias_rad;
  const double tilt_ok = tol * m.tilt_ok_rad;
  const double excess = j.tilt_rad >= 0.0 ? j.tilt_rad - std::max(0.0, tilt_ok + bias)
                                          : -j.tilt_rad - std::max(0.0, tilt_ok - bias);
  j.tilt = falloff(excess, 0.0, tol * (m.tilt_max_rad - m.tilt_ok_rad));

  j.score = j.reach * j.spread * j.balance * j.tipping * j.hold * j.approach * j.crossing * j.tilt;
  j.label = j.score >= m.good_threshold ? 1 : 0;
  return j;
}

Label label_judged(const Annotator& a, const Judgement& truth, geometry::Random& rng,
                   const AnnotatorModel& m) {
  // The same number of draws on every path, so that one label never shifts the next ones'
  // random numbers differently for careless and diligent people.
  const double z_score = rng.normal();
  const double z_time = rng.normal();
  const double u_informed = rng.uniform();
  const double u_coin = rng.uniform();

  Label out;
  out.truth = truth;
  out.perceived_score = std::clamp(truth.score + a.score_noise_sd * z_score, 0.0, 1.0);
  const double threshold = m.good_threshold + a.threshold_shift;
  const int judged = out.perceived_score >= threshold ? 1 : 0;
  if (a.careless) {
    out.label = u_informed < a.careless_informed ? judged : (u_coin < 0.5 ? 1 : 0);
    out.seconds = std::clamp(a.median_seconds * std::exp(a.seconds_log_sd * z_time), 0.3, 60.0);
  } else {
    out.label = u_informed < a.lapse_rate ? 1 - judged : judged;
    // Pairs near the person's threshold take longer (up to 1.6x).
    const double closeness = std::max(0.0, 1.0 - std::abs(out.perceived_score - threshold) / 0.25);
    out.seconds =
        std::clamp(a.median_seconds * std::exp(a.seconds_log_sd * z_time) * (1.0 + 0.6 * closeness),
                   1.0, 600.0);
  }
  out.seconds = std::round(out.seconds * 1000.0) / 1000.0;  // a browser's millisecond clock
  return out;
}

Label label(const Annotator& annotator, const ObjectScene& scene,
            const features::PalmContact& right, const features::PalmContact& left,
            geometry::Random& rng, const AnnotatorModel& model) {
  return label_judged(annotator, judge_noise_free(annotator, scene, right, left, model), rng,
                      model);
}

}  // namespace prehend::synth
