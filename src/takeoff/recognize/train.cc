#include "takeoff/recognize/train.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "takeoff/body/joint_angles.h"
#include "takeoff/core/check.h"
#include "takeoff/core/error.h"
#include "takeoff/recognize/recognizer.h"

namespace takeoff::recognize {
namespace {

// The skills in formats.md order (the class order of the model), then "unknown".
constexpr std::array<std::string_view, 10> kClassOrder = {
    "straight_jump",      "tuck_jump",       "pike_jump", "straddle_jump",  "split_leap",
    "standing_long_jump", "back_tuck_salto", "flic_flac", "twisting_salto", "unknown"};

// Frames of one state across the training set, and its visits.
struct StateData {
  std::vector<std::pair<int, int>> frames;  // (sequence, frame)
  int visits = 0;
};

// Cuts [first, last] into k consecutive parts of equal length; calls
// add(state_index, frame) and counts one visit per non-empty part.
void Split(int first, int last, const std::vector<int>& states, int sequence,
           std::vector<StateData>* data) {
  const int len = last - first + 1;
  if (len <= 0) return;
  const int k = static_cast<int>(states.size());
  int previous = -1;
  for (int f = first; f <= last; ++f) {
    const int part = std::min(k - 1, (f - first) * k / len);
    (*data)[states[part]].frames.push_back({sequence, f});
    if (part != previous) ++(*data)[states[part]].visits;
    previous = part;
  }
}

// `sequence` with Gaussian noise of `sigma_m` on every keypoint and the COM.
LabelledSequence Noisy(const LabelledSequence& sequence, double sigma_m, std::mt19937* rng) {
  LabelledSequence noisy = sequence;
  std::normal_distribution<double> noise(0.0, sigma_m);
  auto draw = [&] { return Eigen::Vector3d(noise(*rng), noise(*rng), noise(*rng)); };
  for (BodySample& s : noisy.series.samples) {
    if (!s.valid) continue;
    for (Eigen::Vector3d& p : s.keypoints_in_world) p += draw();
    s.com_in_world += draw();
    s.world_from_body.reset();  // from the noisy keypoints, as a tracker's would be
  }
  return noisy;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::floor(q * (v.size() - 1))));
  return v[k];
}

}  // namespace

void TrainingOptions::Check() const {
  features.Check();
  CheckOption(crouch_states >= 1, "crouch_states", crouch_states, "crouch_states >= 1");
  CheckOption(takeoff_states >= 1, "takeoff_states", takeoff_states, "takeoff_states >= 1");
  CheckOption(flight_states >= 1, "flight_states", flight_states, "flight_states >= 1");
  CheckOption(landing_states >= 1, "landing_states", landing_states, "landing_states >= 1");
  CheckOption(components >= 1, "components", components, "components >= 1");
  CheckOption(flight_components >= 1, "flight_components", flight_components,
              "flight_components >= 1");
  CheckOption(generic_components >= 1, "generic_components", generic_components,
              "generic_components >= 1");
  CheckOption(variance_floor > 0.0, "variance_floor", variance_floor, "variance_floor > 0");
  CheckOption(min_class_jumps >= 1, "min_class_jumps", min_class_jumps, "min_class_jumps >= 1");
  CheckOption(ratio_quantile >= 0.0 && ratio_quantile < 1.0, "ratio_quantile", ratio_quantile,
              "0 <= ratio_quantile < 1");
  CheckOption(novelty_quantile >= 0.0 && novelty_quantile < 1.0, "novelty_quantile",
              novelty_quantile, "0 <= novelty_quantile < 1");
  CheckOption(emission_max_z >= 0.0 && std::isfinite(emission_max_z), "emission_max_z",
              emission_max_z, "emission_max_z >= 0");
  CheckOption(threshold_margin >= 0.0, "threshold_margin", threshold_margin,
              "threshold_margin >= 0");
  for (double sigma : augment_noise_m) {
    CheckOption(sigma > 0.0 && sigma < 1.0, "augment_noise_m", sigma, "0 < augment_noise_m < 1");
  }
}

