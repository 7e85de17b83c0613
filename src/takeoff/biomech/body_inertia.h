#pragma once

// The body's mass distribution from its 17 keypoints, for the rotation
// analysis (the paper's third goal): whole-body inertia tensor about the
// COM, angular momentum about the COM between two frames, and the inertia
// of the standard flight shapes (tuck, pike, layout) built from the
// athlete's own segment lengths.
//
// Segments (de Leva 1996 via body/anthropometry.h's SegmentInertiaTable,
// our segment set): head (neck → head keypoint, its COM at the head
// centre), upper and lower trunk (pelvis → neck keypoint, split at the
// lumbar joint in the default skeleton's proportion), upper arms, forearms,
// hands (carried on from the wrist along the forearm, the default
// hand/forearm length ratio), thighs, shanks, feet (ankle → toe). Each
// segment is a rigid body whose COM lies on its keypoint line at de Leva's
// fraction and whose inertia is de Leva's radii of gyration times its
// measured length: the trunk segments' full tensor in the trunk frame
// (body_sample.h), the limbs' axially symmetric about their line (mean of
// the two transverse radii). A limb's spin about its own line is not seen
// by two keypoints and is left out (its moment is a few per cent of the
// transverse one). The model's own COM is used throughout (it differs from
// the sample's com_in_world by the model's approximations).

#include <Eigen/Core>
#include <array>
#include <optional>

#include "takeoff/body/anthropometry.h"
#include "takeoff/motion/body_sample.h"

namespace takeoff {

// Options of the keypoint mass model.
struct BodyInertiaOptions {
  double mass_kg = 60.0;   // athlete mass; > 0 (angular momenta scale with it, rates do not)
  Sex sex = Sex::kFemale;  // selects de Leva's table
  void Check() const;      // throws InvalidOptions naming the field
};

// Number of massive segments of the keypoint model.
inline constexpr int kNumInertiaSegments = 15;

// The mass distribution of one frame.
struct BodyInertia {
  bool valid = false;                                            // the keypoints were usable
  Eigen::Vector3d com_in_world = Eigen::Vector3d::Zero();        // the model's COM
  Eigen::Matrix3d inertia_about_com = Eigen::Matrix3d::Zero();   // kg m², world axes
  std::array<Eigen::Vector3d, kNumInertiaSegments> segment_com{};  // world
  std::array<Eigen::Matrix3d, kNumInertiaSegments> segment_inertia{};  // about each COM, world axes
  std::array<Eigen::Matrix3d, kNumInertiaSegments> segment_frame{};    // world_from_segment (z = its line)
  // Moment of inertia about the unit axis `axis` through the COM.
  double MomentAbout(const Eigen::Vector3d& axis) const { return axis.dot(inertia_about_com * axis); }
};

// Keypoint mass model of an athlete. Immutable, no heap; Inertia() and
// AngularMomentum() allocate nothing.
class KeypointMassModel {
 public:
  explicit KeypointMassModel(const BodyInertiaOptions& options);

  // The mass distribution of `sample` (invalid when the sample is, or when
  // its trunk frame cannot be found).
  BodyInertia Inertia(const BodySample& sample) const;

  // Angular momentum about the COM, kg m²/s, world frame, over the interval
  // between two valid frames a and b (b later), at its midpoint. The
  // whole-body rotation between them (mass-weighted Kabsch fit of the
  // segment COMs about the model COM) gives I·ω exactly for a rigid turn of
  // any size; the shape change that remains, seen in the frame turned half
  // way, adds Σ m p × v and each segment's own turn Σ I_i ω_i. nullopt when
  // either frame is unusable or b is not later than a.
  std::optional<Eigen::Vector3d> AngularMomentum(const BodySample& a, const BodySample& b) const;

  // Total mass, kg.
  double mass_kg() const { return mass_kg_; }

 private:
  struct Segment {
    Keypoint proximal, distal;  // its keypoint line
    double mass = 0.0;          // kg
    double com_fraction = 0.0;  // COM from proximal, fraction of the keypoint distance
    Eigen::Vector3d rg = Eigen::Vector3d::Zero();  // radii / length: x lateral, y forward, z along
    bool trunk = false;         // oriented by the trunk frame, full tensor
    bool extended = false;      // the hand: the line continues beyond `distal` by extension
    double extension = 0.0;     // hand length / forearm length
    double length_scale = 1.0;  // segment length / keypoint distance
  };
  std::array<Segment, kNumInertiaSegments> segments_;
  double mass_kg_ = 0.0;
};

// The standard flight shapes.
enum class FlightShape { kTuck, kPike, kLayout };
inline constexpr int kNumFlightShapes = 3;
// "tuck", "pike", "layout".
const char* FlightShapeName(FlightShape shape);

// Keypoint distances of one athlete, metres (left and right averaged).
struct SegmentLengths {
  double trunk = 0.0;      // pelvis → neck
  double head = 0.0;       // neck → head
  double hip_width = 0.0;  // hip → hip
  double shoulder_width = 0.0;
  double thigh = 0.0, shank = 0.0, foot = 0.0;  // hip → knee → ankle → toe
  double upper_arm = 0.0, forearm = 0.0;        // shoulder → elbow → wrist
};
// The lengths in one sample.
SegmentLengths SegmentLengthsOf(const BodySample& sample);
// Per-length medians over the valid samples of `series` in [first, last]
// (robust to a few bad frames); nullopt when none is valid.
std::optional<SegmentLengths> MedianSegmentLengths(const BodySeries& series, int first, int last);

// Keypoints of `shape` for an athlete of `lengths`, trunk frame at the
// origin and aligned with the world (x forward, y left, z up the trunk),
// feet pointed. Angles (docs/biomechanics.md): tuck = hips flexed 130°,
// knees 140°, hands on the shins; pike = hips flexed 135°, knees straight,
// hands at the knees; layout = straight body, arms along it.
BodySample FlightShapePose(FlightShape shape, const SegmentLengths& lengths);

}  // namespace takeoff
