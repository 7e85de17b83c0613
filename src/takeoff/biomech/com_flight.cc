#include "takeoff/biomech/com_flight.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "takeoff/core/error.h"

namespace takeoff {
namespace {

// Linear parameters: the parabola's height and vertical velocity at the
// reference time, then α and β of the take-off's and of the landing's
// stance branch (non-negative).
constexpr int kNumParameters = 6;
using Vector6d = Eigen::Matrix<double, kNumParameters, 1>;
using Matrix6d = Eigen::Matrix<double, kNumParameters, kNumParameters>;

// An unexplained sample costs as much as one at the Huber threshold: a
// branch gains nothing by leaving out the samples it fits within the noise.
// (3 σ instead finds more velocity jumps but also more false ones on smooth
// take-offs, and breaks the smooth synthetic jumps of tests/biomech.)
constexpr double kUnexplainedSigmas = 1.345;

double Huber(double u, double k) {
  const double a = std::abs(u);
  return a <= k ? 0.5 * a * a : k * a - 0.5 * k * k;
}

// The model of FitComFlight() for one pair of instants.
class KinkModel {
 public:
  // Samples outside [window_begin_s, window_end_s] are not looked at.
  KinkModel(const std::vector<ComHeightSample>& samples, double window_begin_s,
            double window_end_s, double reference_time_s, double stance_s, bool has_takeoff,
            bool has_landing, double scale_m, const ComFlightOptions& options)
      : samples_(samples),
        allow_takeoff_kink_(has_takeoff),
        allow_landing_kink_(has_landing),
        reference_time_s_(reference_time_s),
        stance_s_(stance_s),
        has_takeoff_(has_takeoff),
        has_landing_(has_landing),
        scale_m_(scale_m),
        options_(options) {
    rows_.resize(samples.size());
    weights_.resize(samples.size());
    for (size_t i = 0; i < samples.size(); ++i) {
      rows_[i].in_window =
          samples[i].time_s >= window_begin_s && samples[i].time_s <= window_end_s;
    }
  }

  // Robust cost of the instants (t0, t1); +inf when the flight holds fewer
  // than 3 samples. Fills `parameters` when given.
  double Cost(double t0, double t1, Vector6d* parameters = nullptr) {
    const int n = static_cast<int>(samples_.size());
    int flight = 0;
    for (int i = 0; i < n; ++i) {
      const ComHeightSample& s = samples_[i];
      const double dt = s.time_s - reference_time_s_;
      Row& row = rows_[i];
      row.x.setZero();
      row.in_model = false;
      if (!row.in_window) continue;
      row.x[0] = 1.0;
      row.x[1] = dt;
      row.y = s.z_m + 0.5 * options_.gravity_mps2 * dt * dt;
      row.in_model = true;
      if (has_takeoff_ && s.time_s < t0) {
        const double d = t0 - s.time_s;
        row.in_model = d <= stance_s_;
        row.x[2] = d;
        row.x[3] = d * d;
      } else if (has_landing_ && s.time_s > t1) {
        const double d = s.time_s - t1;
        row.in_model = d <= stance_s_;
        row.x[4] = d;
        row.x[5] = d * d;
      } else {
        ++flight;
      }
    }
    if (flight < 3) return std::numeric_limits<double>::infinity();
    const double k = options_.huber_k;
    for (int i = 0; i < n; ++i) weights_[i] = samples_[i].weight;
    Vector6d p = Vector6d::Zero();
    constexpr int kIterations = 5;
    for (int iteration = 0; iteration < kIterations; ++iteration) {
      p = Solve();
      for (int i = 0; i < n; ++i) {
        if (!rows_[i].in_model) continue;
        const double u = std::abs(rows_[i].y - rows_[i].x.dot(p)) / scale_m_;
        weights_[i] = samples_[i].weight * (u <= k ? 1.0 : k / u);
      }
    }
    double cost = 0.0;
    for (int i = 0; i < n; ++i) {
      if (!rows_[i].in_window) continue;
      const double prior = samples_[i].weight;
      cost += rows_[i].in_model ? prior * Huber((rows_[i].y - rows_[i].x.dot(p)) / scale_m_, k)
                                : prior * Huber(kUnexplainedSigmas, k);  // unexplained
    }
    if (parameters != nullptr) *parameters = p;
    return cost;
  }

 private:
  struct Row {
    Vector6d x;
    double y = 0.0;
    bool in_window = false;  // within the search window, explained or not
    bool in_model = false;   // explained by the flight or a stance branch
  };

