// Two-hand grasp prediction (include/prehend/twohand/predict.h, docs/predict.md).
#include "prehend/twohand/predict.h"

#include "prehend/body/person.h"
#include "prehend/error.h"
#include "prehend/geometry/frame.h"
#include "prehend/geometry/mass_properties.h"
#include "prehend/geometry/parallel.h"
#include "prehend/geometry/random.h"
#include "prehend/geometry/sampling.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

namespace prehend::twohand {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A scored ordered pair: pair = i N + j for right palm sample i and left palm sample j.
// level is the probability in units of the tie resolution (rounded down), lever the squared
// distance from the palms' midpoint to the centre of mass.
struct Candidate {
  double probability;
  double level;
  float lever;
  std::uint64_t pair;
};

// The one ranking order: higher probability level first; within a level (a tie) the pair
// nearer the centre of mass, then the lower pair index (deterministic). The six features do
// not see how high a level pair of palms sits (docs/predict.md), so equally scored pairs at the
// top and at the middle of a box's sides would otherwise be ordered by sample index.
bool better(const Candidate& a, const Candidate& b) {
  if (a.level != b.level) return a.level > b.level;
  if (a.lever != b.lever) return a.lever < b.lever;
  return a.pair < b.pair;
}

constexpr std::size_t kMaxSamples = 50000;

void check_options(const PredictOptions& o) {
  if (o.samples < 2) throw InputError("--samples", "must be at least 2");
  if (o.samples > kMaxSamples)
    throw InputError("--samples", "must be at most " + std::to_string(kMaxSamples));
  if (o.top_k < 1) throw InputError("--top", "must be at least 1");
  if (!(std::isfinite(o.nms_radius_rel) && o.nms_radius_rel >= 0.0 && o.nms_radius_rel <= 1.0))
    throw InputError("--nms-radius", "must be a number in [0, 1] (fraction of the model's size)");
  if (!(std::isfinite(o.max_spread_m) && o.max_spread_m >= 0.0))
    throw InputError("--max-spread", "must be a non-negative number");
  if (!(std::isfinite(o.oversampling) && o.oversampling >= 1.0))
    throw InputError("oversampling", "must be at least 1");
  if (!(std::isfinite(o.min_size_m) && o.min_size_m >= 0.0))
    throw InputError("min_size_m", "must be a non-negative number");
  if (!(std::isfinite(o.tie_resolution) && o.tie_resolution >= 0.0 && o.tie_resolution <= 0.1))
    throw InputError("--tie-resolution", "must be a number in [0, 0.1]");
  if (o.chunk_pairs < 1) throw InputError("chunk_pairs", "must be at least 1");
  if (o.pool_cap < o.top_k) throw InputError("pool_cap", "must be at least --top");
}

std::string metres(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g m", v);
  return buf;
}

}  // namespace

double max_grip_span_m() {
  const body::Person p99 = body::person_at_percentile(body::Sex::Male, 99.0);
  return body::shoulder_span_m(p99) + 2.0 * body::reach_m(p99);
}

const char* fit_name(Fit fit) {
  switch (fit) {
    case Fit::Ok: return "ok";
    case Fit::TooSmall: return "too small";
    case Fit::TooLarge: return "too large";
  }
  return "ok";
}

