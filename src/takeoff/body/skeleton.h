#pragma once

// The articulated skeleton of the clone-body-model: 18 rigid segments, 32
// joint-angle degrees of freedom (DOF) plus a 6-DOF root, and the Pose that
// sets them. docs/body_model.md holds the same tables as kDofTable and
// kSegmentTable below; change both together.
//
// Frames. Every segment frame has its origin at the segment's proximal joint
// centre (the root, kLowerTrunk, at the pelvis = midpoint of the two hip joint
// centres). In the zero pose every segment frame is parallel to the pelvis
// frame: x to the athlete's right, y anterior (forward), z superior (up).
// With a zero root rotation the pelvis frame equals the world frame, so the
// athlete faces world +y, away from the camera.
//
// Joint angles. The zero pose is the anatomical standing pose: upright, arms
// hanging at the sides, palms facing the thighs, feet flat. A joint with DOFs
// q1..qn (in kDofTable order) rotates its child by
//   parent_from_child.rotation = R(a1, q1) * R(a2, q2) * ... * R(an, qn)
// (intrinsic sequence), where a_i is the DOF's signed axis in the parent
// frame. Signs are mirrored left/right so that a positive angle is the same
// anatomical motion on both sides (flexion, abduction, internal rotation, ...).

#include <array>
#include <cstdint>
#include <random>
#include <string_view>

#include <Eigen/Core>

