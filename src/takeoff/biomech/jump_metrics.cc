#include "takeoff/biomech/jump_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "takeoff/biomech/rotation.h"
#include "takeoff/core/error.h"
#include "takeoff/core/statistics.h"

namespace takeoff {
namespace {

// Frame classes for the flight search.
enum class FrameState { kContact, kAir, kLost };

// Noise-robust sub-frame instant of leaving (`rising`) or reaching the
// floor from frames [begin, end]: for each frame whose feet are between
// `liftoff_min_clearance_m` and `liftoff_max_clearance_m` above the floor,
// where the fitted trajectory had risen (or will fall) by that clearance,
// i.e. the feet taken to move with the COM; the median over frames.
std::optional<double> ParabolaInstant(const BodySeries& series, const FootContactSeries& contact,
                                      const BallisticFit& fit, int begin, int end, bool rising,
                                      const JumpMetricsOptions& options) {
  const double apex_time = fit.ApexTime();
  std::vector<double> instants;
  std::optional<double> lowest_instant;  // from the lowest frame above the range, if none in it
  double lowest_clearance = std::numeric_limits<double>::infinity();
  for (int f = std::max(begin, 0); f <= std::min(end, series.size() - 1); ++f) {
    const FootContact& c = contact.frames[f];
    if (!c.valid) continue;
    const double t = series.samples[f].time_s;
    if (rising ? t >= apex_time : t <= apex_time) continue;
    const double clearance = c.raw_clearance_m;
    if (clearance < options.liftoff_min_clearance_m) continue;
    const std::optional<double> instant =
        fit.TimeAtHeight(fit.PositionAt(t).z() - clearance, rising);
    if (!instant) continue;
    if (clearance <= options.liftoff_max_clearance_m) {
      instants.push_back(*instant);
    } else if (clearance < lowest_clearance) {
      lowest_clearance = clearance;
      lowest_instant = instant;
    }
  }
  if (instants.empty()) return lowest_instant;
  return Median(instants);
}

// Noise of the foot keypoints' heights, metres: from the second differences
// of each foot keypoint's height over frames where that foot rests (a foot
// at rest has none but its noise; std of a second difference = sqrt(6) σ),
// robustly (median absolute value / 0.6745).
double FootNoise(const BodySeries& series, const FootContactSeries& contact) {
  std::vector<double> values;
  for (int f = 1; f + 1 < series.size(); ++f) {
    const FootContact& c0 = contact.frames[f - 1];
    const FootContact& c1 = contact.frames[f];
    const FootContact& c2 = contact.frames[f + 1];
    if (!c0.valid || !c1.valid || !c2.valid) continue;
    for (int k = 0; k < 4; ++k) {
      const bool left = k < 2;
      if (!(left ? c0.left && c1.left && c2.left : c0.right && c1.right && c2.right)) continue;
      const Keypoint id = kFootKeypoints[k];
      values.push_back(std::abs(series.samples[f + 1].at(id).z() -
                                2.0 * series.samples[f].at(id).z() +
                                series.samples[f - 1].at(id).z()));
    }
  }
  if (values.empty()) return 0.0;
  return Median(values) / 0.6745 / std::sqrt(6.0);
}

// Angular velocity (world frame, rad/s) of the whole body about its COM
// over the airborne frames from q on in direction `dir` (+1 later, -1
// earlier): the rotation that best carries the keypoints' offsets from the
// COM at q onto those `kSpinFrames` frames on (least squares, Kabsch),
// over the time between them. The whole body, not the trunk alone: a pike
// folds the trunk onto the legs without turning the body. Zero when those
// frames are lost.
Eigen::Vector3d SpinAfter(const BodySeries& series, int q, int dir) {
  constexpr int kSpinFrames = 2;  // two frames average the noise of one
  const BodySample& sq = series.samples[q];
  for (int m = kSpinFrames; m >= 1; --m) {
    const int r = q + dir * m;
    if (r < 0 || r >= series.size() || !series.samples[r].valid) continue;
    const BodySample& sr = series.samples[r];
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (int k = 0; k < kNumKeypoints; ++k) {
      covariance += (sr.keypoints_in_world[k] - sr.com_in_world) *
                    (sq.keypoints_in_world[k] - sq.com_in_world).transpose();
    }
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                                Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d correction = Eigen::Matrix3d::Identity();
    correction(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
    const Eigen::Matrix3d r_from_q = svd.matrixU() * correction * svd.matrixV().transpose();
    const Eigen::AngleAxisd delta(r_from_q);
    return delta.axis() * delta.angle() / (sr.time_s - sq.time_s);
  }
  return Eigen::Vector3d::Zero();
}

// Sub-frame instant at which keypoint `k` leaves (`rising`) or reaches
// (falling) its support, from the kink in its height between two branches:
// the support branch, its height at the support frame e extended by its
// slope towards the frame beyond (the toe rolls on its tip while pushing),
// and the flight branch, the fitted COM height plus the keypoint's offset
// from it at the nearest airborne frame q = e ± 1, turned with the body's
// angular velocity there (over the fraction of a frame between them the
// body moves nearly rigidly: its shape barely changes, while the COM moves
// by its full take-off speed and the body turns at its take-off spin). The instant is where the branches cross
// between t_e and t_q. When the keypoint is already above its support line
// at e, or still on it at q (within `tolerance`: the support line is
// extrapolated over a frame), the pair moves by one frame (at most
// `max_shift` times). nullopt when a frame is lost or nothing crosses.
std::optional<double> KinkInstant(const BodySeries& series, const BallisticFit& fit, Keypoint k,
                                  int edge, bool rising, int max_shift, double tolerance,
                                  bool may_go_back) {
  const int n = series.size();
  const int dir = rising ? 1 : -1;  // from the support towards the air
  int e = edge;
  int moved = 0;  // +1 after moving into the air, -1 after moving back
  std::optional<double> fallback;
  for (int attempt = 0; attempt <= max_shift; ++attempt) {
    const int q = e + dir;
    const int before = e - dir;
    if (e < 0 || e >= n || q < 0 || q >= n) return fallback;
    const BodySample& se = series.samples[e];
    const BodySample& sq = series.samples[q];
    if (!se.valid || !sq.valid) return fallback;
    const double te = se.time_s;
    const double he = se.at(k).z();
    double slope = 0.0;  // of the support line, from e and the frame before it
    if (before >= 0 && before < n && series.samples[before].valid) {
      const BodySample& sb = series.samples[before];
      slope = (he - sb.at(k).z()) / (te - sb.time_s);
    }
    const Eigen::Vector3d spin = SpinAfter(series, q, dir);
    auto turned = [&](const Eigen::Vector3d& v, double dt) -> Eigen::Vector3d {
      const Eigen::Vector3d turn = spin * dt;
      const double angle = turn.norm();
      return angle < 1e-12 ? v : Eigen::Vector3d(Eigen::AngleAxisd(angle, turn / angle) * v);
    };
    const Eigen::Vector3d offset = sq.at(k) - fit.PositionAt(sq.time_s);
    auto gap = [&](double t) {  // flight branch above the support branch
      return fit.PositionAt(t).z() + turned(offset, t - sq.time_s).z() - (he + slope * (t - te));
    };
    const double tq = sq.time_s;
    const double gap_e = gap(te), gap_q = gap(tq);
    if (gap_e <= 0.0 && gap_q > 0.0) {
      double on = te, off = tq;  // gap(on) <= 0 < gap(off)
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (on + off);
        (gap(mid) > 0.0 ? off : on) = mid;
      }
      const double root = 0.5 * (on + off);
      // e lies on the flight branch after a move into the air: it was the
      // barely-off frame of the previous pair, whose root holds.
      if (moved > 0 && fallback && gap_e > -tolerance) return fallback;
      if (moved == 0 && may_go_back && gap_e > -tolerance) {
        // e itself lies on the flight branch: it may be the first frame
        // off the floor. The pair before it decides.
        fallback = root;
        moved = -1;
        e = before;
        continue;
      }
      if (gap_q > tolerance || moved < 0) return root;
      // q is barely above the line: it may still be on its support. Keep
      // this root unless the next pair shows the kink further on.
      fallback = root;
      moved = 1;
      e = q;
      continue;
    }
    if (gap_q <= 0.0) {  // still on the support at q: the kink is further on
      if (moved < 0) return fallback;
      moved = 1;
      e = q;
      continue;
    }
    // gap_e > 0: already off the support at e.
    if (fallback) return fallback;  // e was the barely-off frame of the previous pair
    if (gap_e <= tolerance) {
      if (moved != 0 || !may_go_back) return te;
      // e lies on the flight branch: the pair before it decides, and
      // without a kink there e itself holds.
      fallback = te;
      moved = -1;
      e = before;
      continue;
    }
    // Well above: the flight branch does not hold back to e (the body
    // changed shape or turned faster than the spin says); e rested on the
    // floor, so the instant is no earlier than it.
    if (moved == 0) return te;
    return fallback;
  }
  return fallback;
}

// The take-off (`rising`: the last foot to leave) or landing (the first
// foot to touch) instant from the feet on the floor at the edge frame: per
// foot its lower keypoint, if it is within the contact clearance there.
std::optional<double> FeetInstant(const BodySeries& series, const FootContactSeries& contact,
                                  const BallisticFit& fit, int edge, bool rising,
                                  const JumpMetricsOptions& options) {
  if (edge < 0 || edge >= series.size() || !series.samples[edge].valid) return std::nullopt;
  const BodySample& s = series.samples[edge];
  std::optional<double> result;
  for (int foot = 0; foot < 2; ++foot) {
    const int lower = contact.Clearance(s, 2 * foot) <= contact.Clearance(s, 2 * foot + 1)
                          ? 2 * foot
                          : 2 * foot + 1;
    if (contact.Clearance(s, lower) >= contact.clearance_threshold_m) continue;
    // The contact states also weigh the smoothed speed of both foot points;
    // the support branch starts at the last (first) frame where this
    // keypoint still rests, i.e. moved less than the support tolerance.
    int e = edge;
    const int dir = rising ? 1 : -1;
    const Keypoint keypoint = kFootKeypoints[lower];
    for (int m = 0; m < options.instant_search_frames; ++m) {
      const int next = e + dir;
      if (next < 0 || next >= series.size() || !series.samples[next].valid) break;
      if (std::abs(series.samples[next].at(keypoint).z() - series.samples[e].at(keypoint).z()) >
          options.support_tolerance_m) {
        break;
      }
      e = next;
    }
    const std::optional<double> instant =
        KinkInstant(series, fit, kFootKeypoints[lower], e, rising, options.instant_search_frames,
                    options.support_tolerance_m, /*may_go_back=*/true);
    if (!instant) continue;
    if (!result || (rising ? *instant > *result : *instant < *result)) result = instant;
  }
  return result;
}

// The instant the hands leave (`rising`) or reach the floor, from the wrists
// down at the support frame `edge`; the mirror of FeetInstant().
std::optional<double> HandsInstant(const BodySeries& series, const FootContactSeries& contact,
                                   const BallisticFit& fit, int edge, bool rising,
                                   const JumpMetricsOptions& options) {
  if (edge < 0 || edge >= series.size() || !contact.frames[edge].valid) return std::nullopt;
  std::optional<double> result;
  const FootContact& c = contact.frames[edge];
  for (const auto& [down, wrist] : {std::pair{c.left_hand, Keypoint::kLeftWrist},
                                    std::pair{c.right_hand, Keypoint::kRightWrist}}) {
    if (!down) continue;
    const std::optional<double> instant =
        KinkInstant(series, fit, wrist, edge, rising, options.instant_search_frames,
                    options.support_tolerance_m, /*may_go_back=*/true);
    if (!instant) continue;
    if (!result || (rising ? *instant > *result : *instant < *result)) result = instant;
  }
  return result;
}

// Interpolated instant where the raw clearance crosses the lift-off
// clearance between the last frame below it and the first frame above it
// (`rising`), or the reverse, searching frames [begin, end].
double ThresholdInstant(const BodySeries& series, const FootContactSeries& contact, int begin,
                        int end, bool rising, const JumpMetricsOptions& options) {
  const double level = options.liftoff_min_clearance_m;
  int below = -1, above = -1;
  for (int f = std::max(begin, 0); f + 1 <= std::min(end, series.size() - 1); ++f) {
    const FootContact& c0 = contact.frames[f];
    const FootContact& c1 = contact.frames[f + 1];
    if (!c0.valid || !c1.valid) continue;
    const bool crosses = rising ? (c0.raw_clearance_m < level && c1.raw_clearance_m >= level)
                                : (c0.raw_clearance_m >= level && c1.raw_clearance_m < level);
    if (crosses) {
      below = f;
      above = f + 1;
      if (!rising) break;  // the first crossing down; for rising keep the last one up
    }
  }
  if (below < 0) {
    return 0.5 * (series.samples[std::max(begin, 0)].time_s +
                  series.samples[std::min(end, series.size() - 1)].time_s);
  }
  const double c0 = contact.frames[below].raw_clearance_m;
  const double c1 = contact.frames[above].raw_clearance_m;
  const double fraction = std::clamp((level - c0) / (c1 - c0), 0.0, 1.0);
  const double t0 = series.samples[below].time_s;
  return t0 + fraction * (series.samples[above].time_s - t0);
}

// Largest horizontal distance between the foot keypoints on the floor.
double BaseOfSupport(const BodySample& sample, const FootContactSeries& contact) {
  std::vector<Eigen::Vector2d> points;
  for (int k = 0; k < 4; ++k) {
    if (contact.Clearance(sample, k) < contact.clearance_threshold_m) {
      points.push_back(sample.at(kFootKeypoints[k]).head<2>());
    }
  }
  double extent = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    for (size_t j = i + 1; j < points.size(); ++j) {
      extent = std::max(extent, (points[i] - points[j]).norm());
    }
  }
  return extent;
}

// Angle between the two thighs (hip → knee).
double SplitAngle(const BodySample& sample) {
  const Eigen::Vector3d left = sample.at(Keypoint::kLeftKnee) - sample.at(Keypoint::kLeftHip);
  const Eigen::Vector3d right = sample.at(Keypoint::kRightKnee) - sample.at(Keypoint::kRightHip);
  if (left.norm() < 1e-9 || right.norm() < 1e-9) return 0.0;
  return std::atan2(left.cross(right).norm(), left.dot(right));
}

// Frames cut off the ends of a fit, and the supported frame next to each end.
struct SupportedEnds {
  int front = 0, back = 0;             // frames cut
  double front_instant_s = 0.0, back_instant_s = 0.0;  // where the COM left free fall
};

// Free fall check for noisy poses: a supported COM (on the floor before the
// take-off or after the landing) stays above the flight's parabola, by
// (a + g) Δt² / 2 for a support acceleration a. Cuts the frames at one end
// of `fit_frames` (`back`: the last ones) while the two outermost both lie
// more than 3 robust standard deviations (1.4826 · MAD of the residuals of
// the middle half of the frames) above the refitted parabola, keeping at
// least `min_frames` and half of the frames, and only while the outermost
// frame's feet are within `max_clearance_m` of the floor (a contact the
// feet nearly show; with the feet high the support is the hands); refits
// `fit`. Returns the number cut.
int TrimSupportedEnd(const BodySeries& series, const FootContactSeries& contact,
                     double max_clearance_m, double g, int min_frames, bool back,
                     std::vector<int>* fit_frames, BallisticFit* fit, double* instant_s) {
  constexpr double kSigmas = 3.0;
  constexpr double kMinScaleM = 0.002;  // below this the poses are exact enough
  const size_t keep = std::max<size_t>(static_cast<size_t>(min_frames),
                                       (fit_frames->size() + 1) / 2);
  int cut = 0;
  std::vector<int> cut_frames;  // outermost first
  std::vector<double> times, residuals;
  std::vector<Eigen::Vector3d> positions;
  while (fit_frames->size() > std::max<size_t>(keep, 3)) {
    residuals.clear();
    for (const int k : *fit_frames) {
      residuals.push_back(series.samples[k].com_in_world.z() -
                          fit->PositionAt(series.samples[k].time_s).z());
    }
    // Scale from the middle half of the flight, which is airborne.
    const size_t quarter = residuals.size() / 4;
    std::vector<double> deviations(residuals.begin() + quarter, residuals.end() - quarter);
    const double centre = Median(deviations);
    for (double& d : deviations) d = std::abs(d - centre);
    const double scale = std::max(1.4826 * Median(deviations), kMinScaleM);
    const size_t n = residuals.size();
    const double outer = back ? residuals[n - 1] : residuals[0];
    const double inner = back ? residuals[n - 2] : residuals[1];
    if (!(outer > kSigmas * scale && inner > kSigmas * scale)) break;
    // Only the feet: a support with the feet high is the hands (or noise).
    const FootContact& c = contact.frames[back ? fit_frames->back() : fit_frames->front()];
    if (std::min(c.left_clearance_m, c.right_clearance_m) > max_clearance_m) break;
    if (back) {
      cut_frames.push_back(fit_frames->back());
      fit_frames->pop_back();
    } else {
      cut_frames.push_back(fit_frames->front());
      fit_frames->erase(fit_frames->begin());
    }
    ++cut;
    times.clear();
    positions.clear();
    for (const int k : *fit_frames) {
      times.push_back(series.samples[k].time_s);
      positions.push_back(series.samples[k].com_in_world);
    }
    *fit = FitBallistic(times, positions, g);
  }
  if (cut > 0) {
    // The contact instant t_c: a support that starts at t_c lifts the COM
    // above the parabola by k (t − t_c)² / 2, so sqrt(residual) is a line
    // in t through t_c; fitted over the innermost cut frames (up to 4).
    // A support must lift the COM by 3 σ on two frames to be cut, so at high
    // frame rates t_c may lie a frame or two inside the fit; it is not
    // sought there (see below).
    constexpr int kKinkFrames = 4;
    double sw = 0, st = 0, sr = 0, stt = 0, str = 0;
    int used = 0;
    for (int i = cut - 1; i >= 0 && used < kKinkFrames; --i, ++used) {
      const BodySample& sample = series.samples[cut_frames[i]];
      const double r = sample.com_in_world.z() - fit->PositionAt(sample.time_s).z();
      const double root = std::sqrt(std::max(r, 0.0));
      sw += 1;
      st += sample.time_s;
      sr += root;
      stt += sample.time_s * sample.time_s;
      str += sample.time_s * root;
    }
    const double inner_cut_s = series.samples[cut_frames.back()].time_s;
    const double kept_s = series.samples[back ? fit_frames->back() : fit_frames->front()].time_s;
    *instant_s = 0.5 * (inner_cut_s + kept_s);
    const double denominator = sw * stt - st * st;
    if (used >= 2 && std::abs(denominator) > 0.0) {
      const double slope = (sw * str - st * sr) / denominator;
      const double intercept = (sr - slope * st) / sw;
      // Away from the flight the residual grows: the slope has that sign.
      if (back ? slope > 0.0 : slope < 0.0) {
        // Kept between the last free frame and the first supported one: with
        // noisy poses the extrapolation beyond them is not to be trusted.
        *instant_s = std::clamp(-intercept / slope, std::min(kept_s, inner_cut_s),
                                std::max(kept_s, inner_cut_s));
      }
    }
  }
  return cut;
}

double MedianOfThree(double a, double b, double c) {
  return std::max(std::min(a, b), std::min(std::max(a, b), c));
}

// A sample's prior weight in the fits of noisy poses: its tracking
// confidence (1 for truth poses), in [0, 1].
double PriorWeight(const BodySample& sample) { return std::clamp(sample.confidence, 0.0, 1.0); }

// Robust ballistic fit of the COM over `frames` (valid), each weighted by
// its confidence (ballistic.h).
BallisticFit RobustComFit(const BodySeries& series, const std::vector<int>& frames, double g,
                          std::vector<double>* huber_weights = nullptr) {
  std::vector<double> times, weights;
  std::vector<Eigen::Vector3d> positions;
  for (const int k : frames) {
    times.push_back(series.samples[k].time_s);
    positions.push_back(series.samples[k].com_in_world);
    weights.push_back(std::max(PriorWeight(series.samples[k]), 1e-3));
  }
  RobustBallisticOptions robust;
  robust.gravity_mps2 = g;
  return FitBallisticRobust(times, positions, weights, robust, huber_weights);
}

// How fast the COM over `frames` falls, as a fraction of g (1 in free
// flight, about 0 on the floor), with its standard error: z = c0 + c1 t +
// c2 t² fitted by Huber IRLS (prior weights the confidences, σ = 1.4826 ·
// the median |residual| of the quadratic itself, so a COM that is not
// ballistic is not judged by a ballistic fit's misfit), fraction = -2 c2 / g,
// the error in sandwich form. nullopt for fewer than 5 frames.
struct FallFraction {
  double fraction = 0.0;
  double standard_error = 0.0;
};
std::optional<FallFraction> MeasureFall(const BodySeries& series, const std::vector<int>& frames,
                                        double g) {
  const size_t n = frames.size();
  if (n < 5) return std::nullopt;
  double mean_t = 0.0;
  for (const int k : frames) mean_t += series.samples[k].time_s;
  mean_t /= static_cast<double>(n);
  std::vector<double> prior(n), weights(n), residuals(n), absolute(n);
  for (size_t i = 0; i < n; ++i) {
    prior[i] = std::max(PriorWeight(series.samples[frames[i]]), 1e-3);
    weights[i] = prior[i];
  }
  constexpr double kHuber = 1.345;
  constexpr double kMinScaleM = 0.002;
  Eigen::Matrix3d inverse;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double scale = kMinScaleM;
  for (int pass = 0; pass < 6; ++pass) {
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < n; ++i) {
      const BodySample& s = series.samples[frames[i]];
      const double dt = s.time_s - mean_t;
      const Eigen::Vector3d x(1.0, dt, dt * dt);
      normal.noalias() += weights[i] * x * x.transpose();
      rhs.noalias() += weights[i] * s.com_in_world.z() * x;
    }
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(normal);
    if (!lu.isInvertible()) return std::nullopt;
    inverse = lu.inverse();
    c = inverse * rhs;
    for (size_t i = 0; i < n; ++i) {
      const BodySample& s = series.samples[frames[i]];
      const double dt = s.time_s - mean_t;
      residuals[i] = s.com_in_world.z() - (c[0] + c[1] * dt + c[2] * dt * dt);
      absolute[i] = std::abs(residuals[i]);
    }
    std::nth_element(absolute.begin(), absolute.begin() + n / 2, absolute.end());
    scale = std::max(1.4826 * absolute[n / 2], kMinScaleM);
    for (size_t i = 0; i < n; ++i) {
      const double u = std::abs(residuals[i]) / scale;
      weights[i] = prior[i] * (u <= kHuber ? 1.0 : kHuber / u);
    }
  }
  Eigen::Matrix3d meat = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const double dt = series.samples[frames[i]].time_s - mean_t;
    const Eigen::Vector3d x(1.0, dt, dt * dt);
    meat.noalias() += weights[i] * weights[i] * x * x.transpose();
  }
  const double variance = scale * scale * (inverse * meat * inverse)(2, 2);
  return FallFraction{-2.0 * c.z() / g, 2.0 * std::sqrt(std::max(variance, 0.0)) / g};
}

