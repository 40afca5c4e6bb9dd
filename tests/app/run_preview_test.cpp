#include "app/run_preview.h"

#include <cstdio>
#include <cstdlib>

#include <gif_lib.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "superz/render/camera.h"
#include "superz/render/srgb.h"
#include "superz/sim/scene.h"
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

// A force with "no contact" beside it reads as a bug: the shaft's spheres and punctured tissue's
// drag are named too.
TEST(RunPreview, ContactLineNamesEverySourceOfForce) {
  FrameHud hud;
  EXPECT_EQ(ContactLine(hud), "no contact");
  hud.spheres_in_contact = 1;
  EXPECT_EQ(ContactLine(hud), "contact: shaft (1 sphere)");
  hud.contact = "skin";
  hud.spheres_in_contact = 2;
  EXPECT_EQ(ContactLine(hud), "contact: skin (2 spheres)");
  hud.spheres_inside = 3;
  EXPECT_EQ(ContactLine(hud), "contact: skin (2 spheres); inside punctured tissue (3 spheres)");
  hud.contact.clear();
  hud.spheres_in_contact = 0;
  EXPECT_EQ(ContactLine(hud), "inside punctured tissue (3 spheres)");
}

// A 48³ knee at 32×40 px with the tip (no probe mesh: no GL) pressing into it over 0.5 s.
class RunPreviewCli : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ofstream(dir_ / "tip.csv") << "t,x,y,z,qw,qx,qy,qz\n"
                                       "0,23.5,-5,40,1,0,0,0\n"
                                       "0.25,23.5,10,30,1,0,0,0\n"
                                       "0.5,23.5,18,20,1,0,0,0\n";
    view_ = testing::SmallKneeScene(32);
    view_.replace(view_.find("height = 32"), 11, "height = 40");
    std::ofstream(dir_ / "s.toml") << view_ << kMaterials << kDevice;
  }
  static constexpr const char* kMaterials = R"(
[[material]]
name = "femur"
label = 1
haptics = { stiffness = 0.3 }
[[material]]
name = "tibia"
label = 2
haptics = { stiffness = 0.3 }
)";
  static constexpr const char* kDevice = R"(
[device]
kind = "trajectory"
trajectory = "tip.csv"
[sim]
haptic_rate = 200
frame_rate = 30
)";
  testing::TempDir dir_{"preview"};
  std::string view_;  // [volume], [camera], [render]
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