namespace takeoff {

// Body segments, parents before children (forward kinematics is one pass).
enum class Segment : int {
  kLowerTrunk = 0,  // root: pelvis and abdomen, pelvis up to the lumbar joint
  kUpperTrunk,      // thorax: lumbar joint up to the base of the neck
  kNeck,
  kHead,
  kLeftClavicle,  // shoulder girdle: sternoclavicular joint to shoulder joint
  kLeftUpperArm,
  kLeftForearm,
  kLeftHand,
  kRightClavicle,
  kRightUpperArm,
  kRightForearm,
  kRightHand,
  kLeftThigh,
  kLeftShank,
  kLeftFoot,
  kRightThigh,
  kRightShank,
  kRightFoot,
};
inline constexpr int kNumSegments = 18;

// Joint-angle DOFs, grouped by the segment they move, in Segment order.
enum class Dof : int {
  kLumbarFlexion = 0,
  kLumbarLateralFlexion,
  kLumbarRotation,
  kNeckFlexion,
  kNeckLateralFlexion,
  kNeckRotation,
  kHeadFlexion,
  kHeadLateralFlexion,
  kLeftClavicleElevation,
  kLeftClavicleProtraction,
  kLeftShoulderFlexion,
  kLeftShoulderAbduction,
  kLeftShoulderRotation,
  kLeftElbowFlexion,
  kLeftWristFlexion,
  kRightClavicleElevation,
  kRightClavicleProtraction,
  kRightShoulderFlexion,
  kRightShoulderAbduction,
  kRightShoulderRotation,
  kRightElbowFlexion,
  kRightWristFlexion,
  kLeftHipFlexion,
  kLeftHipAbduction,
  kLeftHipRotation,
  kLeftKneeFlexion,
  kLeftAnkleDorsiflexion,
  kRightHipFlexion,
  kRightHipAbduction,
  kRightHipRotation,
  kRightKneeFlexion,
  kRightAnkleDorsiflexion,
};
inline constexpr int kNumJointDofs = 32;
// Root DOFs: pelvis position (3) and rotation vector (3).
inline constexpr int kNumRootDofs = 6;
// All pose DOFs: [root position, root rotation vector, joint angles].
inline constexpr int kNumPoseDofs = kNumRootDofs + kNumJointDofs;

// Joint angles, radians, indexed by Dof.
using JointVector = Eigen::Matrix<double, kNumJointDofs, 1>;
// A whole pose as one vector, in the order of kNumPoseDofs.
using PoseVector = Eigen::Matrix<double, kNumPoseDofs, 1>;

// A signed coordinate axis of a parent segment frame.
enum class SignedAxis : int8_t { kPlusX, kMinusX, kPlusY, kMinusY, kPlusZ, kMinusZ };

// Degrees to radians, usable in constant expressions.
constexpr double DegToRad(double degrees) { return degrees * 3.14159265358979323846 / 180.0; }
// Radians to degrees.
constexpr double RadToDeg(double radians) { return radians * 180.0 / 3.14159265358979323846; }

// One joint-angle DOF: hard anatomical limits and the Gaussian stabiliser
// (equilibrium, spread) of the paper. Angles in radians.
struct DofInfo {
  std::string_view name;  // snake_case, e.g. "l_knee_flexion"
  Segment segment;        // the child segment this DOF rotates
  SignedAxis axis;        // rotation axis in the parent frame (zero pose)
  double min;             // hard lower limit
  double max;             // hard upper limit
  double equilibrium;     // mean of the stabilising Gaussian
  double spread;          // standard deviation of the stabilising Gaussian
};

// THE joint table (docs/body_model.md mirrors it).
inline constexpr std::array<DofInfo, kNumJointDofs> kDofTable = {{
    // name                    segment                  axis                 min          max          equilibrium  spread
    {"lumbar_flexion", Segment::kUpperTrunk, SignedAxis::kMinusX, DegToRad(-30), DegToRad(90), DegToRad(0), DegToRad(15)},
    {"lumbar_lateral_flexion", Segment::kUpperTrunk, SignedAxis::kPlusY, DegToRad(-35), DegToRad(35), DegToRad(0), DegToRad(10)},
    {"lumbar_rotation", Segment::kUpperTrunk, SignedAxis::kPlusZ, DegToRad(-45), DegToRad(45), DegToRad(0), DegToRad(10)},
    {"neck_flexion", Segment::kNeck, SignedAxis::kMinusX, DegToRad(-60), DegToRad(50), DegToRad(0), DegToRad(15)},
    {"neck_lateral_flexion", Segment::kNeck, SignedAxis::kPlusY, DegToRad(-40), DegToRad(40), DegToRad(0), DegToRad(10)},
    {"neck_rotation", Segment::kNeck, SignedAxis::kPlusZ, DegToRad(-70), DegToRad(70), DegToRad(0), DegToRad(15)},
    {"head_flexion", Segment::kHead, SignedAxis::kMinusX, DegToRad(-25), DegToRad(25), DegToRad(0), DegToRad(10)},
    {"head_lateral_flexion", Segment::kHead, SignedAxis::kPlusY, DegToRad(-10), DegToRad(10), DegToRad(0), DegToRad(5)},
    {"l_clavicle_elevation", Segment::kLeftClavicle, SignedAxis::kPlusY, DegToRad(-10), DegToRad(40), DegToRad(0), DegToRad(8)},
    {"l_clavicle_protraction", Segment::kLeftClavicle, SignedAxis::kMinusZ, DegToRad(-20), DegToRad(30), DegToRad(0), DegToRad(8)},
    {"l_shoulder_flexion", Segment::kLeftUpperArm, SignedAxis::kPlusX, DegToRad(-60), DegToRad(180), DegToRad(0), DegToRad(30)},
    {"l_shoulder_abduction", Segment::kLeftUpperArm, SignedAxis::kPlusY, DegToRad(-30), DegToRad(180), DegToRad(0), DegToRad(30)},
    {"l_shoulder_rotation", Segment::kLeftUpperArm, SignedAxis::kMinusZ, DegToRad(-90), DegToRad(90), DegToRad(0), DegToRad(20)},
    {"l_elbow_flexion", Segment::kLeftForearm, SignedAxis::kPlusX, DegToRad(-5), DegToRad(150), DegToRad(10), DegToRad(30)},
    {"l_wrist_flexion", Segment::kLeftHand, SignedAxis::kMinusY, DegToRad(-70), DegToRad(80), DegToRad(0), DegToRad(20)},
    {"r_clavicle_elevation", Segment::kRightClavicle, SignedAxis::kMinusY, DegToRad(-10), DegToRad(40), DegToRad(0), DegToRad(8)},
    {"r_clavicle_protraction", Segment::kRightClavicle, SignedAxis::kPlusZ, DegToRad(-20), DegToRad(30), DegToRad(0), DegToRad(8)},
    {"r_shoulder_flexion", Segment::kRightUpperArm, SignedAxis::kPlusX, DegToRad(-60), DegToRad(180), DegToRad(0), DegToRad(30)},
    {"r_shoulder_abduction", Segment::kRightUpperArm, SignedAxis::kMinusY, DegToRad(-30), DegToRad(180), DegToRad(0), DegToRad(30)},
    {"r_shoulder_rotation", Segment::kRightUpperArm, SignedAxis::kPlusZ, DegToRad(-90), DegToRad(90), DegToRad(0), DegToRad(20)},
    {"r_elbow_flexion", Segment::kRightForearm, SignedAxis::kPlusX, DegToRad(-5), DegToRad(150), DegToRad(10), DegToRad(30)},
    {"r_wrist_flexion", Segment::kRightHand, SignedAxis::kPlusY, DegToRad(-70), DegToRad(80), DegToRad(0), DegToRad(20)},
    {"l_hip_flexion", Segment::kLeftThigh, SignedAxis::kPlusX, DegToRad(-45), DegToRad(150), DegToRad(0), DegToRad(30)},
    {"l_hip_abduction", Segment::kLeftThigh, SignedAxis::kPlusY, DegToRad(-30), DegToRad(90), DegToRad(0), DegToRad(15)},
    {"l_hip_rotation", Segment::kLeftThigh, SignedAxis::kMinusZ, DegToRad(-45), DegToRad(45), DegToRad(0), DegToRad(10)},
    {"l_knee_flexion", Segment::kLeftShank, SignedAxis::kMinusX, DegToRad(-5), DegToRad(160), DegToRad(5), DegToRad(30)},
    {"l_ankle_dorsiflexion", Segment::kLeftFoot, SignedAxis::kPlusX, DegToRad(-60), DegToRad(35), DegToRad(0), DegToRad(15)},
    {"r_hip_flexion", Segment::kRightThigh, SignedAxis::kPlusX, DegToRad(-45), DegToRad(150), DegToRad(0), DegToRad(30)},
    {"r_hip_abduction", Segment::kRightThigh, SignedAxis::kMinusY, DegToRad(-30), DegToRad(90), DegToRad(0), DegToRad(15)},
    {"r_hip_rotation", Segment::kRightThigh, SignedAxis::kPlusZ, DegToRad(-45), DegToRad(45), DegToRad(0), DegToRad(10)},
    {"r_knee_flexion", Segment::kRightShank, SignedAxis::kMinusX, DegToRad(-5), DegToRad(160), DegToRad(5), DegToRad(30)},
    {"r_ankle_dorsiflexion", Segment::kRightFoot, SignedAxis::kPlusX, DegToRad(-60), DegToRad(35), DegToRad(0), DegToRad(15)},
}};

// One segment: its parent and its DOFs (a contiguous run of kDofTable).
struct SegmentInfo {
  std::string_view name;  // snake_case, e.g. "l_thigh"
  Segment parent;         // the root names itself
  int first_dof;          // index of its first DOF in kDofTable
  int num_dofs;           // 0..3
};

// THE segment table, in Segment order.
inline constexpr std::array<SegmentInfo, kNumSegments> kSegmentTable = {{
    {"lower_trunk", Segment::kLowerTrunk, 0, 0},
    {"upper_trunk", Segment::kLowerTrunk, 0, 3},
    {"neck", Segment::kUpperTrunk, 3, 3},
    {"head", Segment::kNeck, 6, 2},
    {"l_clavicle", Segment::kUpperTrunk, 8, 2},
    {"l_upper_arm", Segment::kLeftClavicle, 10, 3},
    {"l_forearm", Segment::kLeftUpperArm, 13, 1},
    {"l_hand", Segment::kLeftForearm, 14, 1},
    {"r_clavicle", Segment::kUpperTrunk, 15, 2},
    {"r_upper_arm", Segment::kRightClavicle, 17, 3},
    {"r_forearm", Segment::kRightUpperArm, 20, 1},
    {"r_hand", Segment::kRightForearm, 21, 1},
    {"l_thigh", Segment::kLowerTrunk, 22, 3},
    {"l_shank", Segment::kLeftThigh, 25, 1},
    {"l_foot", Segment::kLeftShank, 26, 1},
    {"r_thigh", Segment::kLowerTrunk, 27, 3},
    {"r_shank", Segment::kRightThigh, 30, 1},
    {"r_foot", Segment::kRightShank, 31, 1},
}};

// Table entries by enum.
constexpr const DofInfo& GetDofInfo(Dof dof) { return kDofTable[static_cast<int>(dof)]; }
constexpr const SegmentInfo& GetSegmentInfo(Segment segment) {
  return kSegmentTable[static_cast<int>(segment)];
}

// Skeleton dimensions in metres; left and right share one value (symmetry).
enum class Dimension : int {
  kAnkleHeight = 0,   // floor (sole) to ankle joint centre, standing
  kFootLength,        // heel to toe tip
  kShankLength,       // knee to ankle joint centre
  kThighLength,       // hip to knee joint centre
  kHipWidth,          // distance between the two hip joint centres
  kLowerTrunkLength,  // pelvis (mid-hip) to lumbar joint (omphalion level)
  kUpperTrunkLength,  // lumbar joint to the base of the neck (suprasternale level)
  kNeckLength,        // base of the neck to the head joint (mid-gonion level)
  kHeadLength,        // head joint to vertex
  kShoulderWidth,     // distance between the two shoulder joint centres
  kShoulderDrop,      // shoulder joint centres below the base of the neck
  kUpperArmLength,    // shoulder to elbow joint centre
  kForearmLength,     // elbow to wrist joint centre
  kHandLength,        // wrist joint centre to the tip of the middle finger
};
inline constexpr int kNumDimensions = 14;
// Dimensions indexed by Dimension, metres.
using BodyDimensions = Eigen::Matrix<double, kNumDimensions, 1>;

// Names of the dimensions, snake_case, in Dimension order.
inline constexpr std::array<std::string_view, kNumDimensions> kDimensionNames = {
    "ankle_height", "foot_length",  "shank_length",      "thigh_length",   "hip_width",
    "lower_trunk_length", "upper_trunk_length", "neck_length", "head_length",
    "shoulder_width", "shoulder_drop", "upper_arm_length", "forearm_length", "hand_length"};

// Heel lies this fraction of the foot length behind the ankle joint centre.
inline constexpr double kHeelFractionOfFoot = 0.22;

// A body pose: the state of one frame. Fixed size, no heap.
struct Pose {
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();  // pelvis in world, metres
  Eigen::Vector3d root_rotation = Eigen::Vector3d::Zero();  // rotation vector of world_from_pelvis
  JointVector joint_angles = JointVector::Zero();           // radians, indexed by Dof

