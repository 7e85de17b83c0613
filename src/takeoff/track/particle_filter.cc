#include "takeoff/track/particle_filter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "takeoff/core/check.h"
#include "takeoff/core/error.h"
#include "takeoff/core/parallel_for.h"
#include "takeoff/geom/rotation.h"
#include "takeoff/track/pose_space.h"

namespace takeoff::track {

void ParticleFilterOptions::Check() const {
  CheckOption(num_particles >= 8, "filter.num_particles", num_particles, "must be >= 8");
  CheckOption(num_layers >= 0, "filter.num_layers", num_layers, "must be >= 0");
  CheckOption(survival > 0 && survival < 1, "filter.survival", survival, "must be in (0, 1)");
  CheckOption(lag >= 0, "filter.lag", lag, "must be >= 0");
  CheckOption(history == 0 || history >= lag + 1, "filter.history", history, "must be 0 or >= lag + 1");
  CheckOption(position_noise_m > 0, "filter.position_noise_m", position_noise_m, "must be > 0");
  CheckOption(depth_noise_share > 0 && depth_noise_share <= 1, "filter.depth_noise_share",
              depth_noise_share, "must be in (0, 1]");
  CheckOption(rotation_noise_rad > 0, "filter.rotation_noise_rad", rotation_noise_rad, "must be > 0");
  CheckOption(trunk_noise_rad > 0, "filter.trunk_noise_rad", trunk_noise_rad, "must be > 0");
  CheckOption(limb_noise_rad > 0, "filter.limb_noise_rad", limb_noise_rad, "must be > 0");
  CheckOption(velocity_damping >= 0 && velocity_damping <= 1, "filter.velocity_damping",
              velocity_damping, "must be in [0, 1]");
  CheckOption(velocity_gain > 0 && velocity_gain <= 1, "filter.velocity_gain", velocity_gain, "must be in (0, 1]");
  CheckOption(airborne_rotation_factor >= 1, "filter.airborne_rotation_factor",
              airborne_rotation_factor, "must be >= 1");
  CheckOption(prior_sigmas > 0, "filter.prior_sigmas", prior_sigmas, "must be > 0");
  CheckOption(mirror_every >= 0, "filter.mirror_every", mirror_every, "must be >= 0");
  CheckOption(mirror_margin >= 0, "filter.mirror_margin", mirror_margin, "must be >= 0");
  CheckOption(region_memory >= 1, "filter.region_memory", region_memory, "must be >= 1");
  CheckOption(region_min_fit >= 0 && region_min_fit <= 1, "filter.region_min_fit", region_min_fit, "must be in [0, 1]");
  CheckOption(cue_proposal_every >= 0, "filter.cue_proposal_every", cue_proposal_every, "must be >= 0");
  cue_proposal.Check();
  fit.Check();
}

namespace {

// Counter-based normal random numbers: the stream of (seed, frame, round,
// particle) is independent of which thread draws it.
class Stream {
 public:
  Stream(uint64_t seed, int64_t frame, int round, int particle)
      : state_(Mix(seed ^ Mix(static_cast<uint64_t>(frame) * 0x9E3779B97F4A7C15ull ^
                              (static_cast<uint64_t>(round) << 40) ^ static_cast<uint64_t>(particle)))) {}
  double Uniform() { return (Next() >> 11) * 0x1.0p-53; }
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = std::max(Uniform(), 1e-300);
    const double u2 = Uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    spare_ = radius * std::sin(2 * M_PI * u2);
    has_spare_ = true;
    return radius * std::cos(2 * M_PI * u2);
  }

