#pragma once

// Foot contact per frame from the height of the feet.
//
// Each foot has two keypoints, ankle and toe. A keypoint's clearance is its
// height minus its own standing reference height; the reference is the
// `reference_quantile` of that keypoint's height over all valid frames (the
// athlete stands or pushes off for much of any clip), so a joint centre that
// sits 8 cm above the floor when standing has clearance 0 then. A foot is in
// contact when its smaller clearance (heights smoothed by a Savitzky–Golay
// filter) is below `clearance_threshold_m` and that keypoint's vertical speed
// is below `max_vertical_speed_mps`. Lost frames have no contact state.
//
// Hand support (a flic-flac's, a handspring's) is detected too, since a
// flight of the feet that the hands interrupt is two ballistic arcs, not
// one: a hand is down when its wrist is lower than `hand_max_height_m` above
// the floor (z = 0) and nearly still, i.e. its speed towards the previous
// or the next valid frame (whichever is smaller) is below
// `hand_max_speed_mps`. The loose test errs towards support at the frames
// next to a touch; jump_metrics.h finds the sub-frame instants.

#include <array>
#include <vector>

#include "takeoff/motion/body_sample.h"
#include "takeoff/motion/savitzky_golay.h"

namespace takeoff {

// Options of DetectFootContact().
struct FootContactOptions {
  double clearance_threshold_m = 0.04;  // a foot lower than this above standing is down; > 0
  double max_vertical_speed_mps = 1.0;  // a foot moving faster vertically is not down; > 0
  double reference_quantile = 0.1;      // of each foot keypoint's height; in [0, 1]
  SavitzkyGolayFilter::Options smoothing = {.half_window = 2, .polynomial_order = 2};
  // A wrist lower than this above the floor may be on it (a hand on its
  // fingertips puts the wrist about one hand length up: 0.13-0.21 m); > 0.
  double hand_max_height_m = 0.3;
  double hand_max_speed_mps = 0.5;  // a planted hand's wrist moves slower than this; > 0
  void Check() const;  // throws InvalidOptions naming the field
};

// One frame's contact state.
struct FootContact {
  bool valid = false;              // the frame was valid; the fields below are set only then
  bool left = false;               // left foot on the floor
  bool right = false;              // right foot on the floor
  double left_clearance_m = 0.0;   // smaller smoothed clearance of left ankle and toe
  double right_clearance_m = 0.0;  // same for the right foot
  double raw_clearance_m = 0.0;    // smallest unsmoothed clearance of the four foot keypoints
  bool left_hand = false;          // left hand on the floor (its wrist low and still)
  bool right_hand = false;         // right hand on the floor
  // Whether any foot is on the floor.
  bool any() const { return left || right; }
  // Whether any hand is on the floor.
  bool hands() const { return left_hand || right_hand; }
};

// Foot keypoints in the order of FootContactSeries::reference_height_m.
inline constexpr std::array<Keypoint, 4> kFootKeypoints = {
    Keypoint::kLeftAnkle, Keypoint::kLeftToe, Keypoint::kRightAnkle, Keypoint::kRightToe};

// Contact states of a whole series.
struct FootContactSeries {
  std::vector<FootContact> frames;             // one per frame
  std::array<double, 4> reference_height_m{};  // standing heights of kFootKeypoints
  double clearance_threshold_m = 0.0;          // the threshold used
  // Clearance of foot keypoint `k` (index into kFootKeypoints) in `sample`.
  double Clearance(const BodySample& sample, int k) const {
    return sample.at(kFootKeypoints[k]).z() - reference_height_m[k];
  }
};

// Contact per frame. Throws InvalidOptions on bad options.
FootContactSeries DetectFootContact(const BodySeries& series, const FootContactOptions& options);

}  // namespace takeoff