// The knee seen from -x beside the main view from -y, the probe (a mesh: merged by OSMesa in both)
// pressing in along +y.
TEST_F(RunPreviewCli, SideCameraShowsItsOwnViewBesideTheFramesWhichStayTheSame) {
  const std::string main_from = "from = [23.5, -100.0, 23.5]";
  const std::string side_from = "from = [-100.0, 23.5, 23.5]";
  ASSERT_NE(view_.find(main_from), std::string::npos);
  const std::string probe = "\n[probe]\nmesh = \"probe\"\nradius = 1.0\n";
  std::ofstream(dir_ / "side.toml")
      << view_ << kMaterials << kDevice << probe << "[preview]\nside_camera = { " << side_from
      << ", at = [23.5, 23.5, 23.5], view_width = 60.0 }\n";
  std::ofstream(dir_ / "main.toml") << view_ << kMaterials << kDevice << probe;
  ::testing::internal::CaptureStdout();
  ASSERT_EQ(Superz({"run", (dir_ / "side.toml").string(), "--out", (dir_ / "side").string()}), 0);
  ASSERT_EQ(Superz({"run", (dir_ / "main.toml").string(), "--out", (dir_ / "main").string()}), 0);
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_THAT(out, HasSubstr("side camera: built its lists in"));
  EXPECT_EQ(out.find("side camera"), out.rfind("side camera"));  // once, by the first run

  // Twice as wide, the gap between.
  const DecodedGif preview(dir_ / "side/preview.gif");
  EXPECT_EQ(preview.gif->ImageCount, 16);
  EXPECT_EQ(preview.gif->SWidth, 2 * 32 + kHudViewGap);
  EXPECT_EQ(preview.gif->SHeight, 40 + kHudHeight);
  // The frames are the main camera's, byte for byte as without the side camera.
  for (const char* frame : {"frame_00000.png", "frame_00007.png", "frame_00015.png"})
    EXPECT_EQ(testing::ReadFile(dir_ / "side/frames" / frame),
              testing::ReadFile(dir_ / "main/frames" / frame))
        << frame;

  // The last frame (t = 0.5 s) on the contact sheet: its right half is a still render from the
  // side camera with the probe where the frame had it (the trajectory's end, [23.5, 18, 20]),
  // except along the force arrow drawn from the tip (the force of haptics.csv's last step).
  const testing::CsvTable haptics = testing::ParseCsv(testing::ReadFile(dir_ / "side/haptics.csv"));
  const std::vector<std::string>& last = haptics.rows.back();
  auto value = [&](const char* column) { return std::stod(last[haptics.Column(column)]); };
  const Eigen::Vector3d tip_W(23.5, 18.0, 20.0);
  const Eigen::Vector3d force_W(value("fx_out"), value("fy_out"), value("fz_out"));
  ASSERT_GT(force_W.norm(), 0.1);  // pressing: the arrow is there
  std::string still = view_;
  still.replace(still.find(main_from), main_from.size(), side_from);
  std::ofstream(dir_ / "still.toml")
      << still << kMaterials << probe << "position = [23.5, 18.0, 20.0]\n";
  ASSERT_EQ(
      Superz({"render", (dir_ / "still.toml").string(), "--out", (dir_ / "still.png").string()}),
      0);
  const Image expected = ReadImage(dir_ / "still.png");
  ASSERT_EQ(expected.width, 32);
  ASSERT_EQ(expected.height, 40);
  const Image sheet = ReadImage(dir_ / "side/contact_sheet.png");
  const ContactSheetLayout l = SheetLayout(12, 2 * 32 + kHudViewGap, 40, {});
  ASSERT_EQ(l.scale, 1.0);
  ASSERT_EQ(sheet.width, l.width);
  const int x0 = kSheetPad + 3 * (l.cell_width + kSheetPad) + 32 + kHudViewGap;
  const int y0 = kSheetPad + 2 * (l.cell_height + kSheetPad);
  // The arrow: from the tip along the force across the image, at most kHudArrowMax long.
  const Camera camera(LoadScene(ParseSceneFile(dir_ / "still.toml")).description.camera);
  const Eigen::Vector2d tip = camera.Project(tip_W).head<2>();
  const Eigen::Vector2d across(force_W.dot(camera.right()), -force_W.dot(camera.up()));
  const Eigen::Vector2d end =
      tip + across.normalized() * std::min(kHudArrowMax, kHudArrowPixelsPerNewton * across.norm());
  auto near_arrow = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d d = end - tip;
    const double s = std::clamp((p - tip).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (p - (tip + s * d)).norm() < 8;  // the head is 10 px, its outline 4 px wide
  };
  int worst = 0, compared = 0, probe_pixels = 0;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 32; ++x) {
      if (near_arrow({x + 0.5, y + 0.5})) continue;
      ++compared;
      const float* want = expected.pixel(x, y);
      probe_pixels += want[2] > 2 * want[0];  // the probe's blue
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(int(LinearToSrgb8(sheet.pixel(x0 + x, y0 + y)[c])) -
                                         int(LinearToSrgb8(want[c]))));
    }
  EXPECT_GT(compared, 32 * 40 / 2);
  EXPECT_GT(probe_pixels, 3);  // the comparison covers some of the probe
  EXPECT_LE(worst, 1);
}

// PATH set to `value` while it lives, then back.
class ScopedPath {
 public:
  explicit ScopedPath(const std::string& value) {
    if (const char* old = std::getenv("PATH")) old_ = old;
    setenv("PATH", value.c_str(), 1);
  }
  ~ScopedPath() {
    if (old_)
      setenv("PATH", old_->c_str(), 1);
    else
      unsetenv("PATH");
  }

 private:
  std::optional<std::string> old_;
};

