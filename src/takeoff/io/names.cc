#include "takeoff/io/names.h"

#include <cstddef>

namespace takeoff::io {
namespace {

template <typename Enum, size_t N>
std::optional<Enum> Find(const std::array<std::string_view, N>& names, std::string_view name) {
  for (size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<Enum>(i);
  }
  return std::nullopt;
}

}  // namespace

std::optional<int> KeypointIndex(std::string_view name) {
  return Find<int>(kKeypointNames, name);
}

std::string_view PhaseName(Phase phase) { return kPhaseNames.at(static_cast<size_t>(phase)); }
std::string_view SkillName(Skill skill) { return kSkillNames.at(static_cast<size_t>(skill)); }
std::string_view SexName(Sex sex) { return kSexNames.at(static_cast<size_t>(sex)); }

std::optional<Phase> ParsePhase(std::string_view name) { return Find<Phase>(kPhaseNames, name); }
std::optional<Skill> ParseSkill(std::string_view name) { return Find<Skill>(kSkillNames, name); }
std::optional<Sex> ParseSex(std::string_view name) { return Find<Sex>(kSexNames, name); }

}  // namespace takeoff::io
