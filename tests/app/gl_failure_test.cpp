// The program when OSMesa refuses a context (Mesa's version override below the 3.3 core profile
// superz asks for): a scene with a probe fails with the reason and writes nothing; one without
// geometry needs no context and renders. A process of its own: Mesa reads the override once a
// process.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/superz_cli.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using testing::Superz;

#ifdef SUPERZ_HAS_OSMESA
TEST(GlFailure, AProbeSceneFailsWithTheReasonAndAVolumeSceneStillRenders) {
  const fs::path source = SUPERZ_SOURCE_DIR;
  testing::TempDir dir;
  ASSERT_EQ(::setenv("MESA_GL_VERSION_OVERRIDE", "2.1", 1), 0);
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(Superz({"render", (source / "scenes/default.toml").string(), "--out",
                    (dir / "probe.png").string(), "--set", "render.width=32", "--set",
                    "render.height=32"}),
            1);
  EXPECT_THAT(::testing::internal::GetCapturedStderr(),
              HasSubstr("OSMesa: could not create a core-profile 3.3 GL context"));
  EXPECT_TRUE(fs::is_empty(dir.path()));  // no image, no temporary

  // The spheres have no probe and no surface: no context is asked for.
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(Superz({"render", (source / "scenes/spheres.toml").string(), "--out",
                    (dir / "volume.png").string(), "--set", "render.width=32", "--set",
                    "render.height=32"}),
            0);
  ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(fs::exists(dir / "volume.png"));
}
#endif

}  // namespace
}  // namespace superz