TwoHandResult predict(const geometry::TriangleMesh& mesh, bool closed,
                      const learn::Classifier& classifier, const PredictOptions& options) {
  check_options(options);
  if (mesh.empty()) throw InputError("mesh", "no triangles to grasp");
  const auto t_start = Clock::now();
  TwoHandResult result;

  // Mass properties, size and the samples.
  const geometry::MassProperties mp = geometry::mass_properties(mesh, closed);
  result.closed = mp.closed;
  result.centre_of_mass = mp.centroid_m;
  const geometry::BoundingBox box = geometry::bounding_box(mesh.vertices);
  result.size = box.diagonal();
  result.max_spread = options.max_spread_m > 0.0 ? options.max_spread_m : max_grip_span_m();
  result.nms_radius = options.nms_radius_rel * result.size;
  if (!mp.closed)
    result.warnings.push_back(
        "the mesh is open (not a closed solid): the centre of mass is taken as the area-weighted "
        "surface centroid");

  geometry::Random rng(options.seed);
  geometry::SampleOptions sample_options;
  sample_options.blue_noise = options.blue_noise;
  sample_options.oversampling = options.oversampling;
  const geometry::SurfaceSamples samples =
      geometry::sample_surface(mesh, options.samples, sample_options, rng);
  const std::size_t n = samples.size();
  PREHEND_CHECK(n == options.samples, "sample_surface returned a different count");
  result.counts.samples = n;
  result.counts.pairs_total = n * (n - 1);
  result.timings.sample_seconds = seconds_since(t_start);

  // Score every ordered pair within reach, a block of rows (right palm i) at a time.
  const double max_sq = result.max_spread * result.max_spread;
  const features::FeatureFrame feature_frame;
  const double min_sq = feature_frame.min_separation_m * feature_frame.min_separation_m;
  const unsigned threads = geometry::resolve_threads(options.threads);
  const std::size_t rows_per_chunk = std::max<std::size_t>(1, options.chunk_pairs / (n - 1));
  // Reserved once: growing a vector of millions of candidates by doubling spends more time in
  // copies and page faults than a fast classifier spends scoring.
  std::vector<Candidate> pool;
  pool.reserve(std::min<std::size_t>(result.counts.pairs_total,
                                     2 * options.pool_cap + rows_per_chunk * (n - 1)));
  learn::Matrix X;
  std::optional<Candidate> cut;  // the worst of the pool after the last trim
  std::vector<std::size_t> row_count(rows_per_chunk), row_offset(rows_per_chunk + 1);
  std::vector<std::uint64_t> chunk_pairs;
  std::size_t degenerate = 0, beyond = 0;

  auto within_reach = [&](std::size_t i, std::size_t j, std::size_t& too_close) {
    const double sq = (samples.points[i] - samples.points[j]).squaredNorm();
    if (sq < min_sq) {
      ++too_close;
      return false;
    }
    return sq <= max_sq;
  };

  for (std::size_t i0 = 0; i0 < n; i0 += rows_per_chunk) {
    const std::size_t i1 = std::min(n, i0 + rows_per_chunk);
    const std::size_t rows = i1 - i0;
    const auto t_features = Clock::now();
    // Pass 1: how many pairs of each row are scored (the reach test is exact and cheap).
    std::vector<std::size_t> row_close(rows, 0);
    geometry::parallel_for(rows, threads, 8, [&](std::size_t b, std::size_t e, unsigned) {
      for (std::size_t r = b; r < e; ++r) {
        const std::size_t i = i0 + r;
        std::size_t count = 0;
        for (std::size_t j = 0; j < n; ++j)
          if (j != i && within_reach(i, j, row_close[r])) ++count;
        row_count[r] = count;
      }
    });
    row_offset[0] = 0;
    for (std::size_t r = 0; r < rows; ++r) {
      row_offset[r + 1] = row_offset[r] + row_count[r];
      degenerate += row_close[r];
      beyond += (n - 1) - row_count[r] - row_close[r];
    }
    const std::size_t kept = row_offset[rows];
    if (kept == 0) {
      result.timings.features_seconds += seconds_since(t_features);
      continue;
    }
    // Pass 2: the features of those pairs, in row order.
    X.resize(static_cast<Eigen::Index>(kept), 6);  // keeps its memory while the size repeats
    chunk_pairs.resize(kept);
    geometry::parallel_for(rows, threads, 8, [&](std::size_t b, std::size_t e, unsigned) {
      std::size_t unused = 0;
      for (std::size_t r = b; r < e; ++r) {
        const std::size_t i = i0 + r;
        std::size_t at = row_offset[r];
        const features::PalmContact right{samples.points[i], samples.normals[i]};
        for (std::size_t j = 0; j < n; ++j) {
          if (j == i || !within_reach(i, j, unused)) continue;
          const features::PalmContact left{samples.points[j], samples.normals[j]};
          const auto f = features::try_pair_features(right, left, mp.centroid_m, feature_frame);
          // Samples lie on non-degenerate faces and are at least min_separation apart here.
          PREHEND_CHECK(f.has_value(), "pair features undefined for a pair within reach");
          for (int c = 0; c < 6; ++c) X(static_cast<Eigen::Index>(at), c) = (*f)[c];
          chunk_pairs[at] = static_cast<std::uint64_t>(i) * n + j;
          ++at;
        }
      }
    });
    const auto t_score = Clock::now();
    result.timings.features_seconds += std::chrono::duration<double>(t_score - t_features).count();
    const std::vector<double> p = classifier.predict_proba(X, threads);
    result.timings.score_seconds += seconds_since(t_score);
    PREHEND_CHECK(p.size() == kept, "predict_proba returned a different number of rows");
    for (std::size_t k = 0; k < kept; ++k) {
      PREHEND_CHECK(std::isfinite(p[k]) && p[k] >= 0.0 && p[k] <= 1.0,
                    "classifier " + classifier.name() + " returned a probability outside [0, 1]");
      const double level =
          options.tie_resolution > 0.0 ? std::floor(p[k] / options.tie_resolution) : p[k];
      if (cut && level < cut->level) continue;  // cannot enter the best pool_cap any more
      const std::uint64_t pair = chunk_pairs[k];
      const Vec3 midpoint = 0.5 * (samples.points[pair / n] + samples.points[pair % n]);
      const Candidate c{p[k], level, static_cast<float>((midpoint - mp.centroid_m).squaredNorm()),
                        pair};
      if (!cut || better(c, *cut)) pool.push_back(c);
    }
    if (pool.size() > 2 * options.pool_cap) {
      // Keep the best pool_cap. The pool_cap-th best so far only rises from here on, so a later
      // candidate that is not better than it can never be among the final best pool_cap.
      std::nth_element(pool.begin(), pool.begin() + (options.pool_cap - 1), pool.end(), better);
      pool.resize(options.pool_cap);
      cut = pool.back();
    }
  }
  result.counts.pairs_degenerate = degenerate;
  result.counts.pairs_beyond_reach = beyond;
  result.counts.pairs_scored = result.counts.pairs_total - degenerate - beyond;

  // Greedy non-maximum suppression in ranking order. Its decision for the m-th candidate depends
  // only on the m - 1 before it, so a sorted prefix gives exactly the prefix of the full answer:
  // grow the prefix until K grasps are found or the pool is exhausted.
  const auto t_select = Clock::now();
  const double r_sq = result.nms_radius * result.nms_radius;
  std::vector<Candidate> chosen;
  std::size_t suppressed = 0;
  for (std::size_t prefix = std::min<std::size_t>(pool.size(), 4096);;) {
    std::partial_sort(pool.begin(), pool.begin() + prefix, pool.end(), better);
    chosen.clear();
    suppressed = 0;
    for (std::size_t k = 0; k < prefix && chosen.size() < options.top_k; ++k) {
      const std::size_t i = pool[k].pair / n, j = pool[k].pair % n;
      const bool duplicate = std::any_of(chosen.begin(), chosen.end(), [&](const Candidate& c) {
        const std::size_t ci = c.pair / n, cj = c.pair % n;
        return (samples.points[i] - samples.points[ci]).squaredNorm() < r_sq &&
               (samples.points[j] - samples.points[cj]).squaredNorm() < r_sq;
      });
      if (duplicate)
        ++suppressed;
      else
        chosen.push_back(pool[k]);
    }
    if (chosen.size() >= options.top_k || prefix == pool.size()) break;
    prefix = std::min(pool.size(), prefix * 4);
  }
  result.counts.pairs_suppressed = suppressed;
  if (chosen.size() < options.top_k && result.counts.pairs_scored > pool.size())
    result.warnings.push_back("only " + std::to_string(chosen.size()) +
                              " distinct grasps among the best " + std::to_string(pool.size()) +
                              " pairs: lower --nms-radius for more");

  for (const Candidate& c : chosen) {
    const std::size_t i = c.pair / n, j = c.pair % n;
    Grasp g;
    g.rank = static_cast<int>(result.grasps.size()) + 1;
    g.probability = c.probability;
    g.right = {samples.points[i], samples.normals[i], samples.face_ids[i], static_cast<std::uint32_t>(i)};
    g.left = {samples.points[j], samples.normals[j], samples.face_ids[j], static_cast<std::uint32_t>(j)};
    g.features = features::pair_features({g.right.position, g.right.normal},
                                         {g.left.position, g.left.normal}, mp.centroid_m,
                                         feature_frame);
    result.grasps.push_back(g);
  }
  result.timings.select_seconds = seconds_since(t_select);

  // Does the object suit two hands at all?
  const Vec3 extent = box.size();
  if (result.size < options.min_size_m) {
    result.fit = Fit::TooSmall;
    result.warnings.push_back("the object is too small for two hands (" + metres(result.size) +
                              " across, under " + metres(options.min_size_m) +
                              "): one hand holds it; the pairs below are not two-hand grasps");
  } else if (result.counts.pairs_scored == 0 || extent.minCoeff() > result.max_spread) {
    result.fit = Fit::TooLarge;
    result.warnings.push_back(
        "the object is too large for two hands: every side of its box (smallest " +
        metres(extent.minCoeff()) + ") is wider than the largest grip span (" +
        metres(result.max_spread) + "); the pairs below cannot lift it");
  }
  result.timings.total_seconds = seconds_since(t_start);
  return result;
}

TwoHandResult to_input_frame(const TwoHandResult& canonical,
                             const geometry::CanonicalTransform& transform,
                             double metres_per_unit) {
  PREHEND_CHECK(metres_per_unit > 0.0 && transform.scale > 0.0, "bad unit or transform scale");
  TwoHandResult out = canonical;
  const double length = 1.0 / (transform.scale * metres_per_unit);  // canonical m -> input unit
  auto point = [&](const Vec3& p) -> Vec3 { return transform.point_to_input(p) / metres_per_unit; };
  for (Grasp& g : out.grasps) {
    for (Palm* palm : {&g.right, &g.left}) {
      palm->position = point(palm->position);
      palm->normal = transform.normal_to_input(palm->normal);
    }
  }
  out.centre_of_mass = point(canonical.centre_of_mass);
  out.size = canonical.size * length;
  out.max_spread = canonical.max_spread * length;
  out.nms_radius = canonical.nms_radius * length;
  return out;
}

}  // namespace prehend::twohand
