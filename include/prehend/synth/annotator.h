// The simulated annotator (docs/annotator.md): a person drawn from the ANSUR II population who
// imagines holding an object in front of the body and judges a two-hand pair by the arms'
// reach, the hands' spread, the balance of the load, the palms' approach and friction, and the
// tendency seed 000 reports for the right hand to be higher. It models the person; it never
// computes the six pair features. Everything it produces is synthetic.
//
// Frame: the object's canonical frame (gravity -y, front +z, metres). The person stands on the
// object's +z side facing -z (as the annotation page's camera does), so the right hand is on
// +x. Palm p1 is the right palm, p2 the left, with outward surface normals n1, n2.
#pragma once

#include "prehend/body/person.h"
#include "prehend/features/pair_features.h"
#include "prehend/geometry/mesh.h"
#include "prehend/geometry/random.h"

#include <string>
#include <vector>

namespace prehend::synth {

using geometry::Vec3;

/// An object as the annotator sees it: the surface in the canonical frame and its centre of
/// mass (seed 000: the solid's centroid).
struct ObjectScene {
  std::string name;                      // model name, for reports
  geometry::TriangleMesh mesh;           // canonical frame, metres
  Vec3 centre_of_mass_m = Vec3::Zero();  // canonical frame
  geometry::BoundingBox box;             // of mesh.vertices
};

/// `mesh` and its centre of mass as a scene (computes the box). Throws InputError for an
/// empty mesh or a non-finite centre of mass.
ObjectScene make_scene(std::string name, geometry::TriangleMesh mesh, const Vec3& centre_of_mass_m);

/// Every constant of the noise-free judgement (docs/annotator.md gives the reasoning). Lengths
/// in metres, angles in radians; "ss(x; a, b)" below is the smoothstep from 0 at a to 1 at b.
struct AnnotatorModel {
  // Where the object is held (the standard carrying position).
  double carry_lift = 0.7;   // centre of mass at knuckle + this x (elbow - knuckle): waist
  double body_gap_m = 0.03;  // object's near side (max z) this far in front of the torso
  double shoulder_behind_chest_m = 0.08;  // shoulder joint centre behind the torso's front
  double palm_offset_m = 0.025;  // grip centre this far out of the surface along the normal
  // Reach, per arm, from the shoulder joint to the grip centre, in units of the arm's reach:
  // the distance rho (1 - ss(rho; reach_ok, reach_max): a straight arm is the limit), the
  // horizontal part (1 - ss(h; lever_ok, lever_max): a far forward or sideways reach loads the
  // shoulder) and the height above the shoulder joint (1 - ss(up; 0, raise_max): arm raised).
  double reach_ok = 0.92;
  double reach_max = 1.0;
  double lever_ok = 0.55;
  double lever_max = 0.85;
  double raise_max = 0.3;
  // Spread s = |p1 - p2| against the shoulder span S and the object's width w along the line.
  double spread_wide_ok = 1.7;        // s / S: comfortable up to this
  double spread_wide_max = 2.7;       // s / S: impossible from this
  double spread_near_fraction = 0.6;  // s_near = this x min(w, S): hands closer are too close
  // Load balance: |D|, the difference of the hands' forces that balances gravity's moment,
  // per unit weight (0 even, 1 one hand carries everything); score 1 - ss(|D|; ok, max).
  double imbalance_ok = 0.35;
  double imbalance_max = 1.0;
  // Tipping: lever of gravity about the line between the palms, plus the height of the centre
  // of mass above that line x sin(sway); score 1 - ss(lever; ok, max).
  double tip_lever_ok_m = 0.04;
  double tip_lever_max_m = 0.14;
  double sway_rad = 0.17;  // about 10 degrees of sway while walking
  // Holding: palm friction and the squeeze needed (per unit weight) to keep both palm forces in
  // their friction cones; score 1 - ss(squeeze; ok, max), 0 when no squeeze works.
  double palm_friction = 0.6;
  double squeeze_ok = 1.5;
  double squeeze_max = 4.0;
  // Palm approach: comfort of the palm's facing (the inward normal) by direction, mixed by the
  // squared direction cosines. "Medial" faces the body's midline (the right palm facing -x).
  double facing_medial = 1.0;    // a squeeze from the sides
  double facing_up = 0.95;       // palm under the object
  double facing_down = 0.85;     // palm on top
  double facing_forward = 0.45;  // palm on the near side, pushing away from the body
  double facing_back = 0.35;     // palm behind the object, facing the body
  double facing_lateral = 0.05;  // palm facing outwards: the hand on the far side's face
  // Crossed arms: the right palm left of the left palm by c = x2 - x1; score 1 - ss(c; ok, max).
  double cross_ok_m = 0.02;
  double cross_max_m = 0.12;
  // Tilt of the line between the palms, phi = asin(u . y), u from the left to the right palm
  // (phi > 0: right hand higher). Tolerated up to tilt_ok + b with the right hand higher and
  // tilt_ok - b with the left one higher (b: the person's right-higher bias), falling to 0 over
  // the next (tilt_max - tilt_ok).
  double tilt_ok_rad = 0.20;
  double tilt_max_rad = 0.50;
  double good_threshold = 0.5;  // noise-free label: score >= this
};

/// One simulated person and the way they label.
struct Annotator {
  std::string handle;  // "sim-s<seed>-<nn>" in a crowd
  body::Person person;
  bool careless = false;                // fast, near-random labels (the diligence filter's target)
  double threshold_shift = 0.0;         // personal strictness: added to good_threshold
  double score_noise_sd = 0.08;         // sd of the perception noise added to each score
  double right_higher_bias_rad = 0.15;  // seed 000's tendency: right-higher tilts are tolerated
                                        // this much more, left-higher ones this much less
  double tolerance = 1.0;               // scales the ok/max bands of spread (wide), balance,
                                        // tipping, squeeze and tilt: > 1 lenient, < 1 strict
  double median_seconds = 22.0;         // median labelling time of an easy pair
  double seconds_log_sd = 0.45;         // sd of log(seconds) from label to label
  double careless_informed = 0.25;      // careless: chance a label follows the judgement at all
  double lapse_rate = 0.03;             // diligent: chance a label is the opposite of the judgement
  double activity = 1.0;                // relative share of the crowd's labels this person makes
};

/// How the population of annotators varies (draw_annotators).
struct PopulationOptions {
  double careless_share = 0.15;      // round(share x n) annotators are careless
  double threshold_shift_sd = 0.06;  // normal
  double score_noise_min = 0.04, score_noise_max = 0.12;  // uniform
  double right_higher_bias_mean_rad = 0.15;               // about 9 degrees
  double right_higher_bias_sd_rad = 0.04;
  double tolerance_log_sd = 0.2;          // log-normal personal tolerance around 1
  double diligent_median_seconds = 22.0;  // log-normal over people, log sd below
  double diligent_median_log_sd = 0.35;
  double careless_median_seconds = 1.5;
  double careless_median_log_sd = 0.2;
  double diligent_log_sd = 0.45;  // label-to-label sd of log(seconds)
  double careless_log_sd = 0.35;
  double activity_log_sd = 0.5;  // log-normal share of the labels
  double lapse_rate = 0.03;      // diligent people's slips (a wrong button)
};

/// `n` annotators: bodies from body::draw_person, personal noise from `options`; exactly
/// round(careless_share x n) of them careless, at random positions. Handles are
/// `handle_prefix` + two-digit (or wider) index from 01.
std::vector<Annotator> draw_annotators(std::size_t n, geometry::Random& rng,
                                       const PopulationOptions& options = {},
                                       const std::string& handle_prefix = "sim-");

/// Where the person holds the object, in the object's canonical frame.
struct BodyPlacement {
  Vec3 right_shoulder_m;  // shoulder joint centres
  Vec3 left_shoulder_m;
  double torso_front_z_m;  // the torso's front plane (z); the object lies at smaller z
  double carry_height_m;   // height of the centre of mass above the floor
  double floor_y_m;        // the floor's y in the object's frame
};

/// The standard carrying position for `person` and `scene` (docs/annotator.md).
BodyPlacement place_object(const body::Person& person, const ObjectScene& scene,
                           const AnnotatorModel& model = {});

/// The noise-free judgement of one pair: each factor in [0, 1] and the measures behind it.
struct Judgement {
  double score = 0.0;  // product of the factors, [0, 1]
  int label = 0;       // score >= AnnotatorModel::good_threshold
  // Factors.
  double reach = 0.0, spread = 0.0, balance = 0.0, tipping = 0.0, hold = 0.0, approach = 0.0,
         crossing = 0.0, tilt = 0.0;
  // Measures.
  double reach_ratio_right = 0.0, reach_ratio_left = 0.0;  // |grip - shoulder| / reach
  double lever_ratio_right = 0.0, lever_ratio_left = 0.0;  // horizontal part / reach
  double spread_m = 0.0;
  double imbalance = 0.0;    // |D| per unit weight
  double tip_lever_m = 0.0;  // including the sway term
  double squeeze = 0.0;      // needed squeeze per unit weight (infinity: cannot be held)
  double tilt_rad = 0.0;     // > 0: right palm higher
};

/// The annotator's judgement of the pair without personal noise, threshold shift or
/// carelessness (their own body is used). Throws InputError for a degenerate pair (palms
/// closer than 1 mm, a zero or non-finite normal).
Judgement judge_noise_free(const Annotator& annotator, const ObjectScene& scene,
                           const features::PalmContact& right, const features::PalmContact& left,
                           const AnnotatorModel& model = {});

/// One label as the annotator gives it.
struct Label {
  int label = 0;
  double seconds = 0.0;          // labelling time
  double perceived_score = 0.0;  // noise-free score + perception noise (diligent), clamped
  Judgement truth;               // the noise-free judgement
};

/// How the annotator labels an already judged pair: diligent ones compare the perceived score
/// (score + N(0, score_noise_sd)) with good_threshold + threshold_shift (and slip with
/// probability lapse_rate) and take log-normal
/// time around median_seconds (longer for pairs near their threshold); careless ones follow the
/// judgement with probability careless_informed, else toss a coin, in a few seconds.
Label label_judged(const Annotator& annotator, const Judgement& truth, geometry::Random& rng,
                   const AnnotatorModel& model = {});

/// judge_noise_free, then label_judged.
Label label(const Annotator& annotator, const ObjectScene& scene,
            const features::PalmContact& right, const features::PalmContact& left,
            geometry::Random& rng, const AnnotatorModel& model = {});

}  // namespace prehend::synth
