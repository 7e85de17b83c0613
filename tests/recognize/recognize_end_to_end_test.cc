// The shipped recognizer on synthetic truth that it was never trained on
// (seeds outside bench/recognize_make_trainset.sh's ranges): skills of
// clips with two jumps, a movement that is none of the skills, features
// invariant to heading and body size, online and offline decoding.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <utility>

#include "takeoff/io/analysis_file.h"
#include "takeoff/pipeline/pose_analysis.h"
#include "takeoff/pipeline/recognition.h"
#include "takeoff/recognize/features.h"
#include "takeoff/recognize/model.h"
#include "takeoff/recognize/motion_prior.h"
#include "takeoff/recognize/recognizer.h"
#include "takeoff/synth/clip.h"
#include "tests/testing/temp_dir.h"

namespace takeoff {
namespace {

using recognize::RecognizerModel;

io::AnalysisFile Truth(io::Skill skill, uint32_t seed, synth::View view = synth::View::kSide) {
  testing::TempDir dir;
  synth::ClipOptions options;
  options.skill = skill;
  options.seed = seed;
  options.view = view;
  options.truth_only = true;
  synth::WriteClip(options, dir.File("clip"));
  return io::ReadAnalysisFile(dir.File("clip/truth.json"));
}

// Applies p -> rotation * (p - from) + to to every point of a frame (z kept).
void Move(io::FrameRecord* f, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& from,
          const Eigen::Vector3d& to) {
  for (Eigen::Vector3d& p : *f->keypoints_3d) p = rotation * (p - from) + to;
  *f->com = rotation * (*f->com - from) + to;
  if (f->principal_axis) *f->principal_axis = rotation * *f->principal_axis;
}

double Heading(const io::FrameRecord& f) {
  const Eigen::Vector3d hips = (*f.keypoints_3d)[1] - (*f.keypoints_3d)[5];  // left - right hip
  return std::atan2(hips.y(), hips.x());
}

// `b` performed right after `a`, where `a` ends and facing the way `a` ends facing.
io::AnalysisFile Concatenate(io::AnalysisFile a, const io::AnalysisFile& b) {
  const io::FrameRecord& last = a.frames.back();
  const io::FrameRecord& first = b.frames.front();
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(Heading(last) - Heading(first), Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  Eigen::Vector3d from = (*first.keypoints_3d)[0], to = (*last.keypoints_3d)[0];
  from.z() = to.z() = 0.0;
  const int64_t offset = last.frame + 1;
  for (io::FrameRecord f : b.frames) {
    Move(&f, rotation, from, to);
    f.frame += offset;
    f.time_s = f.frame / a.video.fps;
    a.frames.push_back(f);
  }
  for (io::JumpRecord j : b.jumps) {
    j.start_frame += offset;
    j.takeoff_frame += offset;
    j.landing_frame += offset;
    j.end_frame += offset;
    a.jumps.push_back(j);
  }
  a.video.frames = static_cast<int64_t>(a.frames.size());
  return a;
}

// The analysis of `poses` with the answer removed from the input.
io::AnalysisFile Analyse(io::AnalysisFile poses) {
  poses.jumps.clear();
  for (io::FrameRecord& f : poses.frames) f.phase = io::Phase::kOther;
  return pipeline::AnalyzePoses(poses, {}).analysis;
}

TEST(ShippedModel, ExistsAndRoundTripsThroughItsFile) {
  const RecognizerModel* model = recognize::ShippedModel();
  ASSERT_NE(model, nullptr) << "data/models/recognizer.json was not built in";
  const std::string text = recognize::ModelToJson(*model);
  EXPECT_EQ(recognize::ModelToJson(recognize::ModelFromJson(text, "round trip")), text);
  for (double fps : {25.0, 30.0, 60.0, 120.0}) {
    EXPECT_NO_THROW(recognize::BuildNetwork(*model, fps).Validate()) << fps;
  }
  EXPECT_GE(model->ChainIndex("flic_flac"), 0);
  EXPECT_EQ(model->chains.back().name, "generic");
}

TEST(RecognizeSkills, ClipWithTwoDifferentJumpsGivesTwoEntriesWithTheirSkills) {
  const io::AnalysisFile truth =
      Concatenate(Truth(io::Skill::kStraightJump, 771), Truth(io::Skill::kBackTuckSalto, 772));
  const io::AnalysisFile out = Analyse(truth);
  ASSERT_EQ(out.jumps.size(), 2u);
  EXPECT_EQ(out.jumps[0].skill, io::Skill::kStraightJump);
  EXPECT_EQ(out.jumps[1].skill, io::Skill::kBackTuckSalto);
  for (const io::JumpRecord& j : out.jumps) {
    EXPECT_GT(j.skill_confidence, 0.5);
    EXPECT_LE(j.skill_confidence, 1.0);
  }
}

TEST(RecognizeSkills, PhasesAgreeWithBiomechsTakeoffAndLanding) {
  const io::AnalysisFile out =
      Analyse(Concatenate(Truth(io::Skill::kTuckJump, 773), Truth(io::Skill::kSplitLeap, 774)));
  ASSERT_EQ(out.jumps.size(), 2u);
  EXPECT_EQ(out.jumps[0].skill, io::Skill::kTuckJump);
  EXPECT_EQ(out.jumps[1].skill, io::Skill::kSplitLeap);
  for (const io::JumpRecord& j : out.jumps) {
    for (const io::FrameRecord& f : out.frames) {
      const bool in_flight = f.frame > j.takeoff_frame && f.frame < j.landing_frame;
      if (in_flight) {
        ASSERT_EQ(f.phase, io::Phase::kFlight) << f.frame;
      }
      if (f.frame == j.takeoff_frame) {
        ASSERT_EQ(f.phase, io::Phase::kTakeoff);
      }
      if (f.frame == j.landing_frame) {
        ASSERT_EQ(f.phase, io::Phase::kLanding);
      }
    }
    EXPECT_LT(j.start_frame, j.takeoff_frame);
    EXPECT_GT(j.end_frame, j.landing_frame);
  }
}

// A side somersault (a full turn about the forward axis in the air), which
// is none of the vocabulary's skills: the flight of a straight jump turned
// about the centre of mass.
TEST(RecognizeSkills, SideSomersaultIsUnknownNotAForcedGuess) {
  io::AnalysisFile truth = Truth(io::Skill::kStraightJump, 775);
  ASSERT_EQ(truth.jumps.size(), 1u);
  const io::JumpRecord jump = truth.jumps[0];
  const double span = static_cast<double>(jump.landing_frame - jump.takeoff_frame);
  for (io::FrameRecord& f : truth.frames) {
    if (f.frame <= jump.takeoff_frame || f.frame >= jump.landing_frame) continue;
    const Eigen::Vector3d hips = (*f.keypoints_3d)[1] - (*f.keypoints_3d)[5];
    const Eigen::Vector3d forward = Eigen::Vector3d::UnitZ().cross(hips).normalized();
    const double angle = 2.0 * M_PI * (f.frame - jump.takeoff_frame) / span;
    Move(&f, Eigen::AngleAxisd(angle, forward).toRotationMatrix(), *f.com, *f.com);
  }
  const io::AnalysisFile out = Analyse(truth);
  ASSERT_EQ(out.jumps.size(), 1u);
  EXPECT_EQ(out.jumps[0].skill, io::Skill::kUnknown);

  // Without the test the same jump is forced into some skill.
  io::AnalysisFile poses = truth;
  poses.jumps.clear();
  pipeline::PoseAnalysisOptions forced;
  forced.recognizer.unknown_test = false;
  const io::AnalysisFile guessed = pipeline::AnalyzePoses(poses, forced).analysis;
  ASSERT_EQ(guessed.jumps.size(), 1u);
  EXPECT_NE(guessed.jumps[0].skill, io::Skill::kUnknown);
}

TEST(Features, InvariantToHeadingPositionAndBodySize) {
  const io::AnalysisFile truth = Truth(io::Skill::kTwistingSalto, 776);
  const BodySeries series = pipeline::BodySeriesFromAnalysisFile(truth, truth.video.fps);
  BodySeries moved = series;
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(2.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double scale = 1.25;  // a taller athlete doing the same thing
  for (BodySample& s : moved.samples) {
    auto map = [&](const Eigen::Vector3d& p) {
      return Eigen::Vector3d(scale * (turn * p + Eigen::Vector3d(3.0, -1.0, 0.0)));
    };
    for (Eigen::Vector3d& p : s.keypoints_in_world) p = map(p);
    s.com_in_world = map(s.com_in_world);
    s.principal_axis = turn * s.principal_axis;
  }
  const recognize::FeatureSeries a = recognize::ComputeFeatures(series);
  const recognize::FeatureSeries b = recognize::ComputeFeatures(moved);
  ASSERT_EQ(a.values.cols(), b.values.cols());
  for (int f = 0; f < recognize::kNumFeatures; ++f) {
    const double tol = f == static_cast<int>(recognize::Feature::kComVerticalAccel) ? 1e-6 : 1e-7;
    ASSERT_LT((a.values.row(f) - b.values.row(f)).cwiseAbs().maxCoeff(),
              tol * (1.0 + a.values.row(f).cwiseAbs().maxCoeff()))
        << recognize::kFeatureNames[f];
  }
}

// A tracker that swaps the athlete's left and right now and then (one frame
// here, a run of frames there) must not make the trunk seem to twist: the
// rotation rates, and every other feature, are those of the unswapped poses.
TEST(Features, LeftRightSwapsOfATrackerDoNotReadAsRotation) {
  const io::AnalysisFile truth = Truth(io::Skill::kBackTuckSalto, 781);
  const BodySeries series = pipeline::BodySeriesFromAnalysisFile(truth, truth.video.fps);
  BodySeries swapped = series;
  const auto swap = [](BodySample* s) {
    for (auto [l, r] : {std::pair{Keypoint::kLeftHip, Keypoint::kRightHip},
                        {Keypoint::kLeftKnee, Keypoint::kRightKnee},
                        {Keypoint::kLeftAnkle, Keypoint::kRightAnkle},
                        {Keypoint::kLeftToe, Keypoint::kRightToe},
                        {Keypoint::kLeftShoulder, Keypoint::kRightShoulder},
                        {Keypoint::kLeftElbow, Keypoint::kRightElbow},
                        {Keypoint::kLeftWrist, Keypoint::kRightWrist}}) {
      std::swap(s->keypoints_in_world[static_cast<int>(l)],
                s->keypoints_in_world[static_cast<int>(r)]);
    }
  };
  const int n = swapped.size();
  ASSERT_GT(n, 60);
  swap(&swapped.samples[20]);
  for (int f = 40; f < 50; ++f) swap(&swapped.samples[f]);  // inside or around the flight
  const recognize::FeatureSeries a = recognize::ComputeFeatures(series);
  const recognize::FeatureSeries b = recognize::ComputeFeatures(swapped);
  for (int f = 0; f < recognize::kNumFeatures; ++f) {
    ASSERT_LT((a.values.row(f) - b.values.row(f)).cwiseAbs().maxCoeff(),
              1e-6 * (1.0 + a.values.row(f).cwiseAbs().maxCoeff()))
        << recognize::kFeatureNames[f];
  }
  // And the same when every frame is swapped (the feet decide which way is forward).
  BodySeries mirrored = series;
  for (int f = 0; f < n; ++f) swap(&mirrored.samples[f]);
  const recognize::FeatureSeries c = recognize::ComputeFeatures(mirrored);
  for (int f = 0; f < recognize::kNumFeatures; ++f) {
    ASSERT_LT((a.values.row(f) - c.values.row(f)).cwiseAbs().maxCoeff(),
              1e-6 * (1.0 + a.values.row(f).cwiseAbs().maxCoeff()))
        << recognize::kFeatureNames[f];
  }
}

TEST(RecognizeOffline, FindsTheJumpsOfALongSequenceWithoutBiomech) {
  const io::AnalysisFile truth =
      Concatenate(Truth(io::Skill::kPikeJump, 777), Truth(io::Skill::kStandingLongJump, 778));
  const BodySeries series = pipeline::BodySeriesFromAnalysisFile(truth, truth.video.fps);
  const recognize::FeatureSeries features = recognize::ComputeFeatures(series);
  const recognize::Recognition r =
      recognize::RecognizeOffline(*recognize::ShippedModel(), features);
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.jumps.size(), 2u);
  EXPECT_EQ(r.jumps[0].skill, "pike_jump");
  EXPECT_EQ(r.jumps[1].skill, "standing_long_jump");
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_NEAR(r.jumps[k].takeoff_frame, truth.jumps[k].takeoff_frame, 2);
    EXPECT_NEAR(r.jumps[k].landing_frame, truth.jumps[k].landing_frame, 2);
  }
}

TEST(RecognizeWithFlights, FlightTooShortForEveryChainIsAnUnknownFlight) {
  const io::AnalysisFile truth = Truth(io::Skill::kStraightJump, 780);
  const recognize::FeatureSeries features =
      recognize::ComputeFeatures(pipeline::BodySeriesFromAnalysisFile(truth, truth.video.fps));
  // Two frames "in the air" while standing: no flight chain is that short.
  const recognize::Recognition r =
      recognize::RecognizeWithFlights(*recognize::ShippedModel(), features, {{3, 6}});
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.jumps.size(), 1u);
  EXPECT_EQ(r.jumps[0].skill, "unknown");
  EXPECT_EQ(r.jumps[0].confidence, 0.0);
  EXPECT_EQ(r.phases[4], Phase::kFlight);
  EXPECT_EQ(r.phases[5], Phase::kFlight);
  EXPECT_NE(r.phases[3], Phase::kFlight);
  EXPECT_NE(r.phases[6], Phase::kFlight);
}

// Noise can lift a tracked athlete's feet for a frame or two right before a
// jump: flights so close together that no landing, crouch and take-off fit
// between them. The real jump must still get its skill and the phases come
// out (they used to fail as a whole, every jump of the clip `unknown`).
TEST(RecognizeWithFlights, FlightsTooCloseForThePhaseChainsStillGetTheirSkills) {
  const io::AnalysisFile truth = Truth(io::Skill::kPikeJump, 782);
  const recognize::FeatureSeries features =
      recognize::ComputeFeatures(pipeline::BodySeriesFromAnalysisFile(truth, truth.video.fps));
  ASSERT_EQ(truth.jumps.size(), 1u);
  const int takeoff = static_cast<int>(truth.jumps[0].takeoff_frame);
  const int landing = static_cast<int>(truth.jumps[0].landing_frame);
  ASSERT_GT(takeoff, 8);
  // A phantom flight ending one frame before the real take-off.
  const recognize::Recognition r = recognize::RecognizeWithFlights(
      *recognize::ShippedModel(), features, {{takeoff - 8, takeoff - 1}, {takeoff, landing}});
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.jumps.size(), 2u);
  EXPECT_EQ(r.jumps[1].skill, "pike_jump");
  for (int t = takeoff + 1; t < landing; ++t) EXPECT_EQ(r.phases[t], Phase::kFlight) << t;
  EXPECT_NE(r.phases[takeoff], Phase::kFlight);
  EXPECT_NE(r.phases[landing], Phase::kFlight);
}