 private:
  static uint64_t Mix(uint64_t z) {
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  uint64_t Next() { return Mix(state_++); }
  uint64_t state_;
  double spare_ = 0;
  bool has_spare_ = false;
};

// The partitions of the hierarchical sampling, as [first, first + count) of a PoseVector.
struct Partition {
  int first;
  int count;
};
constexpr Partition kRootAndTrunk{0, kNumRootDofs + 3};                      // root, lumbar
constexpr Partition kLegs{kJointIndex + static_cast<int>(Dof::kLeftHipFlexion), 10};
constexpr Partition kArms{kJointIndex + static_cast<int>(Dof::kLeftClavicleElevation), 14};
constexpr Partition kHead{kJointIndex + static_cast<int>(Dof::kNeckFlexion), 5};
constexpr std::array<Partition, 4> kPartitions = {kRootAndTrunk, kLegs, kArms, kHead};

constexpr int kChunk = 8;  // particles per parallel chunk

// The same observation model with a detector whose left and right do not
// matter (a swapped pair costs nothing): what judges a mirror image.
PoseScorer SideBlind(const PoseScorer& scorer) {
  ScoringOptions options = scorer.options();
  options.cue_swap_penalty = 0;
  return PoseScorer(scorer.skeleton(), scorer.solids(), scorer.camera(), options);
}

bool IsTrunkDof(int dof) {
  return dof <= static_cast<int>(Dof::kLeftClavicleProtraction) ||
         dof == static_cast<int>(Dof::kRightClavicleElevation) ||
         dof == static_cast<int>(Dof::kRightClavicleProtraction);
}

// Lowest point of the feet above the floor (ankle joint centres minus the ankle height).
double FeetClearance(const Skeleton& skeleton, const Pose& pose) {
  const Keypoints k = KeypointsFromPose(skeleton, pose);
  const double ankle = skeleton.dimension(Dimension::kAnkleHeight);
  return std::min({k[static_cast<int>(Keypoint::kLeftAnkle)].z() - ankle,
                   k[static_cast<int>(Keypoint::kRightAnkle)].z() - ankle,
                   k[static_cast<int>(Keypoint::kLeftToe)].z(),
                   k[static_cast<int>(Keypoint::kRightToe)].z()});
}

}  // namespace

ParticleFilter::ParticleFilter(const PoseScorer& scorer, const ParticleFilterOptions& options,
                               double fps)
    : scorer_(scorer), side_blind_scorer_(SideBlind(scorer)), options_(options) {
  options_.Check();
  CheckOption(fps > 0, "fps", fps, "must be > 0");
  noise_scale_ = std::sqrt(30.0 / fps);
  noise_.head<3>().setConstant(options_.position_noise_m);
  noise_[1] *= options_.depth_noise_share;  // world y: away from the camera
  noise_.segment<3>(kRootRotationIndex).setConstant(options_.rotation_noise_rad);
  for (int i = 0; i < kNumJointDofs; ++i) {
    noise_[kJointIndex + i] = IsTrunkDof(i) ? options_.trunk_noise_rad : options_.limb_noise_rad;
  }
  noise_ *= noise_scale_;
  const int n = options_.num_particles;
  particles_.resize(n);
  scratch_.resize(n);
  weights_.resize(n);
  cumulative_.resize(n);
  history_.resize(options_.history > 0 ? options_.history : options_.lag + 1);
  for (Generation& g : history_) {
    g.poses.resize(n);
    g.parents.resize(n);
  }
  fit_workspaces_.resize(1);
}

void ParticleFilter::Reset(const Pose& pose) {
  appearance_.Clear();
  for (Particle& p : particles_) {
    p.pose = pose;
    p.velocity.setZero();
    p.cost = 0;
    p.parent = 0;
  }
  best_pose_ = pose;
  best_quality_ = FitQuality();
  steps_ = 0;
  total_cost_ = 0;
}

MotionPrior ParticleFilter::PriorFor(const Particle& particle) const {
  MotionPrior prior;
  prior.velocity = particle.velocity;
  return prior;
}

void ParticleFilter::Predict(int64_t frame) {
  const int n = options_.num_particles;
  const double dt = noise_scale_ * noise_scale_ / 30.0;  // 1 / fps
  const double g_per_frame2 = 9.81 * dt * dt;
  ParallelFor(n, kChunk, options_.num_threads, [&](int, int begin, int end) {
    for (int i = begin; i < end; ++i) {
      Particle& p = particles_[i];
      Stream stream(options_.seed, frame, 0, i);
      PoseVector step = options_.velocity_damping * p.velocity;
      const bool airborne = FeetClearance(scorer_.skeleton(), p.pose) > 0.05;
      if (steps_ > 1 && airborne) step[2] -= g_per_frame2;  // ballistic: the root falls under gravity
      // The first frames after a reset know no velocity: wider noise. Off the
      // floor the body may spin fast (saltos): wider rotation noise.
      // Particle 0 is the elite (the best of the last frame): it follows the
      // motion model exactly, so the filter never loses what it had.
      const double widen = i == 0 ? 0.0 : (steps_ <= 1 ? 2.0 : 1.0);
      const double spin = airborne ? options_.airborne_rotation_factor : 1.0;
      for (int k = 0; k < kNumPoseDofs; ++k) {
        const bool rotation = k >= kRootRotationIndex && k < kRootRotationIndex + 3;
        step[k] += widen * (rotation ? spin : 1.0) * noise_[k] * stream.Normal();
      }
      parents_[i] = p.pose;
      p.pose = ApplyStep(p.pose, step);
      p.parent = i;
      p.parent_mirrored = false;
    }
  });
}

void ParticleFilter::ProposeFromCue(const FrameTarget& target) {
  const int every = options_.cue_proposal_every;
  if (every <= 0 || target.keypoints() == nullptr || target.keypoints()->empty()) return;
  const int n = options_.num_particles;
  ParallelFor(n, kChunk, options_.num_threads, [&](int, int begin, int end) {
    for (int i = std::max(begin, 1); i < end; ++i) {  // the elite stays
      if (i % every != every - 1) continue;
      AimLimbsAtCue(scorer_.skeleton(), scorer_.camera(), *target.keypoints(), options_.cue_proposal,
                    &particles_[i].pose);
    }
  });
}

void ParticleFilter::Perturb(int64_t frame, int round, int first, int count, double scale) {
  const int n = options_.num_particles;
  ParallelFor(n, kChunk, options_.num_threads, [&](int, int begin, int end) {
    for (int i = std::max(begin, 1); i < end; ++i) {  // the elite stays
      Stream stream(options_.seed, frame, round, i);
      PoseVector step = PoseVector::Zero();
      for (int k = first; k < first + count; ++k) step[k] = scale * noise_[k] * stream.Normal();
      particles_[i].pose = ApplyStep(particles_[i].pose, step);
    }
  });
}

void ParticleFilter::Weigh(const FrameTarget& target) {
  const int n = options_.num_particles;
  ParallelFor(n, kChunk, options_.num_threads, [&](int, int begin, int end) {
    for (int i = begin; i < end; ++i) {
      particles_[i].cost = scorer_.Cost(particles_[i].pose, target, PriorFor(particles_[i]));
    }
  });
  // Sharpness beta with effective sample size = survival * n (bisection on log beta).
  const double min_cost = std::min_element(particles_.begin(), particles_.end(),
                                           [](const Particle& a, const Particle& b) {
                                             return a.cost < b.cost;
                                           })->cost;
  auto ess_for = [&](double beta) {
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
      const double w = std::exp(-beta * (particles_[i].cost - min_cost));
      weights_[i] = w;
      sum += w;
      sum2 += w * w;
    }
    return sum * sum / (sum2 * n);
  };
  double lo = -12, hi = 4;  // log10 beta
  for (int it = 0; it < 30; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (ess_for(std::pow(10.0, mid)) > options_.survival) lo = mid; else hi = mid;
  }
  ess_for(std::pow(10.0, lo));
  const double total = std::accumulate(weights_.begin(), weights_.end(), 0.0);
  for (double& w : weights_) w /= total;
}

