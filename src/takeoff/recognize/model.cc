#include "takeoff/recognize/model.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "takeoff/core/check.h"
#include "takeoff/core/error.h"

namespace takeoff::recognize {

namespace internal {
extern const std::string_view kShippedModelJson;  // shipped_model.cc (generated)
}  // namespace internal

namespace {

using Json = nlohmann::ordered_json;

constexpr Phase kPhases[] = {Phase::kStand,  Phase::kApproach, Phase::kCrouch, Phase::kTakeoff,
                             Phase::kFlight, Phase::kLanding,  Phase::kOther};

double StayProbability(double duration_s, double fps) {
  return std::clamp(1.0 - 1.0 / (duration_s * fps), 0.0, 0.98);
}

// Adds `weight` × (1 - stay) to the transitions of `from`.
struct Transitions {
  Eigen::MatrixXd p;
  void Leave(int from, const std::vector<std::pair<int, double>>& to) {
    double total = 0.0;
    for (const auto& [j, w] : to) total += w;
    const double leave = 1.0 - p(from, from);
    for (const auto& [j, w] : to) p(from, j) += leave * w / total;
  }
};

Json VectorJson(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

Json MatrixColumnsJson(const Eigen::MatrixXd& m) {
  Json a = Json::array();
  for (int c = 0; c < m.cols(); ++c) a.push_back(VectorJson(m.col(c)));
  return a;
}

class Reader {
 public:
  explicit Reader(std::string label) : label_(std::move(label)) {}
  [[noreturn]] void Fail(const std::string& where, const std::string& what) const {
    throw InputError(label_ + ": " + where + " " + what);
  }
  const Json& Field(const Json& j, const std::string& key, const std::string& where) const {
    if (!j.is_object() || !j.contains(key)) Fail(where + "." + key, "is missing");
    return j.at(key);
  }
  double Number(const Json& j, const std::string& where) const {
    if (!j.is_number()) Fail(where, "must be a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) Fail(where, "must be finite");
    return v;
  }
  int Integer(const Json& j, const std::string& where) const {
    if (!j.is_number_integer()) Fail(where, "must be an integer");
    return j.get<int>();
  }
  Eigen::VectorXd Vector(const Json& j, const std::string& where, int size) const {
    if (!j.is_array() || (size >= 0 && static_cast<int>(j.size()) != size)) {
      Fail(where, "must be an array of " + std::to_string(size) + " numbers");
    }
    Eigen::VectorXd v(j.size());
    for (size_t i = 0; i < j.size(); ++i)
      v(i) = Number(j[i], where + "[" + std::to_string(i) + "]");
    return v;
  }
  std::vector<int> Indices(const Json& j, const std::string& where, int limit) const {
    if (!j.is_array()) Fail(where, "must be an array of state indices");
    std::vector<int> out;
    for (size_t i = 0; i < j.size(); ++i) {
      const int k = Integer(j[i], where + "[" + std::to_string(i) + "]");
      if (k < 0 || k >= limit)
        Fail(where, "holds state " + std::to_string(k) + " of " + std::to_string(limit));
      out.push_back(k);
    }
    return out;
  }
  Phase ParsePhaseName(const Json& j, const std::string& where) const {
    if (j.is_string()) {
      for (Phase p : kPhases) {
        if (PhaseName(p) == j.get<std::string>()) return p;
      }
    }
    Fail(where, "must be a phase name");
  }

 private:
  std::string label_;
};

}  // namespace

int RecognizerModel::ChainIndex(std::string_view name) const {
  for (size_t c = 0; c < chains.size(); ++c) {
    if (chains[c].name == name) return static_cast<int>(c);
  }
  return -1;
}

MarkovChain BuildNetwork(const RecognizerModel& model, double fps) {
  CheckOption(fps > 0.0 && std::isfinite(fps), "fps", fps, "fps > 0");
  const int n = static_cast<int>(model.states.size());
  Transitions t{Eigen::MatrixXd::Zero(n, n)};
  for (int i = 0; i < n; ++i) t.p(i, i) = StayProbability(model.states[i].mean_duration_s, fps);
  const int crouch0 = model.crouch.front(), takeoff0 = model.takeoff.front();
  const int landing0 = model.landing.front();
  t.Leave(model.stand, {{model.approach, 0.25}, {crouch0, 0.7}, {takeoff0, 0.05}});
  t.Leave(model.approach, {{model.stand, 0.25}, {crouch0, 0.7}, {takeoff0, 0.05}});
  auto chain_through = [&](const std::vector<int>& states,
                           const std::vector<std::pair<int, double>>& after) {
    for (size_t k = 0; k + 1 < states.size(); ++k) t.Leave(states[k], {{states[k + 1], 1.0}});
    t.Leave(states.back(), after);
  };
  chain_through(model.crouch, {{takeoff0, 1.0}});
  std::vector<std::pair<int, double>> flights;
  for (const FlightChain& c : model.chains) flights.push_back({c.states.front(), 1.0});
  chain_through(model.takeoff, flights);
  for (const FlightChain& c : model.chains) chain_through(c.states, {{landing0, 1.0}});
  chain_through(model.landing,
                {{model.stand, 0.8}, {model.approach, 0.1}, {crouch0, 0.05}, {takeoff0, 0.05}});

  MarkovChain chain;
  Eigen::VectorXd initial = Eigen::VectorXd::Constant(n, 0.3 / std::max(1, n - 2));
  initial(model.stand) = 0.5;
  initial(model.approach) = 0.2;
  initial /= initial.sum();
  chain.log_initial = initial.array().log();
  chain.log_transition = t.p.array().log();
  return chain;
}

MarkovChain BuildFlightChain(const RecognizerModel& model, int chain_index, double fps) {
  CheckOption(fps > 0.0 && std::isfinite(fps), "fps", fps, "fps > 0");
  const std::vector<int>& states = model.chains.at(chain_index).states;
  const int n = static_cast<int>(states.size());
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k) {
    const double stay = StayProbability(model.states[states[k]].mean_duration_s, fps);
    p(k, k) = k + 1 < n ? stay : 1.0;  // the exit is accounted for by the caller
    if (k + 1 < n) p(k, k + 1) = 1.0 - stay;
  }
  MarkovChain chain;
  chain.log_initial = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  chain.log_initial(0) = 0.0;
  chain.log_transition = p.array().log();
  return chain;
}

std::string ModelToJson(const RecognizerModel& model) {
  Json j;
  j["format"] = "takeoff-recognizer";
  j["version"] = 1;
  j["note"] = model.training_note;
  Json features;
  Json names = Json::array();
  for (std::string_view name : kFeatureNames) names.push_back(std::string(name));
  features["names"] = names;
  features["smoothing_window_s"] = model.features.smoothing_window_s;
  features["mean"] = VectorJson(model.feature_mean);
  features["scale"] = VectorJson(model.feature_scale);
  j["features"] = features;
  j["stand"] = model.stand;
  j["approach"] = model.approach;
  j["crouch"] = model.crouch;
  j["takeoff"] = model.takeoff;
  j["landing"] = model.landing;
  Json chains = Json::array();
  for (const FlightChain& c : model.chains)
    chains.push_back({{"name", c.name}, {"states", c.states}});
  j["chains"] = chains;
  j["unknown_test"] = {{"ratio_threshold", model.ratio_threshold},
                       {"novelty_threshold", model.novelty_threshold}};
  if (model.emission_max_z > 0.0) j["emission_max_z"] = model.emission_max_z;
  if (model.start_shift_s != 0.0 || model.end_shift_s != 0.0) {
    j["boundary_shift_s"] = {{"start", model.start_shift_s}, {"end", model.end_shift_s}};
  }
  Json states = Json::array();
  for (const ModelState& s : model.states) {
    states.push_back({{"phase", std::string(PhaseName(s.phase))},
                      {"chain", s.chain},
                      {"mean_duration_s", s.mean_duration_s},
                      {"weights", VectorJson(s.emission.weights)},
                      {"means", MatrixColumnsJson(s.emission.means)},
                      {"variances", MatrixColumnsJson(s.emission.variances)}});
  }
  j["states"] = states;
  Json prior = Json::array();
  for (const PhaseMotionStats& m : model.motion_stats) {
    prior.push_back({{"phase", std::string(PhaseName(m.phase))},
                     {"chain", m.chain},
                     {"frames", m.frames},
                     {"mean_rad_s", m.mean_rad_s},
                     {"std_rad_s", m.std_rad_s}});
  }
  j["motion_prior"] = prior;
  return j.dump(1) + "\n";
}

RecognizerModel ModelFromJson(std::string_view text, const std::string& label) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(label + ": not JSON (" + e.what() + ")");
  }
  const Reader r(label);
  if (!j.is_object() || !j.contains("format") || j["format"] != "takeoff-recognizer") {
    r.Fail(".format", "must be \"takeoff-recognizer\"");
  }
  if (r.Integer(r.Field(j, "version", ""), ".version") != 1) r.Fail(".version", "must be 1");
  RecognizerModel m;
  if (j.contains("note") && j["note"].is_string()) m.training_note = j["note"].get<std::string>();
  const Json& f = r.Field(j, "features", "");
  const Json& names = r.Field(f, "names", ".features");
  if (!names.is_array() || names.size() != kNumFeatures) {
    r.Fail(".features.names",
           "must list the " + std::to_string(kNumFeatures) + " features of this build");
  }
  for (int i = 0; i < kNumFeatures; ++i) {
    if (!names[i].is_string() || names[i].get<std::string>() != kFeatureNames[i]) {
      r.Fail(".features.names[" + std::to_string(i) + "]",
             "must be \"" + std::string(kFeatureNames[i]) + "\"");
    }
  }
  m.features.smoothing_window_s =
      r.Number(r.Field(f, "smoothing_window_s", ".features"), ".features.smoothing_window_s");
  m.feature_mean = r.Vector(r.Field(f, "mean", ".features"), ".features.mean", kNumFeatures);
  m.feature_scale = r.Vector(r.Field(f, "scale", ".features"), ".features.scale", kNumFeatures);
  if ((m.feature_scale.array() <= 0).any()) r.Fail(".features.scale", "must be positive");