// A tracker that finds the athlete only during the run-up: the jump starts
// at the first frame with a pose, not at frame 0 (lost frames have no
// features, so the decoder carries the run-up through them).
TEST(RecognizeWithFlights, JumpStartsAtTheFirstFrameWithAPose) {
  const io::AnalysisFile truth = Truth(io::Skill::kSplitLeap, 783);
  recognize::FeatureSeries features =
      recognize::ComputeFeatures(pipeline::BodySeriesFromAnalysisFile(truth, truth.video.fps));
  ASSERT_EQ(truth.jumps.size(), 1u);
  const recognize::Flight flight{static_cast<int>(truth.jumps[0].takeoff_frame),
                                 static_cast<int>(truth.jumps[0].landing_frame)};
  const int found = static_cast<int>(truth.jumps[0].start_frame) + 10;  // mid run-up
  ASSERT_LT(found + 10, flight.takeoff_frame);
  for (int t = 0; t < found; ++t) {
    features.valid[t] = false;
    features.values.col(t).setZero();
  }
  const recognize::Recognition r =
      recognize::RecognizeWithFlights(*recognize::ShippedModel(), features, {flight});
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.jumps.size(), 1u);
  EXPECT_EQ(r.jumps[0].skill, "split_leap");
  EXPECT_GE(r.jumps[0].start_frame, found);
  EXPECT_LE(r.jumps[0].start_frame, found + 2);
}