RecognizerModel TrainRecognizer(const std::vector<LabelledSequence>& originals,
                                const TrainingOptions& options, TrainingSummary* summary) {
  options.Check();
  std::vector<LabelledSequence> augmented;
  if (!options.augment_noise_m.empty()) {
    std::mt19937 rng(options.random_seed);
    augmented.reserve(originals.size() * (1 + options.augment_noise_m.size()));
    for (const LabelledSequence& s : originals) {
      augmented.push_back(s);
      for (double sigma : options.augment_noise_m) augmented.push_back(Noisy(s, sigma, &rng));
    }
  }
  const std::vector<LabelledSequence>& sequences =
      options.augment_noise_m.empty() ? originals : augmented;
  const int num_sequences = static_cast<int>(sequences.size());
  std::vector<FeatureSeries> features;
  std::vector<Eigen::MatrixXd> rates;
  features.reserve(num_sequences);
  for (const LabelledSequence& s : sequences) {
    if (static_cast<int>(s.phases.size()) != s.series.size()) {
      throw InputError(s.name + ": " + std::to_string(s.phases.size()) + " phase labels for " +
                       std::to_string(s.series.size()) + " frames");
    }
    features.push_back(ComputeFeatures(s.series, options.features));
    rates.push_back(ReportedAngleRates(s.series, options.features));
  }

  RecognizerModel model;
  model.features = options.features;
  model.emission_max_z = options.emission_max_z;

  // Standardisation over every valid frame.
  {
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(kNumFeatures);
    Eigen::VectorXd sq = Eigen::VectorXd::Zero(kNumFeatures);
    double count = 0;
    for (const FeatureSeries& f : features) {
      for (int t = 0; t < f.size(); ++t) {
        if (!f.valid[t]) continue;
        sum += f.values.col(t);
        sq += f.values.col(t).cwiseAbs2();
        count += 1;
      }
    }
    if (count == 0) throw InputError("no valid frame in the training sequences");
    model.feature_mean = sum / count;
    model.feature_scale =
        (sq / count - model.feature_mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt().cwiseMax(1e-6);
  }

  // Classes: skills with enough jumps, in vocabulary order.
  std::map<std::string, int> jumps_of;
  std::map<std::string, int> hand_jumps_of;
  for (const LabelledSequence& s : sequences) {
    for (const LabelledJump& j : s.jumps) {
      ++jumps_of[j.skill];
      bool hands = false;
      for (int f = j.takeoff_frame + 1; f < j.landing_frame && f < s.series.size(); ++f) {
        hands = hands || (f >= 0 && s.phases[f] == Phase::kOther);
      }
      if (hands) ++hand_jumps_of[j.skill];
    }
  }
  std::vector<std::string> classes;
  for (std::string_view name : kClassOrder) {
    const auto it = jumps_of.find(std::string(name));
    if (it != jumps_of.end() && it->second >= options.min_class_jumps) classes.emplace_back(name);
  }
  if (classes.empty() || (classes.size() == 1 && classes[0] == "unknown")) {
    throw InputError("the training sequences hold no skill with at least " +
                     std::to_string(options.min_class_jumps) + " jumps");
  }

  // States.
  auto add_state = [&](Phase phase, int chain) {
    ModelState s;
    s.phase = phase;
    s.chain = chain;
    model.states.push_back(s);
    return static_cast<int>(model.states.size()) - 1;
  };
  model.stand = add_state(Phase::kStand, kSharedState);
  model.approach = add_state(Phase::kApproach, kSharedState);
  for (int k = 0; k < options.crouch_states; ++k)
    model.crouch.push_back(add_state(Phase::kCrouch, kSharedState));
  for (int k = 0; k < options.takeoff_states; ++k)
    model.takeoff.push_back(add_state(Phase::kTakeoff, kSharedState));
  for (int k = 0; k < options.landing_states; ++k)
    model.landing.push_back(add_state(Phase::kLanding, kSharedState));
  std::vector<bool> has_hands;
  for (size_t c = 0; c < classes.size(); ++c) {
    FlightChain chain;
    chain.name = classes[c];
    const int ci = static_cast<int>(c);
    for (int k = 0; k < options.flight_states; ++k)
      chain.states.push_back(add_state(Phase::kFlight, ci));
    const bool hands = 2 * hand_jumps_of[classes[c]] > jumps_of[classes[c]];
    has_hands.push_back(hands);
    if (hands) {
      chain.states.push_back(add_state(Phase::kOther, ci));
      chain.states.push_back(add_state(Phase::kFlight, ci));
    }
    model.chains.push_back(std::move(chain));
  }
  {
    FlightChain generic;
    generic.name = "generic";
    const int gi = static_cast<int>(classes.size());
    for (int k = 0; k < options.flight_states; ++k)
      generic.states.push_back(add_state(Phase::kFlight, gi));
    model.chains.push_back(std::move(generic));
  }

  // Frames of every state.
  std::vector<StateData> data(model.states.size());
  int total_frames = 0, total_jumps = 0;
  std::map<std::pair<int, int>, int> class_of_frame;  // (sequence, frame) -> class, inside jumps
  for (int si = 0; si < num_sequences; ++si) {
    const LabelledSequence& s = sequences[si];
    const int n = s.series.size();
    total_frames += n;
    std::vector<bool> in_flight(n, false);
    for (const LabelledJump& j : s.jumps) {
      const auto it = std::find(classes.begin(), classes.end(), j.skill);
      const int first = std::max(0, j.takeoff_frame + 1);
      const int last = std::min(n - 1, j.landing_frame - 1);
      for (int f = std::max(0, j.start_frame); f <= std::min(n - 1, j.end_frame); ++f) {
        if (it != classes.end() && !class_of_frame.count({si, f})) {
          class_of_frame[{si, f}] = static_cast<int>(it - classes.begin());
        }
      }
      for (int f = first; f <= last; ++f) in_flight[f] = true;
      if (last < first) continue;
      ++total_jumps;
      Split(first, last, model.chains.back().states, si, &data);
      if (it == classes.end()) continue;
      const int c = static_cast<int>(it - classes.begin());
      const std::vector<int>& chain = model.chains[c].states;
      int hand_first = -1, hand_last = -1;
      for (int f = first; f <= last; ++f) {
        if (s.phases[f] == Phase::kOther) {
          if (hand_first < 0) hand_first = f;
          hand_last = f;
        }
      }
      const std::vector<int> flight_part(chain.begin(), chain.begin() + options.flight_states);
      if (has_hands[c] && hand_first > first && hand_last < last) {
        Split(first, hand_first - 1, flight_part, si, &data);
        Split(hand_first, hand_last, {chain[options.flight_states]}, si, &data);
        Split(hand_last + 1, last, {chain[options.flight_states + 1]}, si, &data);
      } else if (!has_hands[c]) {
        Split(first, last, flight_part, si, &data);
      }
    }
    // Phase runs outside the flights.
    for (int f = 0; f < n;) {
      const Phase p = s.phases[f];
      int end = f;
      while (end + 1 < n && s.phases[end + 1] == p && in_flight[end + 1] == in_flight[f]) ++end;
      if (!in_flight[f]) {
        switch (p) {
          case Phase::kStand:
            Split(f, end, {model.stand}, si, &data);
            break;
          case Phase::kApproach:
            Split(f, end, {model.approach}, si, &data);
            break;
          case Phase::kCrouch:
            Split(f, end, model.crouch, si, &data);
            break;
          case Phase::kTakeoff:
            Split(f, end, model.takeoff, si, &data);
            break;
          case Phase::kLanding:
            Split(f, end, model.landing, si, &data);
            break;
          default:
            break;
        }
      }
      f = end + 1;
    }
  }

  // Emissions and durations. Training data without a run-up train the
  // approach state on the standing frames.
  if (data[model.approach].frames.empty()) data[model.approach] = data[model.stand];
  for (size_t i = 0; i < model.states.size(); ++i) {
    ModelState& state = model.states[i];
    std::vector<std::pair<int, int>> usable;
    for (const auto& [si, f] : data[i].frames) {
      if (features[si].valid[f]) usable.push_back({si, f});
    }
    if (usable.empty()) {
      throw InputError(
          "no training frame for the " + std::string(PhaseName(state.phase)) + " state " +
          std::to_string(i) +
          (state.chain >= 0 ? " of " + model.chains[state.chain].name : std::string()));
    }
    Eigen::MatrixXd x(kNumFeatures, usable.size());
    for (size_t k = 0; k < usable.size(); ++k) {
      x.col(k) = model.Standardise(features[usable[k].first].values.col(usable[k].second));
    }
    GmmFitOptions fit;
    fit.variance_floor = options.variance_floor;
    fit.components = state.chain == kSharedState      ? options.components
                     : state.chain == model.generic() ? options.generic_components
                                                      : options.flight_components;
    state.emission = FitGmm(x, fit);
    const double fps = sequences[usable.front().first].series.fps;
    // Mean duration in seconds: frames over visits, each frame at its own sequence's rate.
    double seconds = 0.0;
    for (const auto& [si, f] : data[i].frames) seconds += 1.0 / sequences[si].series.fps;
    state.mean_duration_s = std::max(seconds / std::max(1, data[i].visits), 0.5 / fps);
  }

  // Unknown-test thresholds from the training jumps' own scores.
  std::vector<double> ratios[2], novelties[2];  // [0] truth poses, [1] tracked poses
  for (int si = 0; si < num_sequences; ++si) {
    const LabelledSequence& s = sequences[si];
    if (s.jumps.empty()) continue;
    // The classes compared as at run time (robust), the test on plain densities.
    const Eigen::MatrixXd e = EmissionLogLikelihoods(model, features[si]);
    const Eigen::MatrixXd plain =
        EmissionLogLikelihoods(model, features[si], std::numeric_limits<double>::infinity());
    for (const LabelledJump& j : s.jumps) {
      if (j.skill == "unknown" ||
          std::find(classes.begin(), classes.end(), j.skill) == classes.end()) {
        continue;
      }
      const int first = std::max(0, j.takeoff_frame + 1);
      const int last = std::min(s.series.size() - 1, j.landing_frame - 1);
      if (last < first) continue;
      const std::vector<double> ll = ScoreFlight(model, e, first, last, s.series.fps);
      const std::vector<double> pl = ScoreFlight(model, plain, first, last, s.series.fps);
      int best_class = -1;
      for (int c = 0; c < model.generic(); ++c) {
        if (model.chains[c].name != "unknown" && std::isfinite(ll[c]) &&
            (best_class < 0 || ll[c] > ll[best_class])) {
          best_class = c;
        }
      }
      if (best_class < 0) continue;
      const double best = pl[best_class];
      const double generic = pl[model.generic()];
      if (!std::isfinite(best) || !std::isfinite(generic)) continue;
      ratios[s.tracked].push_back((best - generic) / (last - first + 1));
      novelties[s.tracked].push_back(generic / (last - first + 1));
    }
  }
  auto threshold = [&](const std::vector<double>* scores, double q) {
    double t = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 2; ++k) {
      if (!scores[k].empty()) t = std::min(t, Quantile(scores[k], q));
    }
    return (std::isfinite(t) ? t : 0.0) - options.threshold_margin;
  };
  model.ratio_threshold = threshold(ratios, options.ratio_quantile);
  model.novelty_threshold = threshold(novelties, options.novelty_quantile);

  // Boundary corrections: each original sequence decoded with its labelled
  // flights, the decoded start and end against the labels.
  if (options.learn_boundary_shift) {
    const int stride = 1 + static_cast<int>(options.augment_noise_m.size());
    std::vector<double> start_error[2], end_error[2];  // seconds, truth minus decoded
    for (int si = 0; si < num_sequences; si += stride) {
      const LabelledSequence& s = sequences[si];
      if (s.jumps.empty()) continue;
      std::vector<Flight> flights;
      for (const LabelledJump& j : s.jumps) flights.push_back({j.takeoff_frame, j.landing_frame});
      const Recognition r = RecognizeWithFlights(model, features[si], flights);
      if (!r.success || r.jumps.size() != s.jumps.size()) continue;
      for (size_t k = 0; k < s.jumps.size(); ++k) {
        const LabelledJump& j = s.jumps[k];
        if (j.skill == "unknown" || j.start_frame >= j.takeoff_frame ||
            j.end_frame <= j.landing_frame || j.end_frame >= s.series.size()) {
          continue;
        }
        start_error[s.tracked].push_back((j.start_frame - r.jumps[k].start_frame) / s.series.fps);
        end_error[s.tracked].push_back((j.end_frame - r.jumps[k].end_frame) / s.series.fps);
      }
    }
    const int kind = end_error[1].empty() ? 0 : 1;
    if (!end_error[kind].empty()) {
      model.start_shift_s = std::clamp(Quantile(start_error[kind], 0.5), -1.0, 1.0);
      model.end_shift_s = std::clamp(Quantile(end_error[kind], 0.5), -1.0, 1.0);
    }
  }

  // Motion prior: joint-angle velocity statistics per (phase, class) and per phase.
  {
    struct Acc {
      Eigen::VectorXd sum = Eigen::VectorXd::Zero(kNumReportedAngles);
      Eigen::VectorXd sq = Eigen::VectorXd::Zero(kNumReportedAngles);
      int n = 0;
    };
    std::map<std::pair<int, int>, Acc> acc;  // (phase, chain) -> sums
    for (int si = 0; si < num_sequences; ++si) {
      const LabelledSequence& s = sequences[si];
      const std::vector<bool> valid = s.series.ValidMask();
      for (int f = 0; f < s.series.size(); ++f) {
        if (!valid[f]) continue;
        const int phase = static_cast<int>(s.phases[f]);
        const auto it = class_of_frame.find({si, f});
        std::vector<int> keys = {kSharedState};
        if (it != class_of_frame.end()) keys.push_back(it->second);
        for (int chain : keys) {
          Acc& a = acc[{phase, chain}];
          a.sum += rates[si].col(f);
          a.sq += rates[si].col(f).cwiseAbs2();
          ++a.n;
        }
      }
    }
    for (const auto& [key, a] : acc) {
      PhaseMotionStats m;
      m.phase = static_cast<Phase>(key.first);
      m.chain = key.second;
      m.frames = a.n;
      const Eigen::VectorXd mean = a.sum / a.n;
      const Eigen::VectorXd sd = (a.sq / a.n - mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
      m.mean_rad_s.assign(mean.data(), mean.data() + mean.size());
      m.std_rad_s.assign(sd.data(), sd.data() + sd.size());
      model.motion_stats.push_back(std::move(m));
    }
  }

  std::string per_class;
  TrainingSummary local;
  for (const std::string& c : classes) {
    local.jumps_per_class.push_back({c, jumps_of[c]});
    per_class += (per_class.empty() ? "" : ", ") + c + " " + std::to_string(jumps_of[c]);
  }
  local.sequences = static_cast<int>(originals.size());
  local.frames = total_frames;
  local.jumps = total_jumps;
  local.message = "trained on " + std::to_string(originals.size()) + " sequences (" +
                  std::to_string(num_sequences) + " with the noisy copies), " +
                  std::to_string(total_frames) + " frames, " + std::to_string(total_jumps) +
                  " jumps (" + per_class + ")";
  model.training_note = local.message;
  if (summary) *summary = local;
  return model;
}

}  // namespace takeoff::recognize