// Whether an arc (its fit frames) is a foot lift on the floor rather than a
// flight (JumpMetricsOptions::min_fall_fraction): its COM is shown to fall
// slower than min_fraction g (below it, and free fall more than 3 standard
// errors away), and no half of its frames (the first, the middle or the
// last) is shown to fall faster than that. A real flight falls freely at
// least in part, however far off the feet put its ends, and a flight over
// hands the contact missed (a flic-flac seen as one arc) in its first or
// last half; a foot lift on the floor nowhere.
bool IsFootLift(const BodySeries& series, const std::vector<int>& frames, double g,
                double min_fraction) {
  const std::optional<FallFraction> whole = MeasureFall(series, frames, g);
  if (!whole || !(whole->fraction < min_fraction &&
                  1.0 - whole->fraction > 3.0 * whole->standard_error)) {
    return false;
  }
  const size_t n = frames.size();
  for (const size_t begin : {size_t{0}, n / 4, n - n / 2}) {
    const std::vector<int> part(frames.begin() + begin, frames.begin() + begin + n / 2);
    const std::optional<FallFraction> fall = MeasureFall(series, part, g);
    if (fall && fall->fraction - 3.0 * fall->standard_error > min_fraction) return false;
  }
  return true;
}

// Noisy poses: the take-off and landing instants from the COM
// (com_flight.h). `lower` is the first frame the take-off may rest on and
// `earliest` the first the stance may (after the previous landing), `a`
// and `b` the feet's last contact frame before and first after the flight
// (or the innermost frame the free-fall check cut: `a_cut`, `b_cut`),
// [front_first, front_last] and [back_first, back_last] the airborne frames
// of the first and last arc (the same for one arc). With hand supports the
// first arc gives the take-off and the last the landing, each on its own.
struct ComInstants {
  std::optional<double> takeoff_s, landing_s;
};
ComInstants ComKinkInstants(const BodySeries& series, int earliest, int lower, int a, int b,
                            bool a_cut, bool b_cut, int front_first, int front_last,
                            int back_first, int back_last, double noise_m,
                            const JumpMetricsOptions& options) {
  const int n = series.size();
  const double frame_s = 1.0 / series.fps;
  const double half = std::max(options.com_search_time_s, options.instant_search_frames * frame_s);
  const double reach = half + std::max(options.com_flight.stance_time_s, 2.0 * frame_s);
  const bool one_arc = front_first == back_first;
  auto time = [&](int k) { return series.samples[k].time_s; };
  auto samples_in = [&](double from_s, double to_s) {
    std::vector<ComHeightSample> samples;
    for (int k = std::max(earliest, 0); k < n; ++k) {
      const BodySample& s = series.samples[k];
      if (s.time_s > to_s) break;
      if (!s.valid || s.time_s < from_s || PriorWeight(s) <= 0.0) continue;
      samples.push_back({s.time_s, s.com_in_world.z(), PriorWeight(s)});
    }
    return samples;
  };
  // The instants are sought within `half` of the edges `a` and `b`, the
  // take-off at least `margin` before the arc's highest COM (median of
  // three frames, so one frame's spike is not the apex), the landing as
  // long after it.
  auto apex_time = [&](int first, int last) {
    double best_z = -std::numeric_limits<double>::infinity();
    double best_t = 0.5 * (time(first) + time(last));
    for (int k = first; k <= last; ++k) {
      double z[3];
      int m = 0;
      for (int j = std::max(k - 1, first); j <= std::min(k + 1, last); ++j) {
        if (series.samples[j].valid) z[m++] = series.samples[j].com_in_world.z();
      }
      if (!series.samples[k].valid || m == 0) continue;
      // The median of three (of two, the higher; of one, itself).
      const double middle = m == 3 ? MedianOfThree(z[0], z[1], z[2])
                                   : (m == 2 ? std::max(z[0], z[1]) : z[0]);
      if (middle > best_z) {
        best_z = middle;
        best_t = time(k);
      }
    }
    return best_t;
  };
  const double margin = std::max(options.com_flight.stance_time_s, 2.0 * frame_s);
  std::optional<TimeRange> takeoff_range, landing_range;
  // An end the free-fall check cut (TrimSupportedEnd()) is only refined:
  // the COM showed its support there, and further in may be another arc
  // (hands the contact missed).
  const double before_a = a_cut ? frame_s : half, after_a = a_cut ? 2.0 * frame_s : half;
  const double before_b = b_cut ? 2.0 * frame_s : half, after_b = b_cut ? frame_s : half;
  const TimeRange t0{std::max(time(a) - before_a, time(std::max(lower, 0))),
                     std::min(time(a) + after_a, apex_time(front_first, front_last) - margin)};
  const TimeRange t1{std::max(time(b) - before_b, apex_time(back_first, back_last) + margin),
                     std::min(time(b) + after_b, time(n - 1))};
  if (t0.first <= t0.second) takeoff_range = t0;
  if (t1.first <= t1.second) landing_range = t1;
  // An instant is kept only where the stance branch leaves the parabola
  // with a velocity jump the samples show (JumpMetricsOptions::min_kink_gain).
  auto sharp = [&](double gain) { return gain > options.min_kink_gain; };
  ComInstants result;
  if (one_arc) {
    if (!takeoff_range || !landing_range) return result;
    const ComFlightFit fit =
        FitComFlight(samples_in(t0.first - reach, t1.second + reach), frame_s, takeoff_range,
                     landing_range, options.com_flight, noise_m);
    if (!fit.valid) return result;
    if (getenv("TAKEOFF_DEBUG")) fprintf(stderr, "GAIN %.2f %.2f lift %.2f %.2f scale %.3f t %.2f %.2f\n", fit.takeoff_kink_gain, fit.landing_kink_gain, fit.takeoff_lift_mps, fit.landing_lift_mps, fit.scale_m, fit.takeoff_time_s*series.fps, fit.landing_time_s*series.fps);
    if (sharp(fit.takeoff_kink_gain)) result.takeoff_s = fit.takeoff_time_s;
    if (sharp(fit.landing_kink_gain)) result.landing_s = fit.landing_time_s;
    return result;
  }
  if (takeoff_range) {
    const ComFlightFit fit = FitComFlight(samples_in(t0.first - reach, time(front_last)), frame_s,
                                          takeoff_range, std::nullopt, options.com_flight, noise_m);
    if (fit.valid && sharp(fit.takeoff_kink_gain)) result.takeoff_s = fit.takeoff_time_s;
  }
  if (landing_range) {
    const ComFlightFit fit = FitComFlight(samples_in(time(back_first), t1.second + reach),
                                          frame_s, std::nullopt, landing_range, options.com_flight, noise_m);
    if (fit.valid && sharp(fit.landing_kink_gain)) result.landing_s = fit.landing_time_s;
  }
  return result;
}