void ParticleFilter::Resample(int64_t frame, int round) {
  const int n = options_.num_particles;
  double c = 0;
  for (int i = 0; i < n; ++i) cumulative_[i] = (c += weights_[i]);
  // Systematic: r_j = (j + u) / n; particle = smallest i with c(i) >= r_j.
  Stream stream(options_.seed, frame, 1000 + round, 0);
  const double u = stream.Uniform();
  int i = 0;
  for (int j = 0; j < n; ++j) {
    const double r = (j + u) / n * c;
    while (i < n - 1 && cumulative_[i] < r) ++i;
    scratch_[j] = particles_[i];
  }
  // The elite: the lowest cost goes to index 0 whatever the draw.
  int best = 0;
  for (int k = 1; k < n; ++k) {
    if (particles_[k].cost < particles_[best].cost) best = k;
  }
  scratch_[0] = particles_[best];
  particles_.swap(scratch_);
}

void ParticleFilter::Step(int64_t frame, const FrameTarget& frame_target) {
  // With the region term, the frame as this hypothesis scores it: with the
  // texture it has learned (a copy of the target, fixed-size); without, as given.
  if (options_.region) {
    scored_target_ = frame_target;
    scored_target_.SetAppearance(&appearance_);
  }
  const FrameTarget& target = options_.region ? scored_target_ : frame_target;
  const int n = options_.num_particles;
  if (parents_.size() != static_cast<size_t>(n)) parents_.resize(n);
  Predict(frame);
  ProposeFromCue(target);
  Weigh(target);
  Resample(frame, 0);
  int round = 1;
  for (int layer = 0; layer < options_.num_layers; ++layer) {
    const double scale = 0.5 / (1 << layer);
    for (const Partition& part : kPartitions) {
      Perturb(frame, round, part.first, part.count, scale);
      Weigh(target);
      Resample(frame, round);
      ++round;
    }
  }
  // Local minimisation of the best particle, which takes the place of the worst.
  int best = 0, worst = 0;
  for (int i = 1; i < n; ++i) {
    if (particles_[i].cost < particles_[best].cost) best = i;
    if (particles_[i].cost > particles_[worst].cost) worst = i;
  }
  Particle refined = particles_[best];
  MotionPrior prior = PriorFor(refined);
  prior.active = steps_ > 0;
  prior.predicted = ApplyStep(ParentOf(refined), options_.velocity_damping * refined.velocity);
  prior.sigma = options_.prior_sigmas * noise_;
  LocalFit(scorer_, target, prior, options_.fit, &fit_workspaces_[0], &refined.pose);
  refined.cost = scorer_.Cost(refined.pose, target, PriorFor(refined));
  if (refined.cost <= particles_[best].cost) {
    particles_[worst] = particles_[0];
    particles_[0] = refined;
  }
  if (options_.mirror_every > 0 && steps_ > 0 && steps_ % options_.mirror_every == 0) TryMirrors(target);
  best = 0;
  // Final weights for the smoothing: the likelihood at this frame.
  Weigh(target);
  for (int i = 0; i < n; ++i) {
    if (particles_[i].cost < particles_[best].cost) best = i;
  }
  // New velocities and the generation record.
  Generation& g = history_[steps_ % history_.size()];
  for (int i = 0; i < n; ++i) {
    Particle& p = particles_[i];
    // Velocity: the last step, smoothed (the raw step carries the process noise).
    p.velocity += options_.velocity_gain * (Difference(p.pose, ParentOf(p)) - p.velocity);
    g.poses[i] = p.pose;
    g.parents[i] = p.parent;
  }
  best_pose_ = particles_[best].pose;
  MotionPrior quality_prior = PriorFor(particles_[best]);
  std::array<double, kMaxResiduals> residuals;
  scorer_.Residuals(best_pose_, target, quality_prior, residuals.data(), &best_quality_);
  g.quality = best_quality_;
  total_cost_ += best_quality_.cost;
  // Frames fitted well teach the texture (a poor fit would teach the wrong
  // segment the colours).
  if (options_.region && best_quality_.inside_fraction >= options_.region_min_fit &&
      best_quality_.cover_fraction >= options_.region_min_fit) {
    scorer_.Observe(best_pose_, target, options_.region_memory, &appearance_);
  }
  frame_ = frame;
  ++steps_;
}

