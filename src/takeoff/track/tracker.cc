#include "takeoff/track/tracker.h"

#include <algorithm>
#include <cmath>

#include "takeoff/core/error.h"
#include "takeoff/track/initialise.h"

namespace takeoff::track {

void TrackerOptions::Check() const {
  filter.Check();
  scoring.Check();
  start_fit.Check();
  CheckOption(num_headings >= 1, "tracker.num_headings", num_headings, "must be >= 1");
  CheckOption(hypotheses >= 1, "tracker.hypotheses", hypotheses, "must be >= 1");
  CheckOption(decision_s >= 0, "tracker.decision_s", decision_s, "must be >= 0");
  CheckOption(start_confidence > 0 && start_confidence <= 1, "tracker.start_confidence",
              start_confidence, "must be in (0, 1]");
  CheckOption(lost_confidence >= 0 && lost_confidence < 1, "tracker.lost_confidence",
              lost_confidence, "must be in [0, 1)");
  CheckOption(min_confidence >= 0 && min_confidence <= lost_confidence, "tracker.min_confidence",
              min_confidence, "must be in [0, lost_confidence]");
  CheckOption(lost_after >= 1, "tracker.lost_after", lost_after, "must be >= 1");
  CheckOption(min_height_px >= 1, "tracker.min_height_px", min_height_px, "must be >= 1");
  CheckOption(face_weight >= 0, "tracker.face_weight", face_weight, "must be >= 0");
}

double ConfidenceOf(const FitQuality& quality) {
  return std::sqrt(std::max(0.0, quality.inside_fraction) * std::max(0.0, quality.cover_fraction));
}

Tracker::Tracker(const PoseScorer& scorer, double fps, const TrackerOptions& options)
    : scorer_(scorer), options_(options), fps_(fps) {
  CheckOption(fps > 0, "fps", fps, "must be > 0");
  decision_frames_ = static_cast<int>(std::lround(options_.decision_s * fps));
  // The filters must remember the whole decision window (it is output at the decision).
  options_.filter.history = std::max(options_.filter.lag, decision_frames_) + 2;
  options_.Check();
}

namespace {

bool HasAthlete(const vision::Evidence& evidence, int min_height_px) {
  return !evidence.status.no_person && evidence.status.athlete_box.height >= min_height_px;
}

double AngleBetween(double a, double b) {
  return std::abs(std::remainder(a - b, 2 * M_PI));
}

}  // namespace

bool Tracker::TryStart(int64_t frame, const vision::Evidence& evidence, const KeypointEvidence* keypoints) {
  if (evidence.status.cut_by_border) return false;
  target_.Prepare(evidence, options_.scoring.cover_samples);
  target_.SetKeypoints(keypoints);
  const std::vector<StartingPose> starts = StartingPoses(
      scorer_, target_, evidence.status.athlete_box, options_.num_headings, options_.start_fit, options_.face_weight);
  if (starts.empty()) return false;
  FitQuality quality;
  std::array<double, kMaxResiduals> residuals;
  scorer_.Residuals(starts[0].pose, target_, MotionPrior(), residuals.data(), &quality);
  if (ConfidenceOf(quality) < options_.start_confidence) return false;
  // The best start, then the best ones facing clearly elsewhere.
  std::vector<const StartingPose*> chosen = {&starts[0]};
  for (const StartingPose& s : starts) {
    if (static_cast<int>(chosen.size()) >= options_.hypotheses) break;
    bool distinct = true;
    for (const StartingPose* c : chosen) distinct &= AngleBetween(s.heading, c->heading) > M_PI / 2 - 1e-6;
    if (distinct) chosen.push_back(&s);
  }
  filters_.clear();
  for (const StartingPose* s : chosen) {
    auto filter = std::make_unique<ParticleFilter>(scorer_, options_.filter, fps_);
    filter->Reset(s->pose);
    filter->Step(frame, target_);
    filters_.push_back(std::move(filter));
  }
  face_cost_.assign(filters_.size(), 0.0);
  AddFaceCosts(keypoints);
  pending_.push_back({frame, 0});
  low_streak_ = 0;
  mode_ = (filters_.size() > 1 && decision_frames_ > 0) ? Mode::kDeciding : Mode::kTracking;
  return true;
}

void Tracker::EmitFiltered(bool all, std::vector<TrackedFrame>* finished) {
  if (filters_.empty()) return;
  const ParticleFilter& filter = *filters_[0];
  while (!pending_.empty()) {
    const int back = static_cast<int>(filter.num_steps() - 1 - pending_.front().step);
    if (!all && back < options_.filter.lag) break;
    const FilterEstimate estimate = filter.Smoothed(back);
    TrackedFrame out;
    out.frame = pending_.front().frame;
    out.confidence = ConfidenceOf(estimate.quality);
    // A frame the model hardly explains is lost, whatever its neighbours.
    out.status = out.confidence >= options_.min_confidence ? io::FrameStatus::kTracked : io::FrameStatus::kLost;
    if (out.status == io::FrameStatus::kTracked) out.pose = estimate.pose;
    finished->push_back(out);
    pending_.pop_front();
  }
}

void Tracker::AddFaceCosts(const KeypointEvidence* keypoints) {
  if (keypoints == nullptr || options_.face_weight == 0) return;
  for (size_t i = 0; i < filters_.size(); ++i) {
    face_cost_[i] += options_.face_weight * FaceCost(scorer_.camera(), scorer_.skeleton().Stature(),
                                                     scorer_.options(), keypoints, filters_[i]->best_pose());
  }
}

void Tracker::Decide() {
  size_t best = 0;
  for (size_t i = 1; i < filters_.size(); ++i) {
    if (filters_[i]->total_cost() + face_cost_[i] < filters_[best]->total_cost() + face_cost_[best]) best = i;
  }
  if (best != 0) std::swap(filters_[0], filters_[best]);
  filters_.resize(1);
  face_cost_.resize(1);
}

void Tracker::EndTrack(int lost_tail, std::vector<TrackedFrame>* finished) {
  if (mode_ == Mode::kDeciding) Decide();
  // Frames before the losing streak are final now; the streak's frames are lost.
  std::vector<Pending> tail;
  while (lost_tail-- > 0 && !pending_.empty()) {
    tail.insert(tail.begin(), pending_.back());
    pending_.pop_back();
  }
  EmitFiltered(true, finished);
  for (const Pending& p : tail) {
    TrackedFrame out;
    out.frame = p.frame;
    out.status = io::FrameStatus::kLost;
    finished->push_back(out);
  }
  filters_.clear();
  pending_.clear();
  mode_ = Mode::kSearching;
  low_streak_ = 0;
}

void Tracker::Push(int64_t frame, const vision::Evidence& evidence, std::vector<TrackedFrame>* finished,
                   const KeypointEvidence* keypoints) {
  if (mode_ == Mode::kSearching) {
    const bool person = HasAthlete(evidence, options_.min_height_px);
    if (person && TryStart(frame, evidence, keypoints)) return;
    TrackedFrame out;
    out.frame = frame;
    out.status = person ? io::FrameStatus::kInitialising : io::FrameStatus::kLost;
    finished->push_back(out);
    return;
  }
  if (!HasAthlete(evidence, options_.min_height_px)) {
    EndTrack(0, finished);
    TrackedFrame out;
    out.frame = frame;
    out.status = io::FrameStatus::kLost;
    finished->push_back(out);
    return;
  }
  target_.Prepare(evidence, options_.scoring.cover_samples);
  target_.SetKeypoints(keypoints);
  for (auto& filter : filters_) filter->Step(frame, target_);
  pending_.push_back({frame, filters_[0]->num_steps() - 1});
  if (mode_ == Mode::kDeciding) {
    AddFaceCosts(keypoints);
    double confidence = 0;
    for (const auto& filter : filters_) confidence = std::max(confidence, ConfidenceOf(filter->best_quality()));
    low_streak_ = confidence < options_.lost_confidence ? low_streak_ + 1 : 0;
    if (low_streak_ >= options_.lost_after) {
      EndTrack(low_streak_, finished);
      return;
    }
    if (filters_[0]->num_steps() <= decision_frames_) return;
    Decide();
    mode_ = Mode::kTracking;
    EmitFiltered(false, finished);
    return;
  }
  const double confidence = ConfidenceOf(filters_[0]->best_quality());
  low_streak_ = confidence < options_.lost_confidence ? low_streak_ + 1 : 0;
  if (low_streak_ >= options_.lost_after) {
    EndTrack(low_streak_, finished);
    return;
  }
  EmitFiltered(false, finished);
}

cv::Rect Tracker::ExpectedBox(double margin) const {
  if (mode_ == Mode::kSearching || filters_.empty()) return {};
  SegmentPoses world_from_segment;
  ForwardKinematics(scorer_.skeleton(), filters_[0]->best_pose(), &world_from_segment);
  ImageCapsules capsules;
  ProjectSolids(scorer_.camera(), scorer_.solids(), world_from_segment, &capsules);
  float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
  for (const ImageCapsule& c : capsules) {
    if (!c.visible) continue;
    for (const auto& [p, r] : {std::pair(c.a, c.radius_a), std::pair(c.b, c.radius_b)}) {
      x0 = std::min(x0, p.x() - r);
      y0 = std::min(y0, p.y() - r);
      x1 = std::max(x1, p.x() + r);
      y1 = std::max(y1, p.y() + r);
    }
  }
  if (!(x1 > x0 && y1 > y0)) return {};
  const float grow = static_cast<float>(margin) * std::max(x1 - x0, y1 - y0);
  return cv::Rect(cv::Point(static_cast<int>(std::floor(x0 - grow)), static_cast<int>(std::floor(y0 - grow))),
                  cv::Point(static_cast<int>(std::ceil(x1 + grow)), static_cast<int>(std::ceil(y1 + grow))));
}

void Tracker::Finish(std::vector<TrackedFrame>* finished) {
  if (mode_ != Mode::kSearching) EndTrack(low_streak_ >= options_.lost_after ? low_streak_ : 0, finished);
}

}  // namespace takeoff::track