// Sets the honest-number flags of a measured jump (JumpMetricsOptions).
void FlagLowConfidence(const BodySeries& series, const JumpMetricsOptions& options,
                       JumpMetrics* jump) {
  int lost = 0, unsure = 0;
  for (int k = std::max(jump->takeoff_frame, 0);
       k <= std::min(jump->landing_frame, series.size() - 1); ++k) {
    const BodySample& s = series.samples[k];
    if (!s.valid) {
      ++lost;
    } else if (s.confidence < options.min_frame_confidence) {
      ++unsure;
    } else {
      continue;
    }
    jump->low_confidence_frames.push_back(k);
  }
  auto reason = [&](const std::string& text) { jump->low_confidence_reasons.push_back(text); };
  char text[160];
  if (lost > 0) {
    std::snprintf(text, sizeof(text), "%d lost frame(s) between take-off and landing", lost);
    reason(text);
  }
  if (unsure > 0) {
    std::snprintf(text, sizeof(text), "%d frame(s) with tracking confidence below %.2f", unsure,
                  options.min_frame_confidence);
    reason(text);
  }
  const double residual =
      std::max(jump->flight_fit.rms_residual_m, jump->landing_fit.rms_residual_m);
  if (residual > options.max_fit_residual_m) {
    std::snprintf(text, sizeof(text), "COM %.1f cm RMS off the ballistic fit (over %.1f cm)",
                  100.0 * residual, 100.0 * options.max_fit_residual_m);
    reason(text);
  }
  if (jump->takeoff_method == InstantMethod::kThresholdCrossing) {
    reason("take-off instant from the clearance threshold, not the flight");
  }
  if (jump->landing_method == InstantMethod::kThresholdCrossing) {
    reason("landing instant from the clearance threshold, not the flight");
  }
  if (jump->takeoff_method == InstantMethod::kComDeparture) {
    reason("take-off instant where the COM leaves free fall: the feet left earlier");
  }
  if (jump->landing_method == InstantMethod::kComDeparture) {
    reason("landing instant where the COM leaves free fall: the feet touched later");
  }
  jump->low_confidence = !jump->low_confidence_reasons.empty();
}

}  // namespace