// A run-up's crouch lasts 0.12 s and a tracker's noise can make it look like
// standing: the run-up still belongs to the jump. The crouch's and push's
// frames are given the features of the first (standing) frame.
TEST(RecognizeWithFlights, RunUpWhoseCrouchReadsAsStandingStillStartsTheJump) {
  const io::AnalysisFile truth = Truth(io::Skill::kSplitLeap, 784);
  recognize::FeatureSeries features =
      recognize::ComputeFeatures(pipeline::BodySeriesFromAnalysisFile(truth, truth.video.fps));
  ASSERT_EQ(truth.jumps.size(), 1u);
  const io::JumpRecord& jump = truth.jumps[0];
  int crouch = -1;
  for (const io::FrameRecord& f : truth.frames) {
    if (f.phase == io::Phase::kCrouch && crouch < 0) crouch = static_cast<int>(f.frame);
  }
  ASSERT_GT(crouch, jump.start_frame + 10);  // a run-up
  for (int t = crouch; t < jump.takeoff_frame - 1; ++t) {
    features.values.col(t) = features.values.col(0);
  }
  const recognize::Recognition r = recognize::RecognizeWithFlights(
      *recognize::ShippedModel(), features,
      {{static_cast<int>(jump.takeoff_frame), static_cast<int>(jump.landing_frame)}});
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.jumps.size(), 1u);
  EXPECT_LE(std::abs(r.jumps[0].start_frame - static_cast<int>(jump.start_frame)), 3)
      << "truth " << jump.start_frame << " crouch " << crouch;
}

