// Two-hand grasp prediction (seed 000, Fig. 6): surface samples -> every ordered pair (p1 right
// palm, p2 left palm) -> the six pair features -> the trained classifier's probability -> the
// top K distinct grasps. Works in the canonical frame (gravity -y, front +z, metres);
// to_input_frame turns a result back into the input's frame and unit, in one place.
// docs/predict.md has the pipeline, the reach bound and the measured speed.
#pragma once

#include "prehend/features/pair_features.h"
#include "prehend/geometry/mesh.h"
#include "prehend/learn/classifier.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace prehend::geometry {
struct CanonicalTransform;
}

namespace prehend::twohand {

using geometry::Vec3;

/// The largest distance two palms can be apart for anyone in the body model's population: the
/// 99th-percentile man's shoulder-joint span plus twice his shoulder-to-grip reach
/// (body::shoulder_span_m + 2 body::reach_m; body::draw_person clamps every dimension at P99).
/// By the triangle inequality no person of that population holds a pair further apart.
double max_grip_span_m();

struct PredictOptions {
  std::size_t samples = 2000;   // surface samples N; N (N - 1) ordered pairs are candidates
  std::size_t top_k = 5;        // grasps returned (fewer when fewer distinct ones exist)
  std::uint64_t seed = 1;       // seeds the surface sampling; same seed, same grasps
  bool blue_noise = true;       // spread the samples by weighted sample elimination
  double oversampling = 5.0;    // blue noise: candidates drawn per returned sample
  double nms_radius_rel = 0.1;  // two grasps are one when both palms are closer than this x the
                                // bounding-box diagonal (non-maximum suppression)
  double max_spread_m = 0.0;    // pairs further apart are skipped unscored; 0: max_grip_span_m()
  double min_size_m = 0.10;     // a bounding-box diagonal below this is too small for two hands
  double tie_resolution = 0.01; // probabilities in the same multiple of this are a tie, ranked
                                // by the palms' midpoint's distance to the centre of mass
                                // (nearer first); 0: only equal probabilities tie
  unsigned threads = 0;         // 0: all cores (features and predict_proba)
  std::size_t chunk_pairs = std::size_t{1} << 18;  // rows per predict_proba call
  std::size_t pool_cap = std::size_t{1} << 17;     // best candidates kept for the final ranking
                                                   // (exact while suppression finds K among them)
};

/// One palm of a grasp: a surface sample.
struct Palm {
  Vec3 position = Vec3::Zero();  // on the surface (canonical metres, or input unit after
                                 // to_input_frame)
  Vec3 normal = Vec3::UnitZ();   // unit outward normal of the face it lies on
  std::int32_t face = -1;        // triangle index in the mesh predict() was given
  std::uint32_t sample = 0;      // index into the samples
};

struct Grasp {
  int rank = 0;              // 1 = best
  double probability = 0.0;  // the classifier's P(good grasp)
  Palm right, left;          // p1 and p2 of seed 000
  features::PairFeatures features{};  // f1..f6 in the canonical frame (Eq. 7)
};

/// Whether two hands make sense for the object at all.
enum class Fit { Ok, TooSmall, TooLarge };
const char* fit_name(Fit fit);  // "ok", "too small", "too large"

struct PredictCounts {
  std::size_t samples = 0;             // N
  std::size_t pairs_total = 0;         // N (N - 1) ordered pairs of distinct samples
  std::size_t pairs_scored = 0;        // given to the classifier
  std::size_t pairs_beyond_reach = 0;  // skipped: palms further apart than max_spread_m
  std::size_t pairs_degenerate = 0;    // skipped: features undefined (coincident samples)
  std::size_t pairs_suppressed = 0;    // scored, better than the K-th grasp, but within the
                                       // suppression radius of a better grasp
};

struct PredictTimings {
  double sample_seconds = 0.0;    // mass properties and surface sampling
  double features_seconds = 0.0;  // pair features (and the reach test)
  double score_seconds = 0.0;     // predict_proba
  double select_seconds = 0.0;    // ranking and suppression
  double total_seconds = 0.0;
};

struct TwoHandResult {
  std::vector<Grasp> grasps;       // rank order, at most top_k
  Vec3 centre_of_mass = Vec3::Zero();  // solid centroid when closed, surface centroid when open
  bool closed = false;
  double size = 0.0;               // bounding-box diagonal (same unit as positions)
  double max_spread = 0.0;         // the reach bound used (same unit)
  double nms_radius = 0.0;         // the suppression radius used (same unit)
  Fit fit = Fit::Ok;
  PredictCounts counts;
  PredictTimings timings;
  std::vector<std::string> warnings;  // one sentence each: open mesh, too small, ...
};

/// Predicts the top K two-hand grasps on `mesh_canonical` (canonical frame, metres; `closed`
/// says whether it bounds a solid, as geometry::repair found). Every ordered pair of distinct
/// samples is a candidate; only pairs further apart than the reach bound and degenerate pairs
/// are left unscored (counted). Ties in probability (within options.tie_resolution) go to the
/// pair whose midpoint is nearer the centre of mass, then to the lower sample index, so the
/// result is the same for a seed whatever the thread count. Throws InputError for an empty mesh, fewer
/// than 2 samples or a bad option.
TwoHandResult predict(const geometry::TriangleMesh& mesh_canonical, bool closed,
                      const learn::Classifier& classifier, const PredictOptions& options = {});

/// The same result with positions, normals, the centre of mass and the lengths (size,
/// max_spread, nms_radius) in the input's frame and unit: p_input = T^-1 p_canonical /
/// metres_per_unit. Features stay canonical (they are what the classifier saw).
TwoHandResult to_input_frame(const TwoHandResult& canonical,
                             const geometry::CanonicalTransform& transform,
                             double metres_per_unit);

}  // namespace prehend::twohand
