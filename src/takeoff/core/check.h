#pragma once

// Checks of internal invariants.
//   TAKEOFF_CHECK(cond)  always evaluated; throws takeoff::LogicError naming
//                        the condition, file and line. For boundaries and
//                        cheap invariants.
//   TAKEOFF_DCHECK(cond) the same in debug builds, compiled out in Release
//                        (NDEBUG). For hot loops.

#include <string>

#include "takeoff/core/error.h"

namespace takeoff::internal {
[[noreturn]] inline void CheckFailed(const char* condition, const char* file, int line) {
  throw LogicError(std::string("internal check failed: ") + condition + " at " + file + ":" +
                   std::to_string(line));
}
}  // namespace takeoff::internal

#define TAKEOFF_CHECK(condition)                                           \
  do {                                                                     \
    if (!(condition)) {                                                    \
      ::takeoff::internal::CheckFailed(#condition, __FILE__, __LINE__);    \
    }                                                                      \
  } while (false)

#ifdef NDEBUG
#define TAKEOFF_DCHECK(condition) \
  do {                            \
  } while (false && (condition))
#else
#define TAKEOFF_DCHECK(condition) TAKEOFF_CHECK(condition)
#endif