// The model's learned boundary corrections move each jump's start and end by
// that many seconds, the gained frames taking the jump's phases, and never
// past its own take-off and landing.
TEST(RecognizeWithFlights, BoundaryShiftsMoveTheStartAndEndWithinTheJump) {
  const io::AnalysisFile truth = Truth(io::Skill::kTuckJump, 785);
  const recognize::FeatureSeries features =
      recognize::ComputeFeatures(pipeline::BodySeriesFromAnalysisFile(truth, truth.video.fps));
  ASSERT_EQ(truth.jumps.size(), 1u);
  const recognize::Flight flight{static_cast<int>(truth.jumps[0].takeoff_frame),
                                 static_cast<int>(truth.jumps[0].landing_frame)};
  RecognizerModel model = *recognize::ShippedModel();
  model.start_shift_s = model.end_shift_s = 0.0;
  const recognize::Recognition plain = recognize::RecognizeWithFlights(model, features, {flight});
  ASSERT_TRUE(plain.success) << plain.message;
  const recognize::RecognizedJump& p = plain.jumps.at(0);
  model.start_shift_s = -4.0 / features.fps;
  model.end_shift_s = 3.0 / features.fps;
  const recognize::Recognition shifted = recognize::RecognizeWithFlights(model, features, {flight});
  ASSERT_TRUE(shifted.success) << shifted.message;
  const recognize::RecognizedJump& s = shifted.jumps.at(0);
  EXPECT_EQ(s.start_frame, p.start_frame - 4);
  EXPECT_EQ(s.end_frame, p.end_frame + 3);
  EXPECT_EQ(s.skill, p.skill);
  for (int t = s.start_frame; t < p.start_frame; ++t) {
    EXPECT_EQ(shifted.phases[t], plain.phases[p.start_frame]) << t;
  }
  for (int t = p.end_frame + 1; t <= s.end_frame; ++t) EXPECT_EQ(shifted.phases[t], Phase::kLanding);
  model.start_shift_s = 1.0;  // later than the take-off: held at it
  model.end_shift_s = -1.0;   // earlier than the landing: held at it
  const recognize::Recognition held = recognize::RecognizeWithFlights(model, features, {flight});
  ASSERT_TRUE(held.success) << held.message;
  EXPECT_EQ(held.jumps.at(0).start_frame, flight.takeoff_frame);
  EXPECT_EQ(held.jumps.at(0).end_frame, flight.landing_frame);
  EXPECT_EQ(held.phases[p.start_frame], Phase::kStand);
}