  // Weighted least squares with the stance parameters >= 0: drops the most
  // negative one from the free set until none is (a greedy active set,
  // exact for these few, nearly orthogonal parameters).
  Vector6d Solve() const {
    Matrix6d a = Matrix6d::Zero();
    Vector6d b = Vector6d::Zero();
    for (size_t i = 0; i < rows_.size(); ++i) {
      if (!rows_[i].in_model || weights_[i] <= 0.0) continue;
      a.noalias() += weights_[i] * rows_[i].x * rows_[i].x.transpose();
      b.noalias() += weights_[i] * rows_[i].y * rows_[i].x;
    }
    bool free[kNumParameters] = {true,         true,         has_takeoff_ && allow_takeoff_kink_,
                                 has_takeoff_, has_landing_ && allow_landing_kink_, has_landing_};
    const double ridge = 1e-9 * (a.trace() + 1.0);
    Vector6d p = Vector6d::Zero();
    for (int round = 0; round <= kNumParameters; ++round) {
      Matrix6d m = a;
      Vector6d r = b;
      for (int j = 0; j < kNumParameters; ++j) {
        if (j >= 2) m(j, j) += ridge;  // a branch with one sample cannot tell α from β
        if (free[j]) continue;
        m.row(j).setZero();
        m.col(j).setZero();
        m(j, j) = 1.0;
        r[j] = 0.0;
      }
      p = m.ldlt().solve(r);
      int worst = -1;
      for (int j = 2; j < kNumParameters; ++j) {
        if (free[j] && p[j] < 0.0 && (worst < 0 || p[j] < p[worst])) worst = j;
      }
      if (worst < 0) break;
      free[worst] = false;
    }
    return p;
  }

  const std::vector<ComHeightSample>& samples_;

 public:
  // Whether a stance branch may leave the parabola with a velocity jump
  // (α free); false: α = 0, a smooth departure (β only).
  bool allow_takeoff_kink_;
  bool allow_landing_kink_;