void ParticleFilter::TryMirrors(const FrameTarget& target) {
  const int n = options_.num_particles;
  int best = 0;
  for (int i = 1; i < n; ++i) {
    if (particles_[i].cost < particles_[best].cost) best = i;
  }
  const Particle& source = particles_[best];
  // Off the floor, or upside down, the body spins: its mirror image is left
  // to the filter. Standing and crouching is where a wrong facing shows.
  if (FeetClearance(scorer_.skeleton(), source.pose) > 0.05) return;
  const Eigen::Vector3d up = QuaternionFromRotationVector(source.pose.root_rotation) * Eigen::Vector3d::UnitZ();
  if (up.z() < std::cos(M_PI / 4)) return;
  Eigen::Vector3d normal = source.pose.root_position - scorer_.camera().world_from_camera().translation;
  normal.z() = 0;
  if (normal.norm() < 1e-6) return;
  normal.normalize();
  // Which reading is right is for the image to say, helped by where the
  // detector sees the joints but not by which side it calls them: its left
  // and right are what a mirror image exchanges, and a detector that swaps
  // them for a few frames must not turn the body round. So both fits and
  // the comparison use the side-blind scorer. The baseline is the source
  // fitted the same way, free of the motion prior, so neither side gains
  // from a fit the other did not get.
  const PoseScorer& judge = side_blind_scorer_;
  Pose refitted = source.pose;
  LocalFit(judge, target, MotionPrior(), options_.fit, &fit_workspaces_[0], &refitted);
  const double baseline = std::min(judge.Cost(source.pose, target, PriorFor(source)),
                                   judge.Cost(refitted, target, PriorFor(source)));
  Particle winner;
  double winner_cost = baseline * (1 - options_.mirror_margin);
  MirrorReading winning = MirrorReading::kSwapSides;
  bool found = false;
  for (MirrorReading reading : {MirrorReading::kSwapSides, MirrorReading::kReverseFront}) {
    Particle mirrored;
    mirrored.pose = MirroredPose(source.pose, normal, reading);
    mirrored.parent = source.parent;  // its ancestry, for the smoothing
    mirrored.parent_mirrored = true;
    LocalFit(judge, target, MotionPrior(), options_.fit, &fit_workspaces_[0], &mirrored.pose);
    const double cost = judge.Cost(mirrored.pose, target, PriorFor(mirrored));
    if (cost < winner_cost) {
      mirrored.cost = scorer_.Cost(mirrored.pose, target, PriorFor(mirrored));
      winner = mirrored;
      winner_cost = cost;
      winning = reading;
      found = true;
    }
  }
  if (!found) return;
  // Its motion so far is the mirror image of its source's.
  const Pose& parent = ParentOf(source);
  const Pose mirrored_parent = MirroredPose(parent, normal, winning);
  winner.velocity = Difference(MirroredPose(ApplyStep(parent, source.velocity), normal, winning), mirrored_parent);
  mirror_parent_ = mirrored_parent;
  // The mirror image becomes the elite and fills the worse half.
  std::vector<int>& order = mirror_order_;
  order.resize(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return particles_[a].cost < particles_[b].cost; });
  for (int k = n / 2; k < n; ++k) particles_[order[k]] = winner;
  particles_[0] = winner;
}