// A tracker gets one feature badly wrong for a whole flight (hip abduction
// read in depth): with the model's robust emissions that feature costs every
// class the same bounded amount, and the other features still give the
// skill; with plain densities that one feature decides. (The unknown test,
// which reads the plain densities, is off here: it may well call such a
// flight unlike every training jump.)
TEST(RecognizeWithFlights, OneFeatureFarOffForTheWholeFlightKeepsTheSkill) {
  const RecognizerModel& model = *recognize::ShippedModel();
  ASSERT_GT(model.emission_max_z, 0.0);
  const io::AnalysisFile truth = Truth(io::Skill::kPikeJump, 784);
  recognize::FeatureSeries features =
      recognize::ComputeFeatures(pipeline::BodySeriesFromAnalysisFile(truth, truth.video.fps));
  ASSERT_EQ(truth.jumps.size(), 1u);
  const int takeoff = static_cast<int>(truth.jumps[0].takeoff_frame);
  const int landing = static_cast<int>(truth.jumps[0].landing_frame);
  const int abduction = static_cast<int>(recognize::Feature::kHipAbduction);
  for (int t = takeoff + 1; t < landing; ++t) {
    features.values(abduction, t) =
        model.feature_mean(abduction) + 30.0 * model.feature_scale(abduction);
  }
  recognize::RecognizerOptions options;
  options.unknown_test = false;
  const recognize::Recognition r =
      recognize::RecognizeWithFlights(model, features, {{takeoff, landing}}, options);
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.jumps.size(), 1u);
  EXPECT_EQ(r.jumps[0].skill, "pike_jump");
  RecognizerModel plain = model;
  plain.emission_max_z = 0.0;
  const recognize::Recognition p =
      recognize::RecognizeWithFlights(plain, features, {{takeoff, landing}}, options);
  ASSERT_EQ(p.jumps.size(), 1u);
  EXPECT_NE(p.jumps[0].skill, "pike_jump");  // read as a straddle when this was written
}

