#pragma once

// The shared vocabulary of docs/formats.md: the 17 keypoint names in file
// order, the 7 phases, the 10 skills and the two sexes. Enums are index-aligned
// with the name tables, so `kPhaseNames[static_cast<int>(Phase::kFlight)]`
// is "flight".

#include <array>
#include <optional>
#include <string_view>

#include "takeoff/core/keypoints.h"

namespace takeoff::io {

// The 17 keypoints of every file (core/keypoints.h).
using ::takeoff::kKeypointNames;
using ::takeoff::kNumKeypoints;

// Movement phase of one frame.
enum class Phase { kStand, kApproach, kCrouch, kTakeoff, kFlight, kLanding, kOther };

// Phase names as written in analysis.json, index-aligned with Phase.
inline constexpr std::array<std::string_view, 7> kPhaseNames = {
    "stand", "approach", "crouch", "takeoff", "flight", "landing", "other"};

// Recognised skill of one jump.
enum class Skill {
  kStraightJump,
  kTuckJump,
  kPikeJump,
  kStraddleJump,
  kSplitLeap,
  kStandingLongJump,
  kBackTuckSalto,
  kFlicFlac,
  kTwistingSalto,
  kUnknown
};

// Skill names as written in analysis.json, index-aligned with Skill.
inline constexpr std::array<std::string_view, 10> kSkillNames = {
    "straight_jump", "tuck_jump",       "pike_jump", "straddle_jump",  "split_leap",
    "standing_long_jump", "back_tuck_salto", "flic_flac", "twisting_salto", "unknown"};

// Sex of the athlete (selects anthropometric tables).
enum class Sex { kFemale, kMale };

// Sex names as written in files and flags, index-aligned with Sex.
inline constexpr std::array<std::string_view, 2> kSexNames = {"female", "male"};

// Index of keypoint `name` in kKeypointNames, or nullopt.
std::optional<int> KeypointIndex(std::string_view name);

// The file name of a phase, skill or sex.
std::string_view PhaseName(Phase phase);
std::string_view SkillName(Skill skill);
std::string_view SexName(Sex sex);

// Parses a name from the tables above; nullopt when it is not one of them.
std::optional<Phase> ParsePhase(std::string_view name);
std::optional<Skill> ParseSkill(std::string_view name);
std::optional<Sex> ParseSex(std::string_view name);

}  // namespace takeoff::io