void JumpMetricsOptions::Check() const {
  CheckOption(gravity_mps2 > 0.0, "gravity_mps2", gravity_mps2, "gravity_mps2 > 0");
  CheckOption(min_flight_time_s >= 0.0, "min_flight_time_s", min_flight_time_s,
              "min_flight_time_s >= 0");
  CheckOption(min_flight_frames >= 2, "min_flight_frames", min_flight_frames,
              "min_flight_frames >= 2");
  CheckOption(liftoff_min_clearance_m > 0.0, "liftoff_min_clearance_m", liftoff_min_clearance_m,
              "liftoff_min_clearance_m > 0");
  CheckOption(liftoff_max_clearance_m > liftoff_min_clearance_m, "liftoff_max_clearance_m",
              liftoff_max_clearance_m, "liftoff_max_clearance_m > liftoff_min_clearance_m");
  CheckOption(support_tolerance_m >= 0.0, "support_tolerance_m", support_tolerance_m,
              "support_tolerance_m >= 0");
  CheckOption(instant_search_frames >= 1, "instant_search_frames", instant_search_frames,
              "instant_search_frames >= 1");
  CheckOption(com_search_time_s > 0.0, "com_search_time_s", com_search_time_s,
              "com_search_time_s > 0");
  com_flight.Check();
  CheckOption(min_kink_gain >= 0.0, "min_kink_gain", min_kink_gain, "min_kink_gain >= 0");
  CheckOption(min_fall_fraction >= 0.0 && min_fall_fraction <= 1.0, "min_fall_fraction",
              min_fall_fraction, "0 <= min_fall_fraction <= 1");
  body.Check();
  stance_depth.Check();
  CheckOption(min_frame_confidence >= 0.0 && min_frame_confidence <= 1.0, "min_frame_confidence",
              min_frame_confidence, "0 <= min_frame_confidence <= 1");
  CheckOption(max_fit_residual_m > 0.0, "max_fit_residual_m", max_fit_residual_m,
              "max_fit_residual_m > 0");
}

