#include "takeoff/eval/evaluate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>
#include <utility>

#include "takeoff/core/error.h"
#include "takeoff/eval/flexion_angles.h"
#include "takeoff/eval/similarity.h"

namespace takeoff::eval {
namespace {

using io::kNumKeypoints;

constexpr int kPelvisIndex = 0;

// Running mean of a quantity.
struct Mean {
  double sum = 0.0;
  int64_t count = 0;
  void Add(double value) {
    sum += value;
    ++count;
  }
  std::optional<double> Get() const {
    if (count == 0) return std::nullopt;
    return sum / static_cast<double>(count);
  }
  std::optional<double> Rms() const {
    if (count == 0) return std::nullopt;
    return std::sqrt(sum / static_cast<double>(count));
  }
};

bool HasKeypoints(const io::FrameRecord& frame) {
  return frame.keypoints_2d.has_value() && frame.keypoints_3d.has_value();
}

bool IsTracked(const io::FrameRecord& frame) {
  return frame.status == io::FrameStatus::kTracked && HasKeypoints(frame);
}

// Athlete's image height of a truth frame (docs/eval.md): the 2D length of the
// chain head - neck - pelvis plus the mean over sides of hip - knee - ankle;
// the keypoint bounding-box height when that chain is degenerate.
double AthleteImageHeightPx(const io::Keypoints2d& k) {
  const auto d = [&](int a, int b) { return (k[a] - k[b]).norm(); };
  const double chain = d(10, 9) + d(9, 0) + 0.5 * (d(1, 2) + d(2, 3) + d(5, 6) + d(6, 7));
  if (chain > 1e-9) return chain;
  double v_min = std::numeric_limits<double>::infinity();
  double v_max = -v_min;
  for (const Eigen::Vector2d& p : k) {
    v_min = std::min(v_min, p.y());
    v_max = std::max(v_max, p.y());
  }
  return v_max - v_min;
}

// Frames of the inclusive interval overlap of two jumps' [takeoff, landing].
int64_t Overlap(const io::JumpRecord& a, const io::JumpRecord& b) {
  return std::min(a.landing_frame, b.landing_frame) - std::max(a.takeoff_frame, b.takeoff_frame) +
         1;
}

struct PhaseChange {
  int64_t frame;
  io::Phase from;
  io::Phase to;
};

// Phase changes of a file's frames in frame order (consecutive list entries).
std::vector<PhaseChange> PhaseChanges(const io::AnalysisFile& file) {
  std::vector<const io::FrameRecord*> frames;
  frames.reserve(file.frames.size());
  for (const io::FrameRecord& f : file.frames) frames.push_back(&f);
  std::stable_sort(frames.begin(), frames.end(),
                   [](const auto* a, const auto* b) { return a->frame < b->frame; });
  std::vector<PhaseChange> changes;
  for (size_t i = 1; i < frames.size(); ++i) {
    if (frames[i]->phase != frames[i - 1]->phase) {
      changes.push_back({frames[i]->frame, frames[i - 1]->phase, frames[i]->phase});
    }
  }
  return changes;
}

void EvaluateFrames(const io::AnalysisFile& truth, const io::AnalysisFile& result,
                    const EvalOptions& options, ClipEval* clip) {
  std::map<int64_t, const io::FrameRecord*> result_by_index;
  for (const io::FrameRecord& f : result.frames) result_by_index.emplace(f.frame, &f);

  Mean error_2d, pck, mpjpe, pa_mpjpe, com;
  std::array<Mean, kNumAngleFamilies> angle_sq;
  for (const io::FrameRecord& t : truth.frames) {
    if (!HasKeypoints(t)) continue;
    ++clip->num_truth_frames;
    const auto it = result_by_index.find(t.frame);
    const io::FrameRecord* r =
        it != result_by_index.end() && IsTracked(*it->second) ? it->second : nullptr;
    if (r == nullptr) {
      for (int i = 0; i < kNumKeypoints; ++i) pck.Add(0.0);
      continue;
    }
    ++clip->num_tracked_frames;

    const io::Keypoints2d& t2 = *t.keypoints_2d;
    const io::Keypoints2d& r2 = *r->keypoints_2d;
    const double radius_px = options.pck_fraction * AthleteImageHeightPx(t2);
    double sum_2d = 0.0;
    for (int i = 0; i < kNumKeypoints; ++i) {
      const double e = (r2[i] - t2[i]).norm();
      sum_2d += e;
      pck.Add(e <= radius_px ? 1.0 : 0.0);
    }
    error_2d.Add(sum_2d / kNumKeypoints);

    const io::Keypoints3d& t3 = *t.keypoints_3d;
    const io::Keypoints3d& r3 = *r->keypoints_3d;
    double sum_root = 0.0;
    for (int i = 0; i < kNumKeypoints; ++i) {
      sum_root += ((r3[i] - r3[kPelvisIndex]) - (t3[i] - t3[kPelvisIndex])).norm();
    }
    mpjpe.Add(1000.0 * sum_root / kNumKeypoints);

    double sum_pa = 0.0;  // identical keypoints: exactly 0, without round-off of the SVD
    if (r3 != t3) {
      const std::vector<Eigen::Vector3d> source(r3.begin(), r3.end());
      const std::vector<Eigen::Vector3d> target(t3.begin(), t3.end());
      const Similarity3d truth_from_result = AlignSimilarity(source, target);
      for (int i = 0; i < kNumKeypoints; ++i) sum_pa += (truth_from_result * r3[i] - t3[i]).norm();
    }
    pa_mpjpe.Add(1000.0 * sum_pa / kNumKeypoints);

    if (t.com && r->com) com.Add(1000.0 * (*r->com - *t.com).norm());

    const FlexionAnglesDeg ta = FlexionAnglesFromKeypoints(t3);
    const FlexionAnglesDeg ra = FlexionAnglesFromKeypoints(r3);
    for (int f = 0; f < kNumAngleFamilies; ++f) {
      for (int side = 0; side < 2; ++side) {
        const double d = AngleDifferenceDeg(ra[f][side], ta[f][side]);
        angle_sq[f].Add(d * d);
      }
    }
  }

  ClipSummary& s = clip->summary;
  if (clip->num_truth_frames > 0) {
    s.fraction_tracked = static_cast<double>(clip->num_tracked_frames) /
                         static_cast<double>(clip->num_truth_frames);
  }
  s.error_2d_px = error_2d.Get();
  s.pck = pck.Get();
  s.mpjpe_mm = mpjpe.Get();
  s.pa_mpjpe_mm = pa_mpjpe.Get();
  s.com_error_mm = com.Get();
  s.knee_rmse_deg = angle_sq[static_cast<int>(AngleFamily::kKnee)].Rms();
  s.hip_rmse_deg = angle_sq[static_cast<int>(AngleFamily::kHip)].Rms();
  s.elbow_rmse_deg = angle_sq[static_cast<int>(AngleFamily::kElbow)].Rms();
  s.shoulder_rmse_deg = angle_sq[static_cast<int>(AngleFamily::kShoulder)].Rms();
}

void EvaluateJumps(const io::AnalysisFile& truth, const io::AnalysisFile& result,
                   ClipEval* clip) {
  clip->num_truth_jumps = static_cast<int>(truth.jumps.size());
  clip->num_result_jumps = static_cast<int>(result.jumps.size());

  // Greedy one-to-one matching, largest overlap first (ties: earlier truth, then result).
  std::vector<std::tuple<int64_t, int, int>> pairs;  // (-overlap, truth, result)
  for (int t = 0; t < clip->num_truth_jumps; ++t) {
    for (int r = 0; r < clip->num_result_jumps; ++r) {
      const int64_t overlap = Overlap(truth.jumps[t], result.jumps[r]);
      if (overlap > 0) pairs.emplace_back(-overlap, t, r);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<std::optional<int>> match(truth.jumps.size());
  std::vector<bool> result_used(result.jumps.size(), false);
  for (const auto& [neg_overlap, t, r] : pairs) {
    if (match[t] || result_used[r]) continue;
    match[t] = r;
    result_used[r] = true;
  }

  std::array<Mean, kNumJumpMetrics> mae;
  int skill_matches = 0;
  for (int t = 0; t < clip->num_truth_jumps; ++t) {
    JumpEval j;
    j.truth_index = t;
    j.truth_skill = truth.jumps[t].skill;
    j.result_index = match[t];
    if (match[t]) {
      const io::JumpRecord& rj = result.jumps[*match[t]];
      ++clip->num_matched_jumps;
      j.result_skill = rj.skill;
      j.skill_match = rj.skill == j.truth_skill;
      if (j.skill_match) ++skill_matches;
      const auto tv = JumpMetricValues(truth.jumps[t]);
      const auto rv = JumpMetricValues(rj);
      for (int m = 0; m < kNumJumpMetrics; ++m) {
        j.errors[m] = rv[m] - tv[m];
        mae[m].Add(std::abs(*j.errors[m]));
      }
    }
    clip->jumps.push_back(j);
  }
  ClipSummary& s = clip->summary;
  if (clip->num_truth_jumps > 0) {
    s.jump_recall = static_cast<double>(clip->num_matched_jumps) / clip->num_truth_jumps;
    s.skill_accuracy = static_cast<double>(skill_matches) / clip->num_truth_jumps;
  }
  for (int m = 0; m < kNumJumpMetrics; ++m) s.jump_metric_mae[m] = mae[m].Get();
}

void EvaluatePhases(const io::AnalysisFile& truth, const io::AnalysisFile& result,
                    ClipEval* clip) {
  const std::vector<PhaseChange> result_changes = PhaseChanges(result);
  Mean error;
  int found = 0;
  for (const PhaseChange& tc : PhaseChanges(truth)) {
    PhaseBoundaryEval b;
    b.truth_frame = tc.frame;
    b.from = tc.from;
    b.to = tc.to;
    for (const PhaseChange& rc : result_changes) {
      if (rc.from != tc.from || rc.to != tc.to) continue;
      const int64_t d = rc.frame > tc.frame ? rc.frame - tc.frame : tc.frame - rc.frame;
      if (!b.error_frames || d < *b.error_frames) b.error_frames = d;
    }
    if (b.error_frames) {
      ++found;
      error.Add(static_cast<double>(*b.error_frames));
    }
    clip->phase_boundaries.push_back(b);
  }
  if (!clip->phase_boundaries.empty()) {
    clip->summary.phase_recall =
        static_cast<double>(found) / static_cast<double>(clip->phase_boundaries.size());
  }
  clip->summary.phase_error_frames = error.Get();
}

// Every scalar field of ClipSummary except jump_metric_mae.
constexpr std::array<std::optional<double> ClipSummary::*, 14> kSummaryFields = {
    &ClipSummary::fraction_tracked,  &ClipSummary::error_2d_px,   &ClipSummary::pck,
    &ClipSummary::mpjpe_mm,          &ClipSummary::pa_mpjpe_mm,   &ClipSummary::com_error_mm,
    &ClipSummary::knee_rmse_deg,     &ClipSummary::hip_rmse_deg,  &ClipSummary::elbow_rmse_deg,
    &ClipSummary::shoulder_rmse_deg, &ClipSummary::jump_recall,   &ClipSummary::skill_accuracy,
    &ClipSummary::phase_recall,      &ClipSummary::phase_error_frames};

}  // namespace

void EvalOptions::Check() const {
  CheckOption(pck_fraction > 0.0 && pck_fraction <= 1.0, "pck_fraction", pck_fraction,
              "0 < pck_fraction <= 1");
}

std::array<double, kNumJumpMetrics> JumpMetricValues(const io::JumpRecord& j) {
  return {static_cast<double>(j.takeoff_frame),
          static_cast<double>(j.landing_frame),
          j.takeoff_time_s,
          j.landing_time_s,
          j.flight_time_s,
          j.takeoff_velocity_mps.x(),
          j.takeoff_velocity_mps.y(),
          j.takeoff_velocity_mps.z(),
          j.takeoff_speed_mps,
          j.takeoff_angle_deg,
          j.height_m,
          j.height_from_flight_time_m,
          j.com_peak_height_m,
          j.distance_m,
          j.somersault_deg,
          j.twist_deg,
          j.max_split_deg,
          j.base_of_support_at_takeoff_m};
}

ClipEval EvaluateClip(const io::AnalysisFile& truth, const io::AnalysisFile& result,
                      const EvalOptions& options, const std::string& clip_name) {
  options.Check();
  if (truth.format != io::AnalysisFormat::kTruth) {
    throw InputError(clip_name + ": the truth file must declare \"format\": \"takeoff-truth\", got \"" +
                     std::string(io::AnalysisFormatName(truth.format)) + "\"");
  }
  ClipEval clip;
  clip.clip = clip_name;
  EvaluateFrames(truth, result, options, &clip);
  EvaluateJumps(truth, result, &clip);
  EvaluatePhases(truth, result, &clip);
  return clip;
}

EvalReport Aggregate(std::vector<ClipEval> clips) {
  EvalReport report;
  report.clips = std::move(clips);
  for (const auto field : kSummaryFields) {
    Mean mean;
    for (const ClipEval& c : report.clips) {
      if (c.summary.*field) mean.Add(*(c.summary.*field));
    }
    report.mean.*field = mean.Get();
  }
  for (int m = 0; m < kNumJumpMetrics; ++m) {
    Mean mean;
    for (const ClipEval& c : report.clips) {
      if (c.summary.jump_metric_mae[m]) mean.Add(*c.summary.jump_metric_mae[m]);
    }
    report.mean.jump_metric_mae[m] = mean.Get();
  }
  return report;
}

EvalReport Evaluate(const io::AnalysisFile& truth, const io::AnalysisFile& result,
                    const EvalOptions& options) {
  std::vector<ClipEval> clips;
  clips.push_back(EvaluateClip(truth, result, options));
  return Aggregate(std::move(clips));
}

}  // namespace takeoff::eval