// Training pairs: a tracker's poses with the truth's labels, each truth jump
// on the flight biomech finds in those poses, a flight matching no truth jump
// left out or labelled unknown.
TEST(LabelledSequenceFromTrackedFile, TakesBiomechsFlightAndTheTruthsSkill) {
  const io::AnalysisFile truth = Truth(io::Skill::kTuckJump, 783);
  io::AnalysisFile tracked = truth;
  tracked.jumps.clear();
  for (io::FrameRecord& f : tracked.frames) f.phase = io::Phase::kOther;
  // Lift the whole body 20 cm for frames 3-6: a phantom flight far from the jump.
  ASSERT_GT(truth.jumps[0].takeoff_frame, 20);
  for (io::FrameRecord& f : tracked.frames) {
    if (f.frame < 3 || f.frame > 6) continue;
    for (Eigen::Vector3d& p : *f.keypoints_3d) p.z() += 0.2;
    f.com->z() += 0.2;
  }
  const recognize::LabelledSequence plain =
      pipeline::LabelledSequenceFromTrackedFile(tracked, truth, "tuck");
  ASSERT_EQ(plain.jumps.size(), 1u);
  EXPECT_EQ(plain.jumps[0].skill, "tuck_jump");
  EXPECT_NEAR(plain.jumps[0].takeoff_frame, truth.jumps[0].takeoff_frame, 1);
  EXPECT_NEAR(plain.jumps[0].landing_frame, truth.jumps[0].landing_frame, 1);
  ASSERT_EQ(plain.phases.size(), truth.frames.size());
  EXPECT_EQ(plain.phases[truth.jumps[0].takeoff_frame + 2], Phase::kFlight);
  const recognize::LabelledSequence with_phantom =
      pipeline::LabelledSequenceFromTrackedFile(tracked, truth, "tuck", true);
  ASSERT_EQ(with_phantom.jumps.size(), 2u);
  EXPECT_EQ(with_phantom.jumps[0].skill, "unknown");
  EXPECT_LT(with_phantom.jumps[0].landing_frame, 10);
  EXPECT_EQ(with_phantom.jumps[1].skill, "tuck_jump");
}