std::vector<JumpMetrics> MeasureJumps(const BodySeries& series, const FootContactSeries& contact,
                                      const JumpMetricsOptions& options) {
  options.Check();
  const int num_frames = series.size();
  CheckOption(static_cast<int>(contact.frames.size()) == num_frames, "contact.frames.size()",
              static_cast<double>(contact.frames.size()),
              "contact.frames.size() == number of frames = " + std::to_string(num_frames));
  std::vector<FrameState> state(num_frames, FrameState::kLost);
  for (int f = 0; f < num_frames; ++f) {
    if (contact.frames[f].valid) {
      state[f] = contact.frames[f].any() ? FrameState::kContact : FrameState::kAir;
    }
  }
  const double g = options.gravity_mps2;
  const KeypointMassModel mass_model(options.body);
  // Single-frame kinks need keypoints steadier than the support tolerance;
  // noisier poses take the median over frames instead.
  const bool noisy = FootNoise(series, contact) > 0.5 * options.support_tolerance_m;
  // The COM's frame-to-frame jitter, the noise its instants are judged by.
  double com_noise_m = 0.0;
  if (noisy) {
    std::vector<double> z(num_frames, 0.0);
    std::vector<bool> valid(num_frames, false);
    for (int k = 0; k < num_frames; ++k) {
      valid[k] = series.samples[k].valid;
      z[k] = series.samples[k].com_in_world.z();
    }
    com_noise_m = ComHeightNoise(z, valid);
  }
  std::vector<JumpMetrics> jumps;
  int previous_landing = -1;
  int f = 0;
  while (f < num_frames) {
    // A candidate flight: contact at `a`, then air or lost frames, contact at `b`.
    if (state[f] != FrameState::kContact || f + 1 >= num_frames ||
        state[f + 1] == FrameState::kContact) {
      ++f;
      continue;
    }
    const int a = f;
    int b = a + 1;
    while (b < num_frames && state[b] != FrameState::kContact) ++b;
    f = b;
    if (b >= num_frames) break;  // the series ends in the air: no landing to measure

    // Ballistic arcs: the airborne frames, split where the hands support the
    // body (a flic-flac); each arc is fitted on its own.
    struct Arc {
      std::vector<int> frames;      // airborne frames, in order
      std::vector<int> fit_frames;  // those clearly airborne, which the fit uses
      BallisticFit fit;
    };
    std::vector<Arc> arcs(1);
    std::vector<HandSupport> supports;
    for (int k = a + 1; k < b; ++k) {
      if (state[k] != FrameState::kAir) continue;
      if (contact.frames[k].hands()) {
        if (!supports.empty() && arcs.back().frames.empty()) {
          supports.back().last_frame = k;
        } else {
          supports.push_back({k, k});
          arcs.emplace_back();
        }
        continue;
      }
      arcs.back().frames.push_back(k);
    }
    // Each arc needs its frames; a support next to a too-short arc is not
    // trusted, and the flight is fitted as one arc.
    bool arcs_ok = true;
    for (const Arc& arc : arcs) {
      arcs_ok = arcs_ok && static_cast<int>(arc.frames.size()) >= options.min_flight_frames;
    }
    if (!arcs_ok || arcs.size() == 1) {
      Arc whole;
      for (int k = a + 1; k < b; ++k) {
        if (state[k] == FrameState::kAir) whole.frames.push_back(k);
      }
      arcs.assign(1, whole);
      supports.clear();
    }
    if (static_cast<int>(arcs.front().frames.size()) < options.min_flight_frames) continue;
    // Both feet plainly off the floor (every foot point above the lift-off
    // clearance, unsmoothed) on as many frames as a flight needs: the
    // smoothed contact spreads a blip of one or two frames over more.
    int feet_up = 0;
    for (int k = a + 1; k < b; ++k) {
      const FootContact& c = contact.frames[k];
      feet_up += c.valid && c.raw_clearance_m >= options.liftoff_min_clearance_m ? 1 : 0;
    }
    if (feet_up < options.min_flight_frames) continue;
    for (Arc& arc : arcs) {
      // Fit frames: airborne by height, not merely by foot speed.
      std::vector<int>& fit_frames = arc.fit_frames;
      for (const int k : arc.frames) {
        const FootContact& c = contact.frames[k];
        if (std::min(c.left_clearance_m, c.right_clearance_m) >= contact.clearance_threshold_m) {
          fit_frames.push_back(k);
        }
      }
      if (static_cast<int>(fit_frames.size()) < options.min_flight_frames) fit_frames = arc.frames;
      std::vector<double> times;
      std::vector<Eigen::Vector3d> positions;
      for (const int k : fit_frames) {
        times.push_back(series.samples[k].time_s);
        positions.push_back(series.samples[k].com_in_world);
      }
      arc.fit = FitBallistic(times, positions, g);
    }
    // Noisy poses: end frames whose COM no longer falls freely are cut off
    // the fit first (the feet missed a contact the COM shows); then the
    // instants come from the COM, where its stance branches meet its
    // flight's parabola (com_flight.h), sought around the ends so found,
    // and the fits cover the frames between them, robustly.
    const int reach_frames =
        noisy ? std::max(options.instant_search_frames,
                         static_cast<int>(std::ceil(options.com_search_time_s * series.fps)))
              : options.instant_search_frames;
    const int lower = std::max(a - reach_frames, previous_landing + 1);
    SupportedEnds trimmed;
    if (noisy) {
      trimmed.front = TrimSupportedEnd(series, contact, options.liftoff_max_clearance_m, g,
                                       options.min_flight_frames, /*back=*/false,
                                       &arcs.front().fit_frames, &arcs.front().fit,
                                       &trimmed.front_instant_s);
      trimmed.back = TrimSupportedEnd(series, contact, options.liftoff_max_clearance_m, g,
                                      options.min_flight_frames, /*back=*/true,
                                      &arcs.back().fit_frames, &arcs.back().fit,
                                      &trimmed.back_instant_s);
    }
    ComInstants com;
    if (noisy && options.com_instants) {
      const std::vector<int>& front_frames = arcs.front().fit_frames;
      const std::vector<int>& back_frames = arcs.back().fit_frames;
      const int edge_a = trimmed.front > 0 ? front_frames.front() - 1 : a;
      const int edge_b = trimmed.back > 0 ? back_frames.back() + 1 : b;
      com = ComKinkInstants(series, previous_landing + 1, lower, edge_a, edge_b,
                            trimmed.front > 0, trimmed.back > 0, front_frames.front(), front_frames.back(), back_frames.front(),
                            back_frames.back(), com_noise_m, options);
    }
    if (noisy) {
      // Each arc fitted robustly over its frames between the instants found
      // (or its fit frames where the COM gave none).
      for (size_t i = 0; i < arcs.size(); ++i) {
        Arc& arc = arcs[i];
        const bool first_arc = i == 0, last_arc = i + 1 == arcs.size();
        const std::optional<double> from = first_arc ? com.takeoff_s : std::nullopt;
        const std::optional<double> to = last_arc ? com.landing_s : std::nullopt;
        const double from_s = from.value_or(series.samples[arc.fit_frames.front()].time_s);
        const double to_s = to.value_or(series.samples[arc.fit_frames.back()].time_s);
        const int first = from ? lower : arc.fit_frames.front();
        const int last = to ? num_frames - 1 : arc.fit_frames.back();
        std::vector<int> frames;
        for (int k = std::max(first, 0); k <= std::min(last, num_frames - 1); ++k) {
          const BodySample& s = series.samples[k];
          if (s.valid && s.time_s >= from_s - 1e-9 && s.time_s <= to_s + 1e-9) frames.push_back(k);
        }
        if (static_cast<int>(frames.size()) >= options.min_flight_frames) {
          arc.fit_frames = frames;
        } else {
          if (first_arc) com.takeoff_s.reset();
          if (last_arc) com.landing_s.reset();
        }
        arc.fit = RobustComFit(series, arc.fit_frames, g);
      }
      // An end the free-fall check cut keeps its method (the COM overruled
      // the feet), with the instant the kink refined.
      if (com.takeoff_s && trimmed.front > 0) trimmed.front_instant_s = *com.takeoff_s;
      if (com.landing_s && trimmed.back > 0) trimmed.back_instant_s = *com.landing_s;
    }
    // A flight whose COM does not fall freely is a foot lift on the floor.
    bool falls = true;
    for (const Arc& arc : arcs) {
      falls = falls && !IsFootLift(series, arc.fit_frames, g, options.min_fall_fraction);
    }
    if (!falls) continue;
    JumpMetrics jump;
    jump.flight_fit = arcs.front().fit;
    jump.landing_fit = arcs.back().fit;
    for (const Arc& arc : arcs) jump.num_fit_frames += static_cast<int>(arc.frames.size());
    const BallisticFit& first_fit = arcs.front().fit;
    const BallisticFit& last_fit = arcs.back().fit;
    const int first_air = arcs.front().frames.front();
    const int last_air = arcs.back().frames.back();
    const int first_fitted = arcs.front().fit_frames.front();
    const int last_fitted = arcs.back().fit_frames.back();

    // Sub-frame instants.
    const int search = options.instant_search_frames;
    std::optional<double> takeoff_instant, landing_instant;
    if (noisy) {
      takeoff_instant = ParabolaInstant(series, contact, first_fit, a - search + 1,
                                        first_fitted + search - 1, true, options);
      landing_instant = ParabolaInstant(series, contact, last_fit, last_fitted - search + 1,
                                        b + search - 1, false, options);
    } else {
      takeoff_instant = FeetInstant(series, contact, first_fit, a, true, options);
      landing_instant = FeetInstant(series, contact, last_fit, b, false, options);
    }
    jump.takeoff_method =
        takeoff_instant ? InstantMethod::kFlightParabola : InstantMethod::kThresholdCrossing;
    jump.landing_method =
        landing_instant ? InstantMethod::kFlightParabola : InstantMethod::kThresholdCrossing;
    // Where the COM left free fall, the instant is where its support began
    // (TrimSupportedEnd()).
    if (trimmed.front > 0) {
      takeoff_instant = trimmed.front_instant_s;
      jump.takeoff_method = InstantMethod::kComDeparture;
    }
    if (trimmed.back > 0) {
      landing_instant = trimmed.back_instant_s;
      jump.landing_method = InstantMethod::kComDeparture;
    }
    if (com.takeoff_s && trimmed.front == 0) {
      takeoff_instant = com.takeoff_s;
      jump.takeoff_method = InstantMethod::kComKink;
    }
    if (com.landing_s && trimmed.back == 0) {
      landing_instant = com.landing_s;
      jump.landing_method = InstantMethod::kComKink;
    }
    double takeoff_time = takeoff_instant ? *takeoff_instant
                                          : ThresholdInstant(series, contact, a - search,
                                                             first_air, true, options);
    takeoff_time = std::clamp(takeoff_time, series.samples[std::max(lower, 0)].time_s,
                              series.samples[first_fitted].time_s);
    double landing_time = landing_instant ? *landing_instant
                                          : ThresholdInstant(series, contact, last_air,
                                                             b + search, false, options);
    landing_time = std::clamp(landing_time, series.samples[last_fitted].time_s,
                              series.samples[std::min(b + reach_frames, num_frames - 1)].time_s);
    jump.takeoff_time_s = takeoff_time;
    jump.landing_time_s = landing_time;
    jump.flight_time_s = landing_time - takeoff_time;
    if (jump.flight_time_s < options.min_flight_time_s) continue;

    constexpr double kTimeEpsilonS = 1e-9;
    jump.takeoff_frame = std::max(lower, 0);
    for (int k = std::max(lower, 0); k < num_frames; ++k) {
      if (series.samples[k].time_s <= takeoff_time + kTimeEpsilonS)
        jump.takeoff_frame = k;
      else
        break;
    }
    jump.landing_frame = b;
    for (int k = first_fitted; k < num_frames; ++k) {
      if (series.samples[k].time_s >= landing_time - kTimeEpsilonS) {
        jump.landing_frame = k;
        break;
      }
    }

    // Hand supports: their sub-frame instants from the arcs either side.
    for (size_t i = 0; i < supports.size(); ++i) {
      HandSupport& support = supports[i];
      const int before = arcs[i].frames.back();
      const int after = arcs[i + 1].frames.front();
      const double down = HandsInstant(series, contact, arcs[i].fit, support.first_frame, false,
                                       options)
                              .value_or(0.5 * (series.samples[before].time_s +
                                               series.samples[support.first_frame].time_s));
      const double up = HandsInstant(series, contact, arcs[i + 1].fit, support.last_frame, true,
                                     options)
                            .value_or(0.5 * (series.samples[support.last_frame].time_s +
                                             series.samples[after].time_s));
      support.down_time_s = std::clamp(down, series.samples[before].time_s,
                                       series.samples[support.last_frame].time_s);
      support.up_time_s = std::clamp(up, support.down_time_s, series.samples[after].time_s);
    }
    jump.hand_supports = supports;

    // Noisy poses seen by a known camera: the flight's depth from the stance
    // either side, each airborne COM moved along its camera ray to it, and
    // the arcs refitted on the COM so placed (flight_depth.h). With hand
    // supports one line spans all arcs.
    if (noisy && options.camera_centre_m) {
      const std::optional<DepthLine> depth =
          StanceDepthLine(series, contact, takeoff_time, landing_time, previous_landing + 1,
                          num_frames - 1, options.stance_depth);
      if (depth) {
        const Eigen::Vector3d& centre = *options.camera_centre_m;
        for (Arc& arc : arcs) {
          std::vector<double> times, weights;
          std::vector<Eigen::Vector3d> positions;
          for (const int k : arc.fit_frames) {
            const BodySample& sample = series.samples[k];
            const std::optional<Eigen::Vector3d> placed =
                OnRayAtDepth(centre, sample.com_in_world, depth->At(sample.time_s));
            if (!placed) continue;
            times.push_back(sample.time_s);
            positions.push_back(*placed);
            weights.push_back(std::max(PriorWeight(sample), 1e-3));
          }
          if (static_cast<int>(times.size()) < options.min_flight_frames) continue;
          RobustBallisticOptions robust;
          robust.gravity_mps2 = g;
          arc.fit = FitBallisticRobust(times, positions, weights, robust);
        }
        jump.flight_fit = arcs.front().fit;
        jump.landing_fit = arcs.back().fit;
      }
    }

    // Kinematics from the fits: take-off from the first arc, landing from the last.
    jump.takeoff_velocity_mps = first_fit.VelocityAt(takeoff_time);
    jump.takeoff_speed_mps = jump.takeoff_velocity_mps.norm();
    const double horizontal_speed = jump.takeoff_velocity_mps.head<2>().norm();
    jump.takeoff_angle_rad = std::atan2(jump.takeoff_velocity_mps.z(), horizontal_speed);
    jump.takeoff_com_in_world = first_fit.PositionAt(takeoff_time);
    jump.landing_com_in_world = last_fit.PositionAt(landing_time);
    const double vz = jump.takeoff_velocity_mps.z();
    jump.height_m = vz > 0.0 ? vz * vz / (2.0 * g) : 0.0;
    jump.com_peak_height_m = jump.takeoff_com_in_world.z() + jump.height_m;
    for (size_t i = 1; i < arcs.size(); ++i) {  // later arcs, and the COM on the hands
      const BallisticFit& fit = arcs[i].fit;
      const double from = supports[i - 1].up_time_s;
      const double to = i + 1 < arcs.size() ? supports[i].down_time_s : landing_time;
      const double apex = std::clamp(fit.ApexTime(), from, to);
      jump.com_peak_height_m = std::max(jump.com_peak_height_m, fit.PositionAt(apex).z());
    }
    for (const HandSupport& support : supports) {
      for (int k = support.first_frame; k <= support.last_frame; ++k) {
        if (series.samples[k].valid) {
          jump.com_peak_height_m =
              std::max(jump.com_peak_height_m, series.samples[k].com_in_world.z());
        }
      }
    }
    jump.height_from_flight_time_m = g * jump.flight_time_s * jump.flight_time_s / 8.0;
    jump.distance_m = (jump.landing_com_in_world - jump.takeoff_com_in_world).head<2>().norm();

    // Lost frames, rotation, split, base of support.
    for (int k = jump.takeoff_frame; k <= jump.landing_frame; ++k) {
      if (!series.samples[k].valid) ++jump.num_lost_flight_frames;
    }
    jump.rests_on_lost_frames = jump.num_lost_flight_frames > 0;
    const FlightRotation rotation =
        MeasureFlightRotation(series, jump.takeoff_frame, jump.landing_frame);
    jump.somersault_rad = rotation.somersault_rad;
    jump.twist_rad = rotation.twist_rad;
    // Noisy poses: the split of a frame is the median of it and its valid
    // neighbours in flight, so one frame's thrown knee (or a left/right
    // swap the tracker undoes a frame later) is not the jump's split: legs
    // cannot open and close within a frame.
    std::vector<double> splits;
    for (int k = jump.takeoff_frame + 1; k < jump.landing_frame; ++k) {
      if (series.samples[k].valid) splits.push_back(SplitAngle(series.samples[k]));
    }
    for (size_t i = 0; i < splits.size(); ++i) {
      double split = splits[i];
      if (noisy && splits.size() >= 3) {
        const size_t c = std::clamp<size_t>(i, 1, splits.size() - 2);
        split = MedianOfThree(splits[c - 1], splits[c], splits[c + 1]);
      }
      jump.max_split_rad = std::max(jump.max_split_rad, split);
    }
    for (int k = jump.takeoff_frame; k >= std::max(lower, 0); --k) {
      if (series.samples[k].valid) {
        jump.base_of_support_at_takeoff_m = BaseOfSupport(series.samples[k], contact);
        break;
      }
    }
    jump.dynamics = AnalyzeFlightDynamics(series, jump, mass_model);
    FlagLowConfidence(series, options, &jump);
    previous_landing = jump.landing_frame;
    jumps.push_back(jump);
  }
  return jumps;
}

}  // namespace takeoff