// What a command prints on stdout (popen: a test's own fixed command line).
std::string Output(const std::string& command) {
  std::string out;
  if (FILE* p = popen(command.c_str(), "r")) {
    char buffer[256];
    while (std::fgets(buffer, sizeof buffer, p)) out += buffer;
    pclose(p);
  }
  return out;
}

TEST_F(RunPreviewCli, Mp4ThroughFfmpegHasEveryFramePaddedToEvenSides) {
  if (!FindOnPath("ffmpeg")) GTEST_SKIP() << "no ffmpeg on PATH (apt-get install ffmpeg)";
  std::string scene = view_;
  scene.replace(scene.find("width = 32"), 10, "width = 31");  // odd: padded to 32
  std::ofstream(dir_ / "odd.toml") << scene << kMaterials << kDevice;
  ::testing::internal::CaptureStdout();
  ASSERT_EQ(Superz({"run", (dir_ / "odd.toml").string(), "--out", (dir_ / "out").string()}), 0);
  EXPECT_THAT(::testing::internal::GetCapturedStdout(), HasSubstr("preview.mp4 (16 frames, "));
  ASSERT_TRUE(fs::is_regular_file(dir_ / "out/preview.mp4"));
  for (const auto& entry : fs::directory_iterator(dir_ / "out"))
    EXPECT_FALSE(entry.path().filename().string().starts_with(".superz-tmp")) << entry.path();
  if (!FindOnPath("ffprobe")) return;  // ffmpeg's own reader says what the file holds
  const std::string probe = Output(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames,width,height,pix_fmt,r_frame_rate -of default=nw=1 '" +
      (dir_ / "out/preview.mp4").string() + "'");
  EXPECT_THAT(probe, HasSubstr("width=32\n"));
  EXPECT_THAT(probe, HasSubstr("height=" + std::to_string(40 + kHudHeight) + "\n"));
  EXPECT_THAT(probe, HasSubstr("pix_fmt=yuv420p\n"));
  EXPECT_THAT(probe, HasSubstr("r_frame_rate=30/1\n"));
  EXPECT_THAT(probe, HasSubstr("nb_read_frames=16\n"));
}

TEST_F(RunPreviewCli, WithoutFfmpegOnPathTheRunSaysSoAndWritesTheRest) {
  const testing::TempDir empty("no_ffmpeg");
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  int status = -1;
  {
    const ScopedPath path(empty.path().string());
    status = Superz({"run", (dir_ / "s.toml").string(), "--out", (dir_ / "out").string()});
  }
  ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(status, 0);
  EXPECT_THAT(err, HasSubstr("preview.mp4 skipped: ffmpeg is not on PATH"));
  EXPECT_FALSE(fs::exists(dir_ / "out/preview.mp4"));
  EXPECT_TRUE(fs::exists(dir_ / "out/preview.gif"));
  EXPECT_TRUE(fs::exists(dir_ / "out/summary.json"));
}

// An ffmpeg that fails at once: the frames it never reads end in EPIPE, not a SIGPIPE that kills
// the run; a warning names its exit status and the other outputs stay.
TEST_F(RunPreviewCli, AnFfmpegThatFailsIsAWarning) {
  const testing::TempDir bin("fake_ffmpeg");
  const fs::path fake = bin.path() / "ffmpeg";
  std::ofstream(fake) << "#!/bin/sh\nexit 3\n";
  fs::permissions(fake, fs::perms::owner_all);
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  int status = -1;
  {
    const ScopedPath path(bin.path().string());
    status = Superz({"run", (dir_ / "s.toml").string(), "--out", (dir_ / "out").string()});
  }
  ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(status, 0);
  EXPECT_THAT(err, HasSubstr("warning: " + (dir_ / "out/preview.mp4").string() +
                             " not written: ffmpeg exited with status 3"));
  EXPECT_FALSE(fs::exists(dir_ / "out/preview.mp4"));
  for (const auto& entry : fs::directory_iterator(dir_ / "out"))
    EXPECT_FALSE(entry.path().filename().string().starts_with(".superz-tmp")) << entry.path();
  EXPECT_TRUE(fs::exists(dir_ / "out/preview.gif"));
  EXPECT_TRUE(fs::exists(dir_ / "out/contact_sheet.png"));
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