FilterEstimate ParticleFilter::Smoothed(int frames_back) const {
  TAKEOFF_CHECK(frames_back >= 0 && frames_back < static_cast<int>(history_.size()) && frames_back < steps_);
  const int n = options_.num_particles;
  const int ring = static_cast<int>(history_.size());
  // Trace every current particle back to the frame `frames_back` ago.
  thread_local std::vector<int> index;
  index.resize(n);
  std::iota(index.begin(), index.end(), 0);
  for (int back = 0; back < frames_back; ++back) {
    const Generation& g = history_[(steps_ - 1 - back) % ring];
    for (int i = 0; i < n; ++i) index[i] = g.parents[index[i]];
  }
  const Generation& at = history_[(steps_ - 1 - frames_back) % ring];
  int best = 0;
  for (int i = 1; i < n; ++i) {
    if (weights_[i] > weights_[best]) best = i;
  }
  const Pose& reference = at.poses[index[best]];
  PoseVector mean = PoseVector::Zero();
  for (int i = 0; i < n; ++i) mean += weights_[i] * Difference(at.poses[index[i]], reference);
  FilterEstimate estimate;
  estimate.pose = ApplyStep(reference, mean);
  estimate.quality = at.quality;
  return estimate;
}

}  // namespace takeoff::track