  const Json& states = r.Field(j, "states", "");
  if (!states.is_array() || states.empty()) r.Fail(".states", "must be a non-empty array");
  for (size_t i = 0; i < states.size(); ++i) {
    const std::string where = ".states[" + std::to_string(i) + "]";
    const Json& s = states[i];
    ModelState state;
    state.phase = r.ParsePhaseName(r.Field(s, "phase", where), where + ".phase");
    state.chain = r.Integer(r.Field(s, "chain", where), where + ".chain");
    state.mean_duration_s =
        r.Number(r.Field(s, "mean_duration_s", where), where + ".mean_duration_s");
    if (!(state.mean_duration_s > 0)) r.Fail(where + ".mean_duration_s", "must be positive");
    state.emission.weights = r.Vector(r.Field(s, "weights", where), where + ".weights", -1);
    const int k = static_cast<int>(state.emission.weights.size());
    const Json& means = r.Field(s, "means", where);
    const Json& vars = r.Field(s, "variances", where);
    if (k == 0 || !means.is_array() || !vars.is_array() || static_cast<int>(means.size()) != k ||
        static_cast<int>(vars.size()) != k) {
      r.Fail(where, "must have as many means and variances as weights (at least one)");
    }
    state.emission.means.resize(kNumFeatures, k);
    state.emission.variances.resize(kNumFeatures, k);
    for (int c = 0; c < k; ++c) {
      state.emission.means.col(c) = r.Vector(means[c], where + ".means", kNumFeatures);
      state.emission.variances.col(c) = r.Vector(vars[c], where + ".variances", kNumFeatures);
    }
    if ((state.emission.variances.array() <= 0).any())
      r.Fail(where + ".variances", "must be positive");
    if ((state.emission.weights.array() < 0).any() ||
        std::abs(state.emission.weights.sum() - 1) > 1e-6) {
      r.Fail(where + ".weights", "must be non-negative and sum to one");
    }
    state.emission.Finalize();
    m.states.push_back(std::move(state));
  }
  const int n = static_cast<int>(m.states.size());
  m.stand = r.Indices(Json::array({r.Field(j, "stand", "")}), ".stand", n)[0];
  m.approach = r.Indices(Json::array({r.Field(j, "approach", "")}), ".approach", n)[0];
  m.crouch = r.Indices(r.Field(j, "crouch", ""), ".crouch", n);
  m.takeoff = r.Indices(r.Field(j, "takeoff", ""), ".takeoff", n);
  m.landing = r.Indices(r.Field(j, "landing", ""), ".landing", n);
  if (m.crouch.empty() || m.takeoff.empty() || m.landing.empty()) {
    r.Fail(".crouch/.takeoff/.landing", "must each hold at least one state");
  }
  const Json& chains = r.Field(j, "chains", "");
  if (!chains.is_array() || chains.size() < 2)
    r.Fail(".chains", "must hold a class and the generic chain");
  for (size_t c = 0; c < chains.size(); ++c) {
    const std::string where = ".chains[" + std::to_string(c) + "]";
    FlightChain chain;
    const Json& name = r.Field(chains[c], "name", where);
    if (!name.is_string()) r.Fail(where + ".name", "must be a string");
    chain.name = name.get<std::string>();
    chain.states = r.Indices(r.Field(chains[c], "states", where), where + ".states", n);
    if (chain.states.empty()) r.Fail(where + ".states", "must not be empty");
    m.chains.push_back(std::move(chain));
  }
  if (m.chains.back().name != "generic") r.Fail(".chains", "must end with the \"generic\" chain");
  const Json& test = r.Field(j, "unknown_test", "");
  m.ratio_threshold =
      r.Number(r.Field(test, "ratio_threshold", ".unknown_test"), ".unknown_test.ratio_threshold");
  m.novelty_threshold = r.Number(r.Field(test, "novelty_threshold", ".unknown_test"),
                                 ".unknown_test.novelty_threshold");
  if (j.contains("emission_max_z")) {
    m.emission_max_z = r.Number(j["emission_max_z"], ".emission_max_z");
    if (!(m.emission_max_z >= 0.0)) r.Fail(".emission_max_z", "must be >= 0");
  }
  if (j.contains("boundary_shift_s")) {
    const Json& shift = j["boundary_shift_s"];
    m.start_shift_s = r.Number(r.Field(shift, "start", ".boundary_shift_s"),
                               ".boundary_shift_s.start");
    m.end_shift_s =
        r.Number(r.Field(shift, "end", ".boundary_shift_s"), ".boundary_shift_s.end");
    if (!(std::abs(m.start_shift_s) <= 1.0)) r.Fail(".boundary_shift_s.start", "must be in [-1, 1]");
    if (!(std::abs(m.end_shift_s) <= 1.0)) r.Fail(".boundary_shift_s.end", "must be in [-1, 1]");
  }
  if (j.contains("motion_prior")) {
    const Json& prior = j["motion_prior"];
    for (size_t i = 0; i < prior.size(); ++i) {
      const std::string where = ".motion_prior[" + std::to_string(i) + "]";
      PhaseMotionStats s;
      s.phase = r.ParsePhaseName(r.Field(prior[i], "phase", where), where + ".phase");
      s.chain = r.Integer(r.Field(prior[i], "chain", where), where + ".chain");
      s.frames = r.Integer(r.Field(prior[i], "frames", where), where + ".frames");
      const Eigen::VectorXd mean =
          r.Vector(r.Field(prior[i], "mean_rad_s", where), where + ".mean_rad_s", -1);
      const Eigen::VectorXd sd =
          r.Vector(r.Field(prior[i], "std_rad_s", where), where + ".std_rad_s", mean.size());
      s.mean_rad_s.assign(mean.data(), mean.data() + mean.size());
      s.std_rad_s.assign(sd.data(), sd.data() + sd.size());
      m.motion_stats.push_back(std::move(s));
    }
  }
  return m;
}

const RecognizerModel* ShippedModel() {
  static const std::unique_ptr<RecognizerModel> model = [] {
    std::unique_ptr<RecognizerModel> m;
    if (!internal::kShippedModelJson.empty()) {
      m = std::make_unique<RecognizerModel>(
          ModelFromJson(internal::kShippedModelJson, "data/models/recognizer.json"));
    }
    return m;
  }();
  return model.get();
}

}  // namespace takeoff::recognize
