#include "app/run_preview.h"

#include <gif_lib.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "tests/support/csv_table.h"
#include "tests/support/read_file.h"
#include "tests/support/small_knee_scene.h"
#include "tests/support/superz_cli.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using testing::Superz;

// The GIF decoded whole by giflib.
struct DecodedGif {
  std::unique_ptr<GifFileType, void (*)(GifFileType*)> gif{
      nullptr, [](GifFileType* g) { DGifCloseFile(g, nullptr); }};
  explicit DecodedGif(const fs::path& path) {
    int error = 0;
    gif.reset(DGifOpenFileName(path.c_str(), &error));
    if (!gif) throw std::runtime_error(path.string() + ": " + GifErrorString(error));
    if (DGifSlurp(gif.get()) == GIF_ERROR)
      throw std::runtime_error(path.string() + ": " + GifErrorString(gif->Error));
  }
};

TEST(RunPreview, SheetFramesAreEvenlySpacedFromFirstToLast) {
  EXPECT_EQ(SheetFrames(577, 12).front(), 0);
  EXPECT_EQ(SheetFrames(577, 12).back(), 576);
  const std::vector<long> f = SheetFrames(45, 5);
  EXPECT_EQ(f, (std::vector<long>{0, 11, 22, 33, 44}));
  EXPECT_EQ(SheetFrames(3, 12), (std::vector<long>{0, 1, 2}));
  EXPECT_TRUE(SheetFrames(0, 12).empty());
}

TEST(RunPreview, HudSummaryGivesTimeAndForce) {
  FrameHud hud;
  hud.t = 1.25;
  hud.has_device = true;
  hud.force_W = {0.3, 0.0, -0.4};
  EXPECT_EQ(HudSummary(hud), "t 1.250 s   |F| 0.500 N");
  hud.has_device = false;
  EXPECT_EQ(HudSummary(hud), "t 1.250 s");
}

// A 48³ knee at 32×40 px with the tip (no probe mesh: no GL) pressing into it over 0.5 s.
class RunPreviewCli : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ofstream(dir_ / "tip.csv") << "t,x,y,z,qw,qx,qy,qz\n"
                                       "0,23.5,-5,40,1,0,0,0\n"
                                       "0.25,23.5,10,30,1,0,0,0\n"
                                       "0.5,23.5,18,20,1,0,0,0\n";
    std::string scene = testing::SmallKneeScene(32);
    scene.replace(scene.find("height = 32"), 11, "height = 40");
    std::ofstream(dir_ / "s.toml") << scene << R"(
[[material]]
name = "femur"
label = 1
haptics = { stiffness = 0.3 }
[[material]]
name = "tibia"
label = 2
haptics = { stiffness = 0.3 }
[device]
kind = "trajectory"
trajectory = "tip.csv"
[sim]
haptic_rate = 200
frame_rate = 30
)";
  }
  testing::TempDir dir_{"preview"};
};

TEST_F(RunPreviewCli, PreviewHasEveryFrameAndTheSheetItsGrid) {
  ::testing::internal::CaptureStdout();
  ASSERT_EQ(Superz({"run", (dir_ / "s.toml").string(), "--out", (dir_ / "out").string()}), 0);
  EXPECT_THAT(::testing::internal::GetCapturedStdout(), HasSubstr("preview.gif"));
  const testing::CsvTable frames = testing::ParseCsv(testing::ReadFile(dir_ / "out/frames.csv"));
  const std::size_t num_frames = frames.rows.size();
  ASSERT_EQ(num_frames, 16u);  // 0.5 s at 30 Hz, both ends

  const DecodedGif preview(dir_ / "out/preview.gif");
  EXPECT_EQ(std::size_t(preview.gif->ImageCount), num_frames);
  EXPECT_EQ(preview.gif->SWidth, 32);
  EXPECT_EQ(preview.gif->SHeight, 40 + kHudHeight);
  // 1/30 s is 3.33 hundredths: 3.
  GraphicsControlBlock gcb;
  ASSERT_EQ(DGifSavedExtensionToGCB(preview.gif.get(), 1, &gcb), GIF_OK);
  EXPECT_EQ(gcb.DelayTime, 3);

  // 12 of the 16 frames in 4 columns: 3 rows of cells 32 wide (1:1), 40 + the display + a label
  // high, 8 px around and between.
  const Image sheet = ReadImage(dir_ / "out/contact_sheet.png");
  EXPECT_EQ(sheet.width, 4 * (32 + kSheetPad) + kSheetPad);
  EXPECT_EQ(sheet.height, 3 * (40 + kHudHeight + kSheetLabelHeight + kSheetPad) + kSheetPad);
  // The frames themselves stay pure composites.
  EXPECT_EQ(ReadImage(dir_ / "out/frames/frame_00000.png").height, 40);
}

TEST_F(RunPreviewCli, NoPreviewWritesNeither) {
  ::testing::internal::CaptureStdout();
  ASSERT_EQ(Superz({"run", (dir_ / "s.toml").string(), "--out", (dir_ / "out").string(),
                    "--no-preview", "--no-frames"}),
            0);
  ::testing::internal::GetCapturedStdout();
  EXPECT_TRUE(fs::exists(dir_ / "out/summary.json"));
  EXPECT_FALSE(fs::exists(dir_ / "out/preview.gif"));
  EXPECT_FALSE(fs::exists(dir_ / "out/contact_sheet.png"));
}

TEST(RunPreview, ThumbnailsOfLargeFramesAreScaledDown) {
  const ContactSheetLayout l = SheetLayout(12, 384, 256, {});
  EXPECT_EQ(l.scale, 0.5);
  EXPECT_EQ(l.cell_width, 192);
  EXPECT_EQ(l.cell_height, (256 + kHudHeight) / 2 + kSheetLabelHeight);
  EXPECT_EQ(l.columns, 4);
  EXPECT_EQ(l.rows, 3);
}

}  // namespace
}  // namespace superz
