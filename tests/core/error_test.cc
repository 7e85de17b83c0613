#include "takeoff/core/error.h"

#include <gtest/gtest.h>

#include "takeoff/core/check.h"

namespace takeoff {
namespace {

TEST(CheckOption, NamesFieldValueAndConstraint) {
  try {
    CheckOption(false, "num_particles", 0, "num_particles > 0");
    FAIL() << "expected InvalidOptions";
  } catch (const InvalidOptions& e) {
    EXPECT_STREQ(e.what(), "num_particles = 0; violated constraint num_particles > 0");
    EXPECT_EQ(e.code(), ExitCode::kUsage);
  }
  EXPECT_NO_THROW(CheckOption(true, "x", 1, "x > 0"));
}

TEST(Errors, CarryTheirExitCodes) {
  EXPECT_EQ(InputError("x").code(), ExitCode::kBadInput);
  EXPECT_EQ(UsageError("x").code(), ExitCode::kUsage);
  EXPECT_EQ(LogicError("x").code(), ExitCode::kFailure);
}

TEST(TakeoffCheck, ThrowsLogicErrorNamingTheCondition) {
  try {
    TAKEOFF_CHECK(1 + 1 == 3);
    FAIL() << "expected LogicError";
  } catch (const LogicError& e) {
    EXPECT_NE(std::string(e.what()).find("1 + 1 == 3"), std::string::npos);
  }
}

}  // namespace
}  // namespace takeoff