TEST(OnlineRecognizer, AgreesWithOfflineDecodingAfterItsLag) {
  const io::AnalysisFile truth = Truth(io::Skill::kStraddleJump, 779);
  const BodySeries series = pipeline::BodySeriesFromAnalysisFile(truth, truth.video.fps);
  const recognize::FeatureSeries features = recognize::ComputeFeatures(series);
  const RecognizerModel& model = *recognize::ShippedModel();
  const recognize::ViterbiResult offline =
      recognize::Viterbi(recognize::BuildNetwork(model, features.fps),
                         recognize::EmissionLogLikelihoods(model, features));
  recognize::OnlineRecognizer online(model, features.fps, 10);
  std::vector<recognize::OnlineRecognizer::Decision> decisions;
  for (int t = 0; t < features.size(); ++t) {
    if (auto d = online.Update(features.values.col(t), features.valid[t])) decisions.push_back(*d);
  }
  for (const auto& d : online.Finish()) decisions.push_back(d);
  ASSERT_EQ(static_cast<int>(decisions.size()), features.size());
  int differ = 0, straddle = 0;
  for (int t = 0; t < features.size(); ++t) {
    ASSERT_EQ(decisions[t].frame, t);
    differ += decisions[t].state != offline.states[t];
    if (decisions[t].phase == Phase::kFlight && decisions[t].chain >= 0 &&
        model.chains[decisions[t].chain].name == "straddle_jump") {
      ++straddle;
    }
  }
  EXPECT_LE(differ, features.size() / 20);
  EXPECT_GT(straddle, 5);
}

TEST(MotionPrior, KneesMoveInATuckFlightAndNothingMovesStanding) {
  const RecognizerModel& model = *recognize::ShippedModel();
  const recognize::MotionPrior tuck = recognize::MotionPriorFor(model, Phase::kFlight, "tuck_jump");
  ASSERT_TRUE(tuck.found);
  EXPECT_TRUE(tuck.skill_specific);
  ASSERT_EQ(tuck.dof[0], "l_knee_flexion");
  EXPECT_TRUE(tuck.moving[0]);
  const recognize::MotionPrior stand = recognize::MotionPriorFor(model, Phase::kStand, "");
  ASSERT_TRUE(stand.found);
  EXPECT_FALSE(stand.moving[0]);
}

}  // namespace
}  // namespace takeoff