 private:
  const double reference_time_s_;
  const double stance_s_;
  const bool has_takeoff_;
  const bool has_landing_;
  const double scale_m_;
  const ComFlightOptions& options_;
  std::vector<Row> rows_;
  std::vector<double> weights_;
};

// The t in [lo, hi] minimising cost(t): a scan at a fifth of a frame, then
// at `step_s` around the best (the earliest of equal minima).
template <typename CostFn>
double ScanMinimum(double lo, double hi, double frame_s, double step_s, CostFn cost,
                   double* best_cost) {
  double best_t = lo;
  *best_cost = std::numeric_limits<double>::infinity();
  auto visit = [&](double t) {
    const double c = cost(t);
    if (c < *best_cost) {
      *best_cost = c;
      best_t = t;
    }
  };
  const double coarse = std::max(0.2 * frame_s, step_s);
  const int num_coarse = static_cast<int>(std::ceil((hi - lo) / coarse));
  for (int i = 0; i <= num_coarse; ++i) visit(std::min(lo + i * coarse, hi));
  const double centre = best_t;
  const int num_fine = static_cast<int>(std::ceil(coarse / step_s));
  for (int i = -num_fine; i <= num_fine; ++i) {
    const double t = centre + i * step_s;
    if (t >= lo && t <= hi) visit(t);
  }
  return best_t;
}

}  // namespace

void ComFlightOptions::Check() const {
  CheckOption(gravity_mps2 > 0.0, "gravity_mps2", gravity_mps2, "gravity_mps2 > 0");
  CheckOption(stance_time_s > 0.0, "stance_time_s", stance_time_s, "stance_time_s > 0");
  CheckOption(step_frames > 0.0, "step_frames", step_frames, "step_frames > 0");
  CheckOption(huber_k > 0.0, "huber_k", huber_k, "huber_k > 0");
  CheckOption(min_scale_m > 0.0, "min_scale_m", min_scale_m, "min_scale_m > 0");
  CheckOption(passes >= 1, "passes", passes, "passes >= 1");
}

ComFlightFit FitComFlight(const std::vector<ComHeightSample>& samples, double frame_time_s,
                          const std::optional<TimeRange>& takeoff_range,
                          const std::optional<TimeRange>& landing_range,
                          const ComFlightOptions& options, double noise_scale_m) {
  options.Check();
  CheckOption(frame_time_s > 0.0, "frame_time_s", frame_time_s, "frame_time_s > 0");
  ComFlightFit result;
  if (samples.size() < 3) return result;
  const double first_s = samples.front().time_s;
  const double last_s = samples.back().time_s;
  const TimeRange t0_range = takeoff_range.value_or(TimeRange{first_s, first_s});
  const TimeRange t1_range = landing_range.value_or(TimeRange{last_s, last_s});
  if (t0_range.first > t0_range.second || t1_range.first > t1_range.second ||
      t0_range.second >= t1_range.first) {
    return result;
  }
  // The noise scale from the flight's core (surely airborne), or failing
  // that from between the middles of the ranges.
  std::vector<double> times, weights;
  std::vector<Eigen::Vector3d> positions;
  for (const double margin : {0.0, 1.0}) {
    const double from = t0_range.second - margin * 0.5 * (t0_range.second - t0_range.first);
    const double to = t1_range.first + margin * 0.5 * (t1_range.second - t1_range.first);
    times.clear();
    weights.clear();
    positions.clear();
    for (const ComHeightSample& s : samples) {
      if (s.time_s < from || s.time_s > to || s.weight <= 0.0) continue;
      times.push_back(s.time_s);
      weights.push_back(s.weight);
      positions.emplace_back(0.0, 0.0, s.z_m);
    }
    if (times.size() >= 3) break;
  }
  if (times.size() < 3) return result;
  RobustBallisticOptions robust;
  robust.gravity_mps2 = options.gravity_mps2;
  robust.huber_k = options.huber_k;
  robust.min_scale_m = options.min_scale_m;
  const BallisticFit core = FitBallisticRobust(times, positions, weights, robust);
  result.scale_m =
      noise_scale_m > 0.0 ? std::max(noise_scale_m, options.min_scale_m) : core.robust_scale_m.z();

  // At least two frames per stance branch.
  const double stance_s = std::max(options.stance_time_s, 2.0 * frame_time_s) + 1e-9;
  KinkModel model(samples, t0_range.first - stance_s, t1_range.second + stance_s,
                  core.reference_time_s, stance_s, takeoff_range.has_value(),
                  landing_range.has_value(), result.scale_m, options);
  const double step_s = options.step_frames * frame_time_s;
  // Coordinate scans of t0 in `r0` and t1 in `r1` from their middles; the
  // cost at the optimum.
  auto optimise = [&](const TimeRange& r0, const TimeRange& r1, double* t0, double* t1) {
    *t0 = takeoff_range ? 0.5 * (r0.first + r0.second) : first_s;
    *t1 = landing_range ? 0.5 * (r1.first + r1.second) : last_s;
    double cost = model.Cost(*t0, *t1);
    for (int pass = 0; pass < options.passes; ++pass) {
      const double previous_t0 = *t0, previous_t1 = *t1;
      if (takeoff_range) {
        *t0 = ScanMinimum(r0.first, r0.second, frame_time_s, step_s,
                          [&](double t) { return model.Cost(t, *t1); }, &cost);
      }
      if (landing_range) {
        *t1 = ScanMinimum(r1.first, r1.second, frame_time_s, step_s,
                          [&](double t) { return model.Cost(*t0, t); }, &cost);
      }
      if (*t0 == previous_t0 && *t1 == previous_t1) break;
    }
    return cost;
  };
  double t0 = 0.0, t1 = 0.0;
  const double cost = optimise(t0_range, t1_range, &t0, &t1);
  if (!std::isfinite(cost)) return result;
  Vector6d p;
  model.Cost(t0, t1, &p);
  result.valid = true;
  result.takeoff_time_s = t0;
  result.landing_time_s = t1;
  result.cost = cost;
  result.takeoff_lift_mps = p[2];
  result.landing_lift_mps = p[4];
  // What each velocity jump buys: the cost with that end made smooth (α =
  // 0, both instants sought again).
  double u0 = 0.0, u1 = 0.0;
  if (takeoff_range) {
    model.allow_takeoff_kink_ = false;
    result.takeoff_kink_gain = optimise(t0_range, t1_range, &u0, &u1) - cost;
    model.allow_takeoff_kink_ = true;
  }
  if (landing_range) {
    model.allow_landing_kink_ = false;
    result.landing_kink_gain = optimise(t0_range, t1_range, &u0, &u1) - cost;
    model.allow_landing_kink_ = true;
  }
  return result;
}

double ComHeightNoise(const std::vector<double>& z_m, const std::vector<bool>& valid) {
  std::vector<double> values;
  for (size_t i = 1; i + 1 < z_m.size() && i + 1 < valid.size(); ++i) {
    if (!valid[i - 1] || !valid[i] || !valid[i + 1]) continue;
    values.push_back(std::abs(z_m[i + 1] - 2.0 * z_m[i] + z_m[i - 1]));
  }
  if (values.empty()) return 0.0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  return 1.4826 * values[mid] / std::sqrt(6.0);
}

}  // namespace takeoff
