#include "superz/devices/unit_rotation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "superz/base/check.h"

namespace superz {
namespace {

using ::testing::ElementsAre;

TEST(CheckUnitNorm, AcceptsWithinTheSilentTolerance) {
  std::vector<std::string> warnings;
  CheckUnitNorm(1 + 1e-7, "q", "f", 2, 3, 1e-6, 1e-2, &warnings);
  EXPECT_TRUE(warnings.empty());
}

TEST(CheckUnitNorm, WarnsAtItsPlaceUpToTheNormaliseTolerance) {
  std::vector<std::string> warnings;
  CheckUnitNorm(1.004, "q", "f", 2, 3, 1e-6, 1e-2, &warnings);
  EXPECT_THAT(warnings, ElementsAre("f:2:3: q has norm 1.004, not 1; normalised (|norm - 1| <= "
                                    "0.01 is normalised)"));
}

TEST(CheckUnitNorm, RejectsBeyondIt) {
  std::vector<std::string> warnings;
  try {
    CheckUnitNorm(1.5, "q", "f", 2, 3, 1e-6, 1e-2, &warnings);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "f:2:3: q has norm 1.5, expected 1 (|norm - 1| <= 0.01 is normalised with a "
                 "warning, more is rejected)");
  }
}

}  // namespace
}  // namespace superz
