#include "superz/base/input_limits.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "superz/base/check.h"

namespace superz {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

/** Sets a variable for the scope of a test. */
class ScopedVariable {
 public:
  ScopedVariable(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ~ScopedVariable() { ::unsetenv(name_); }
  ScopedVariable(const ScopedVariable&) = delete;
  ScopedVariable& operator=(const ScopedVariable&) = delete;

 private:
  const char* name_;
};

TEST(InputLimits, EachVariableReplacesItsDefault) {
  const InputLimits defaults;
  {
    ScopedVariable voxels("SUPERZ_MAX_VOXELS", "2e9");
    ScopedVariable faces("SUPERZ_MAX_MESH_FACES", "12345");
    ScopedVariable duration("SUPERZ_MAX_DURATION_S", "0.5");
    ScopedVariable outside("SUPERZ_ALLOW_OUTSIDE_DATA_FILES", "1");
    const InputLimits read = InputLimits::FromEnvironment();
    EXPECT_EQ(read.max_voxels, 2000000000u);
    EXPECT_EQ(read.max_mesh_faces, 12345u);
    EXPECT_EQ(read.max_duration_s, 0.5);
    EXPECT_TRUE(read.allow_outside_data_files);
    EXPECT_EQ(read.max_mesh_vertices, defaults.max_mesh_vertices);  // not set: the default
  }
  const InputLimits unset = InputLimits::FromEnvironment();
  EXPECT_EQ(unset.max_voxels, defaults.max_voxels);
  EXPECT_FALSE(unset.allow_outside_data_files);
}

TEST(InputLimits, CountsBeyondADoublesPrecisionAreExact) {
  ScopedVariable bytes("SUPERZ_MAX_VOLUME_BYTES", "18446744073709551615");
  EXPECT_EQ(InputLimits::FromEnvironment().max_volume_bytes, 18446744073709551615u);
}

TEST(InputLimits, BadValuesNameTheVariableAndWhatWasExpected) {
  for (const char* bad : {"abc", "0", "-5", "1.5", "1e40", ""}) {
    ScopedVariable voxels("SUPERZ_MAX_VOXELS", bad);
    EXPECT_THAT([] { InputLimits::FromEnvironment(); },
                ThrowsMessage<InputError>(HasSubstr(std::string("SUPERZ_MAX_VOXELS: found '") +
                                                    bad + "', expected a whole number >= 1")))
        << bad;
  }
  ScopedVariable duration("SUPERZ_MAX_DURATION_S", "inf");
  EXPECT_THAT([] { InputLimits::FromEnvironment(); },
              ThrowsMessage<InputError>(HasSubstr(
                  "SUPERZ_MAX_DURATION_S: found 'inf', expected a finite number of seconds > 0")));
}

TEST(InputLimits, CapTextNamesTheVariable) {
  EXPECT_EQ(CapText("SUPERZ_MAX_VOXELS", std::uint64_t(1024)), "SUPERZ_MAX_VOXELS = 1024");
  EXPECT_EQ(CapText("SUPERZ_MAX_DURATION_S", 86400.0), "SUPERZ_MAX_DURATION_S = 86400");
}

}  // namespace
}  // namespace superz
