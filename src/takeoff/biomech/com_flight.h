#pragma once

// The flight of noisy (tracked) poses from the centre of mass: where its
// height follows a parabola under g, and where the floor holds it.
//
// A tracked foot is a poor witness of the instant it leaves the floor: its
// height is biased (the joint centre sits a few centimetres too high or too
// low, differently in each frame) and the tracker rounds its kink. The COM is
// a better one: in flight its height is z(t) = P(t), a parabola with the
// curvature -g fixed by physics; on the floor the floor can only push, so the
// supported COM lies above the flight's parabola carried back before the
// take-off (forward after the landing), by
//   r(d) = α d + β d²,  α, β >= 0,  d = time from the instant into the stance:
// α the velocity the push still had to add (the landing: had taken away),
// β = (a + g)/2 for a support acceleration a >= -g. The take-off t0 and the
// landing t1 are where the stance branches meet the flight's parabola.
//
// FitComFlight() fits this model, robustly (Huber's loss at `huber_k`
// robust standard deviations; each sample's prior weight, e.g. the tracking
// confidence, multiplies its term) and with the noise scale σ fixed from a
// first robust fit of the flight's core, to the samples in the search
// window (from `stance_time_s` before the take-off's range to as far after
// the landing's; others are not looked at): the flight's parabola over [t0, t1], each stance branch over the
// `stance_time_s` before t0 / after t1. Samples of the window that neither
// branch covers (the crouch long before the take-off) are left unexplained
// at the cost of a sample at the Huber threshold, so a later take-off does
// not gain by leaving the stance's samples out. For each (t0, t1) the
// linear parameters (the parabola's height and vertical velocity, α and β
// of each branch, the latter non-negative) are solved exactly; t0 and t1
// are scanned on a sub-frame grid, one at a time, a few passes.
//
// Why not the free-fall test of single frames: the support lifts the COM
// by only α Δt in the frame before the take-off, a fraction of a frame's
// noise; the fit weighs every sample of the branch at once.

#include <optional>
#include <utility>
#include <vector>

#include "takeoff/biomech/ballistic.h"

namespace takeoff {

// Options of FitComFlight().
struct ComFlightOptions {
  double gravity_mps2 = kStandardGravityMps2;  // g, fixed; > 0
  // Length of each stance branch, seconds (at least 2 frames are used); > 0.
  double stance_time_s = 0.1;
  double step_frames = 0.02;  // scan resolution of t0 and t1, in frames; > 0
  double huber_k = 1.345;     // Huber threshold, robust standard deviations; > 0
  double min_scale_m = 0.003;  // floor of the COM noise scale σ; > 0
  int passes = 3;              // scans of t0 then t1; >= 1
  void Check() const;          // throws InvalidOptions naming the field
};

// One valid frame's COM height.
struct ComHeightSample {
  double time_s = 0.0;
  double z_m = 0.0;
  double weight = 1.0;  // prior weight (tracking confidence); >= 0
};

// A search interval of an instant, seconds (first <= second).
using TimeRange = std::pair<double, double>;

// What FitComFlight() found.
struct ComFlightFit {
  bool valid = false;           // false when the window holds too few samples
  double takeoff_time_s = 0.0;  // t0 (the first sample's time without a take-off range)
  double landing_time_s = 0.0;  // t1 (the last sample's time without a landing range)
  double scale_m = 0.0;         // the noise scale σ used
  double cost = 0.0;            // robust cost at the optimum, in σ² units
  double takeoff_lift_mps = 0.0;  // α of the take-off's stance branch
  double landing_lift_mps = 0.0;  // α of the landing's stance branch
  // How much the velocity jump at each end lowers the cost (σ² units; the
  // model refitted with that end's α = 0, a smooth departure by β alone):
  // a likelihood ratio, > 4.5 is a jump shown at 3 σ. Where the floor's
  // force fades smoothly the COM cannot place the instant within a frame
  // (its departure from the parabola grows as d²), and only a kink does.
  double takeoff_kink_gain = 0.0;
  double landing_kink_gain = 0.0;
};

// Fits the model above to `samples` (time order, frame period
// `frame_time_s`). The take-off is sought in `takeoff_range` and the landing
// in `landing_range`; an end without a range has no stance branch (the
// flight runs to the first or last sample: a hand support there). The
// flight keeps at least 3 samples. Throws InvalidOptions on bad options or
// frame_time_s <= 0; returns valid = false when the samples cannot hold the
// model.
// `noise_scale_m` > 0 is the noise σ of the COM's height to use (e.g. its
// frame-to-frame jitter over the whole clip, ComHeightNoise()); 0: the
// robust scale of a first fit of the flight's core (which also holds any
// slow bias of the tracked shape in the air).
ComFlightFit FitComFlight(const std::vector<ComHeightSample>& samples, double frame_time_s,
                          const std::optional<TimeRange>& takeoff_range,
                          const std::optional<TimeRange>& landing_range,
                          const ComFlightOptions& options, double noise_scale_m = 0.0);

// The frame-to-frame noise σ of a series of COM heights at a constant frame
// rate (`z_m[i]` valid where `valid[i]`): 1.4826 · the median |second
// difference| / √6 over runs of three valid frames. Slow motion adds little
// to it (a second difference of the motion is its acceleration times Δt²),
// so over a clip that is mostly stance it is the jitter; 0 without triples.
double ComHeightNoise(const std::vector<double>& z_m, const std::vector<bool>& valid);

}  // namespace takeoff