  // Angle of one DOF.
  double angle(Dof dof) const { return joint_angles[static_cast<int>(dof)]; }
  // Mutable angle of one DOF.
  double& angle(Dof dof) { return joint_angles[static_cast<int>(dof)]; }

  // [root_position, root_rotation, joint_angles].
  PoseVector ToVector() const;
  // Inverse of ToVector().
  static Pose FromVector(const PoseVector& vector);
};

// Clamps every joint angle into [min, max] of kDofTable.
void ClampToLimits(Pose* pose);
// Whether every joint angle lies in [min, max] (inclusive, with `tolerance` radians).
bool WithinLimits(const Pose& pose, double tolerance = 0.0);
// A pose with joint angles uniform within the limits, a uniformly random root
// rotation and the given root position (for tests and benchmarks).
Pose SampleRandomPose(std::mt19937* rng, const Eigen::Vector3d& root_position);

// Rigid geometry of one segment, in its own frame (zero pose).
struct SegmentGeometry {
  Eigen::Vector3d joint_in_parent = Eigen::Vector3d::Zero();  // this segment's origin in the parent frame
  Eigen::Vector3d spine_start = Eigen::Vector3d::Zero();      // proximal end of the spine
  Eigen::Vector3d spine_end = Eigen::Vector3d::Zero();        // distal end of the spine
  Eigen::Vector3d width_axis = Eigen::Vector3d::UnitX();      // unit, perpendicular to the spine (breadth)
  Eigen::Vector3d depth_axis = Eigen::Vector3d::UnitY();      // unit, perpendicular to spine and width
};

// The skeleton's rigid geometry for a set of dimensions. Immutable after
// construction; cheap to copy (no heap).
class Skeleton {
 public:
  // Throws InvalidOptions naming the dimension unless every one is positive
  // and finite (kShoulderDrop may be zero or negative).
  explicit Skeleton(const BodyDimensions& dimensions);

  // The dimensions it was built from.
  const BodyDimensions& dimensions() const { return dimensions_; }
  // One dimension, metres.
  double dimension(Dimension d) const { return dimensions_[static_cast<int>(d)]; }
  // Geometry of one segment.
  const SegmentGeometry& geometry(Segment segment) const {
    return geometry_[static_cast<int>(segment)];
  }
  // Length of a segment's spine, metres.
  double SegmentLength(Segment segment) const;
  // Sole to vertex in the zero pose: the stature these dimensions describe.
  double Stature() const;
  // Pelvis height above the floor in the zero pose with the soles on the floor.
  double StandingPelvisHeight() const;

 private:
  BodyDimensions dimensions_;
  std::array<SegmentGeometry, kNumSegments> geometry_;
};

}  // namespace takeoff
