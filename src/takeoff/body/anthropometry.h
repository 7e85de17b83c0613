#pragma once

// Anthropometry: segment dimensions, masses and inertia fractions scaled from
// the athlete's stature, mass and sex using de Leva (1996), whose table
// (data/de_leva_1996_segments.csv) is embedded in the library at build time;
// nothing is read from disk at run time.
//
// Mapping of de Leva's segments onto ours (docs/body_model.md):
//   head (VERT-MIDG, its mass includes the neck) -> kHead; kNeck and both
//   clavicles are massless linkages (their tissue is in de Leva's head and
//   trunk); upper_trunk + mid_trunk -> kUpperTrunk; lower_trunk -> kLowerTrunk;
//   upper_arm, forearm, hand_fingertip, thigh, shank_ankle, foot -> the limbs.
// The fractions of that set sum to 1.0000 (male) and 0.9999 (female); they are
// normalised to sum to exactly 1, so segment masses sum to the athlete's mass.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "takeoff/body/skeleton.h"

namespace takeoff {

// Sex of the athlete (selects de Leva's tables).
enum class Sex : int { kFemale = 0, kMale = 1 };

// The athlete: formats.md's --athlete-height, --athlete-mass, --sex.
struct Athlete {
  double stature = 1.65;  // metres, sole to vertex
  double mass = 60.0;     // kilograms
  Sex sex = Sex::kFemale;
  // Throws InvalidOptions naming the field unless 0.5 <= stature <= 2.5 and
  // 10 <= mass <= 250.
  void Check() const;
  // Project defaults ("50th percentile" adults, close to de Leva's reference
  // subjects): female 1.65 m / 60 kg, male 1.75 m / 75 kg.
  static Athlete Default(Sex sex);
};

// One row of de Leva (1996) Table 4 (as in the CSV).
struct DeLevaRow {
  std::string segment;   // e.g. "thigh", "shank_ankle"
  Sex sex = Sex::kFemale;
  std::string proximal;  // landmark, e.g. "HJC"
  std::string distal;    // landmark, e.g. "KJC"
  double length_m = 0;   // reference subject's mean length
  double mass_fraction = 0;
  double com_fraction = 0;     // from the proximal landmark, fraction of length
  double rg_frontal = 0;       // radius of gyration / length, axis normal to the frontal plane
  double rg_longitudinal = 0;  // about the longitudinal axis
  double rg_sagittal = 0;      // axis normal to the sagittal plane
};

// The CSV text as embedded at build time.
std::string_view EmbeddedDeLevaCsv();
// The embedded table, parsed once (thread-safe).
const std::vector<DeLevaRow>& DeLevaTable();
// The row for (segment, sex); throws LogicError when missing.
const DeLevaRow& DeLevaLookup(std::string_view segment, Sex sex);
// Stature of de Leva's reference subject: male 1.741 m, female 1.735 m.
double DeLevaReferenceStature(Sex sex);

// Skeleton dimensions of the athlete: de Leva's reference lengths scaled by
// stature / reference stature, completed with the values in
// docs/body_model.md; ankle_height + shank + thigh + lower trunk + upper
// trunk + neck + head equals the stature exactly.
BodyDimensions DefaultDimensions(const Athlete& athlete);

// Gaussian prior on the dimensions (left-right symmetry is built in: one
// value per pair), for a tracker refining the proportions.
struct DimensionPrior {
  BodyDimensions mean;    // metres
  BodyDimensions spread;  // standard deviation, metres
};
// mean = DefaultDimensions(athlete); spread = 4% of each dimension, 2% for
// the head, 1% of stature for the shoulder drop (docs/body_model.md).
DimensionPrior DefaultDimensionPrior(const Athlete& athlete);

// Inertial parameters of one segment as fractions (sex-specific, our
// segment set, normalised masses). Massless segments have all zeros.
struct SegmentInertiaFractions {
  double mass_fraction = 0;  // of body mass; the 18 sum to exactly 1
  double com_fraction = 0;   // along the spine from spine_start, fraction of spine length
  // Radii of gyration / spine length about the segment frame's x (sagittal
  // normal), y (frontal normal) and z (longitudinal) axes through the COM.
  Eigen::Vector3d rg = Eigen::Vector3d::Zero();
};
// Fractions for every segment, in Segment order.
std::array<SegmentInertiaFractions, kNumSegments> SegmentInertiaTable(Sex sex);

// Cross-section of a segment for the clone-body surface: half width (along
// SegmentGeometry::width_axis) and half depth (along depth_axis) at the
// proximal and distal ends of the spine, metres, and the superellipse exponent.
struct SegmentShape {
  double half_width_proximal = 0;
  double half_width_distal = 0;
  double half_depth_proximal = 0;
  double half_depth_distal = 0;
  double exponent = 2.0;  // 2 = ellipse, larger = boxier
  bool dome = false;      // radius follows a dome along the spine (head)
};
// Shapes scaled from skeleton.Stature() (fractions in docs/body_model.md);
// the feet are as thick as the ankle height, so their soles touch the floor.
std::array<SegmentShape, kNumSegments> DefaultSegmentShapes(const Skeleton& skeleton);

}  // namespace takeoff
