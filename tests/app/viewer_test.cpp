#include "app/viewer.h"

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/commands.h"
#include "superz/base/check.h"
#include "superz/render/camera.h"
#include "superz/render/gl_context.h"
#include "superz/render/srgb.h"
#include "superz/sim/scene.h"
#include "tests/support/small_knee_scene.h"
#include "tests/support/temp_dir.h"

extern char** environ;

// Under AddressSanitizer: the window's GL (Mesa's GLX driver, llvmpipe) allocates from its
// JIT-compiled code and keeps that for the process's life; those stacks have no frame that
// LeakSanitizer can name, so no suppression can match them. The leak check is off for this
// executable alone (ASan's other checks stay on); every other test keeps it.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
extern "C" int __lsan_is_turned_off() { return 1; }
#endif
#endif
namespace superz {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

#ifdef SUPERZ_HAS_VIEWER

// A display for the window: $DISPLAY when set, else an Xvfb this process starts (it picks a free
// display number itself with -displayfd) and stops at the end.
class XvfbDisplay : public ::testing::Environment {
 public:
  void SetUp() override {
    const char* display = std::getenv("DISPLAY");
    if (display && *display) return;
    std::string xvfb;
    for (const char* dir : {"/usr/bin", "/usr/local/bin", "/bin"})
      if (access((std::string(dir) + "/Xvfb").c_str(), X_OK) == 0)
        xvfb = std::string(dir) + "/Xvfb";
    if (xvfb.empty()) {
      skip_reason_ = "no DISPLAY and no Xvfb installed (apt-get install xvfb) to open a window on";
      return;
    }
    int fds[2];
    if (pipe(fds) != 0) {
      skip_reason_ = "pipe() failed";
      return;
    }
    const std::string fd = std::to_string(fds[1]);
    const char* argv[] = {xvfb.c_str(), "-displayfd", fd.c_str(), "-screen", "0",
                          "320x240x24", "-nolisten",  "tcp",      nullptr};
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    const int rc = posix_spawn(&pid_, xvfb.c_str(), &actions, nullptr,
                               const_cast<char* const*>(argv), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(fds[1]);
    if (rc != 0) {
      pid_ = 0;
      close(fds[0]);
      skip_reason_ = "could not start " + xvfb;
      return;
    }
    // Xvfb writes its display number once it accepts connections.
    std::string number;
    pollfd p{fds[0], POLLIN, 0};
    char c;
    while (poll(&p, 1, 10000) > 0 && read(fds[0], &c, 1) == 1 && c != '\n') number += c;
    close(fds[0]);
    if (number.empty()) {
      skip_reason_ = "Xvfb did not report a display within 10 s";
      return;
    }
    setenv("DISPLAY", (":" + number).c_str(), 1);
  }
  void TearDown() override {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    waitpid(pid_, nullptr, 0);
    unsetenv("DISPLAY");
  }
  static const std::string& skip_reason() { return skip_reason_; }

 private:
  pid_t pid_ = 0;
  static inline std::string skip_reason_;
};

const auto* const kDisplay = ::testing::AddGlobalTestEnvironment(new XvfbDisplay);

// The knee at 48^3 seen from the front at 64 × 64, a blue probe in front of it descending.
const std::string kScene = testing::SmallKneeScene(64) + R"(
[[material]]
name = "femur"
label = 1
color = [0.95, 0.92, 0.84]
opacity = 0.8

[[material]]
name = "tibia"
label = 2
color = [0.93, 0.90, 0.80]
opacity = 0.8

[[material]]
name = "skin"
label = 6
color = [0.90, 0.65, 0.55]
opacity = 0.04

[probe]
mesh = "probe"
color = [0.1, 0.1, 0.9]

[device]
kind = "trajectory"
trajectory = "probe.csv"

[sim]
haptic_rate = 200
frame_rate = 20
)";

constexpr const char* kTrajectory =
    "t,x,y,z,qw,qx,qy,qz\n"
    "0,23.5,-5,30,1,0,0,0\n"
    "0.5,23.5,-5,20,1,0,0,0\n";

class ViewerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!XvfbDisplay::skip_reason().empty()) GTEST_SKIP() << XvfbDisplay::skip_reason();
    dir_ = std::make_unique<testing::TempDir>("viewer");
    std::ofstream(*dir_ / "probe.csv") << kTrajectory;
    std::ofstream(*dir_ / "scene.toml") << kScene;
    scene_ = std::make_unique<SceneModel>(LoadScene(ParseSceneFile(*dir_ / "scene.toml")));
  }
  void TearDown() override { dir_.reset(); }

  // The largest difference, in 8-bit sRGB steps, between the window's pixels and the frame
  // renderer's image encoded as the PNG writer does.
  static int MaxDifference(const std::vector<std::uint8_t>& window, const Image& image) {
    int worst = 0;
    for (std::size_t i = 0; i < image.rgba.size(); i += 4)
      for (int c = 0; c < 3; ++c)
        worst =
            std::max(worst, std::abs(int(window[i + c]) - int(LinearToSrgb8(image.rgba[i + c]))));
    return worst;
  }

  std::unique_ptr<testing::TempDir> dir_;  // none when skipped
  std::unique_ptr<SceneModel> scene_;
};

TEST_F(ViewerTest, ScreenshotIsTheFrameRenderersImageWithTheProbe) {
  ViewerOptions options;
  options.hud = false;  // the bare frame
  options.frames = 3;
  options.screenshot = *dir_ / "v.png";
  Viewer viewer(*scene_, options);
  ASSERT_TRUE(
      viewer.frame_renderer().has_geometry());  // the OSMesa rasterizer lives in this process
  EXPECT_EQ(viewer.Run(), 0);
  EXPECT_EQ(viewer.status().frame, 3);
  EXPECT_NEAR(viewer.status().time, 2.0 / 20.0, 1e-12);  // frame i at i / frame_rate

  int w = 0, h = 0;
  const std::vector<std::uint8_t> window = viewer.ReadFramebuffer(&w, &h);
  ASSERT_EQ(w, 64);
  ASSERT_EQ(h, 64);
  const Image& image = viewer.frame_renderer().image();
  EXPECT_LE(MaxDifference(window, image), 1);

  // The PNG holds the same pixels.
  ASSERT_TRUE(fs::exists(options.screenshot));
  const Image png = ReadImage(options.screenshot);
  ASSERT_EQ(png.width, 64);
  ASSERT_EQ(png.height, 64);
  int worst = 0;
  for (std::size_t i = 0; i < png.rgba.size(); i += 4)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(int(LinearToSrgb8(png.rgba[i + c])) - int(window[i + c])));
  EXPECT_EQ(worst, 0);

  // 3 mm up the shaft from the tip: a probe pixel, blue as the probe, in front of the knee.
  const Camera camera(scene_->description.camera);
  const Eigen::Vector3d p = camera.Project(viewer.probe_pose() * Eigen::Vector3d(0, 0, 3));
  const int x = int(p.x()), y = int(p.y());
  ASSERT_TRUE(x >= 0 && x < 64 && y >= 0 && y < 64) << p.transpose();
  // In linear light (the probe's colour is linear) the blue dominates as in [0.1, 0.1, 0.9],
  // whatever the shading; highlights add some white.
  auto linear = [&](int px, int py, int c) {
    const double v = window[(std::size_t(py) * 64 + px) * 4 + c] / 255.0;
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  };
  EXPECT_GT(linear(x, y, 2), 3 * linear(x, y, 0)) << "probe pixel " << x << "," << y;
  EXPECT_GT(linear(x, y, 2), 3 * linear(x, y, 1)) << "probe pixel " << x << "," << y;
  // Far from the probe (a corner) it is not.
  EXPECT_LT(linear(0, 63, 2), 3 * std::max(linear(0, 63, 0), linear(0, 63, 1)) + 1e-3);
}

// The probe pushed into the knee: the heads-up display has a force to show.
TEST_F(ViewerTest, HeadsUpDisplayAddsItsStripAndArrowAndNothingElse) {
  std::ofstream(*dir_ / "press.csv") << "t,x,y,z,qw,qx,qy,qz\n"
                                        "0,23.5,-5,40,1,0,0,0\n"
                                        "0.5,23.5,18,20,1,0,0,0\n";
  std::string text = kScene;
  text.replace(text.find("probe.csv"), 9, "press.csv");
  std::ofstream(*dir_ / "press.toml") << text;
  const SceneModel scene = LoadScene(ParseSceneFile(*dir_ / "press.toml"));
  ViewerOptions options;
  options.frames = 10;  // to t = 0.45 s, the tip 16 mm deep in y
  options.screenshot = *dir_ / "hud.png";
  Viewer viewer(scene, options);
  EXPECT_TRUE(viewer.hud_shown());
  ASSERT_EQ(viewer.Run(), 0);
  const FrameHud& hud = viewer.hud();
  EXPECT_TRUE(hud.has_device);
  EXPECT_NEAR(hud.t, 0.45, 1e-12);
  EXPECT_FALSE(hud.contact.empty());
  EXPECT_GT(hud.force_W.norm(), 0.1);  // N

  const Image png = ReadImage(options.screenshot);
  ASSERT_EQ(png.width, 64);
  ASSERT_EQ(png.height, 64 + kHudHeight);
  const Image& frame = viewer.frame_renderer().image();
  // Above the strip: the frame, pixel for pixel, except where the arrow may lie (within its
  // longest length and head of the tip); there, at least one pixel is the arrow's.
  const Camera camera(scene.description.camera);
  const Eigen::Vector3d tip = camera.Project(hud.tip_W);
  const double arrow_reach = kHudArrowMax + 12;
  int worst = 0, changed_near_tip = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      int d = 0;
      for (int c = 0; c < 3; ++c)
        d = std::max(d, std::abs(int(LinearToSrgb8(png.pixel(x, y)[c])) -
                                 int(LinearToSrgb8(frame.pixel(x, y)[c]))));
      if (std::hypot(x + 0.5 - tip.x(), y + 0.5 - tip.y()) > arrow_reach)
        worst = std::max(worst, d);
      else if (d > 8)
        ++changed_near_tip;
    }
  EXPECT_LE(worst, 1);
  EXPECT_GT(changed_near_tip, 10);
  // The strip: a dark grey ground with light text on it.
  int grey = 0, light = 0;
  for (int y = 64; y < png.height; ++y)
    for (int x = 0; x < 64; ++x) {
      const int r = LinearToSrgb8(png.pixel(x, y)[0]);
      grey += r < 40 && r == LinearToSrgb8(png.pixel(x, y)[2]);
      light += r > 150;
    }
  EXPECT_GT(grey, 64 * kHudHeight / 2);
  EXPECT_GT(light, 20);

  // h: the bare frame, letterboxed in the window as it was (64 wide: 25 rows above and below).
  viewer.ToggleHud();
  EXPECT_FALSE(viewer.hud_shown());
  int w = 0, h = 0;
  const std::vector<std::uint8_t> window = viewer.ReadFramebuffer(&w, &h);
  ASSERT_EQ(w, 64);
  ASSERT_EQ(h, 64 + kHudHeight);
  const std::vector<std::uint8_t> framed(
      window.begin() + std::ptrdiff_t(kHudHeight / 2) * 64 * 4,
      window.begin() + std::ptrdiff_t(kHudHeight / 2 + 64) * 64 * 4);
  EXPECT_LE(MaxDifference(framed, frame), 1);
}

TEST_F(ViewerTest, TransparencyReCompositesAndTheWindowFollows) {
  ViewerOptions options;
  options.hud = false;
  options.frames = 100;
  Viewer viewer(*scene_, options);
  ASSERT_TRUE(viewer.Step());
  int w = 0, h = 0;
  const std::vector<std::uint8_t> before = viewer.ReadFramebuffer(&w, &h);

  viewer.SelectMaterial(0);  // femur
  viewer.ChangeTransparency(-2.0);
  EXPECT_EQ(viewer.transparency(0), 0.0);
  EXPECT_EQ(viewer.transparency(1), 1.0);
  viewer.SelectMaterial(7);  // no such material: ignored
  EXPECT_EQ(viewer.status().material, 0);
  ASSERT_TRUE(viewer.Step());
  const std::vector<std::uint8_t> after = viewer.ReadFramebuffer(&w, &h);
  EXPECT_LE(MaxDifference(after, viewer.frame_renderer().image()), 1);
  EXPECT_NE(before, after);  // the femur is gone
  EXPECT_THAT(viewer.StatusLine(), HasSubstr("femur t=0.0"));
  EXPECT_THAT(viewer.StatusLine(), HasSubstr("trajectory"));
}

TEST_F(ViewerTest, PauseHoldsTheClockAndRestartRewinds) {
  ViewerOptions options;
  options.frames = 100;
  Viewer viewer(*scene_, options);
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(viewer.Step());
  EXPECT_NEAR(viewer.status().time, 3.0 / 20.0, 1e-12);
  const Eigen::Vector3d moving = viewer.probe_pose().translation();
  viewer.TogglePause();
  ASSERT_TRUE(viewer.Step());
  EXPECT_NEAR(viewer.status().time, 3.0 / 20.0, 1e-12);
  EXPECT_TRUE(viewer.probe_pose().translation().isApprox(moving));
  EXPECT_THAT(viewer.StatusLine(), HasSubstr("paused"));
  viewer.TogglePause();
  viewer.Restart();
  EXPECT_EQ(viewer.status().time, 0.0);
  ASSERT_TRUE(viewer.Step());
  // Back near the trajectory's start: z = 30 at t = 0, descending 20 mm/s (within a haptic step).
  EXPECT_NEAR(viewer.probe_pose().translation().z(), 30.0 - 20.0 * viewer.status().time, 0.15);
  EXPECT_GT(viewer.probe_pose().translation().z(), moving.z() + 1.5);
}

TEST_F(ViewerTest, VirtualDeviceFollowsTheDragAndTheScroll) {
  std::string text = kScene;
  const std::string device = "kind = \"trajectory\"\ntrajectory = \"probe.csv\"";
  text.replace(text.find(device), device.size(), "kind = \"virtual\"");
  // The probe's shaft starts inside the femur and the skin: without stiffness they do not push
  // it, so the drag alone moves it.
  for (std::size_t at = 0; (at = text.find("opacity = 0.", at)) != std::string::npos; ++at)
    text.insert(text.find('\n', at) + 1, "haptics = { stiffness = 0.0 }\n");
  std::ofstream(*dir_ / "virtual.toml") << text;
  const SceneModel scene = LoadScene(ParseSceneFile(*dir_ / "virtual.toml"));
  ViewerOptions options;
  options.frames = 1000;
  options.hud = false;
  options.scale = 2;  // window pixels are half image pixels
  Viewer viewer(scene, options);
  EXPECT_THAT(viewer.status().mode, HasSubstr("virtual"));
  const Camera camera(scene.description.camera);
  ASSERT_TRUE(viewer.Step());
  const Eigen::Vector3d start = camera.Project(viewer.probe_pose().translation());

  // Drag to window point (40, 80) = image point (20, 40), at the probe's depth.
  viewer.DragHandTo(40, 80);
  for (int i = 0; i < 40; ++i) ASSERT_TRUE(viewer.Step());  // 2 s on the simulated clock
  const Eigen::Vector3d dragged = camera.Project(viewer.probe_pose().translation());
  EXPECT_NEAR(dragged.x(), 20.0, 1.0) << "from " << start.transpose();
  EXPECT_NEAR(dragged.y(), 40.0, 1.0) << "from " << start.transpose();
  EXPECT_NEAR(dragged.z(), start.z(), 0.5);

  viewer.MoveHandInDepth(-10.0);  // towards the eye
  for (int i = 0; i < 40; ++i) ASSERT_TRUE(viewer.Step());
  const Eigen::Vector3d nearer = camera.Project(viewer.probe_pose().translation());
  EXPECT_NEAR(nearer.z(), start.z() - 10.0, 0.5);
  EXPECT_NEAR(nearer.x(), 20.0, 1.0);
  int w = 0, h = 0;
  const std::vector<std::uint8_t> window = viewer.ReadFramebuffer(&w, &h);
  ASSERT_EQ(w, 128);
  // Each image pixel is 2 × 2 window pixels.
  const Image& image = viewer.frame_renderer().image();
  int worst = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(int(window[(std::size_t(y) * w + x) * 4 + c]) -
                                         int(LinearToSrgb8(image.pixel(x / 2, y / 2)[c]))));
  EXPECT_LE(worst, 1);
}

TEST_F(ViewerTest, ViewCommandWritesTheScreenshot) {
  const fs::path png = *dir_ / "cmd.png";
  EXPECT_EQ(
      ViewCommand({(*dir_ / "scene.toml").string(), "--frames", "2", "--screenshot", png.string()}),
      0);
  ASSERT_TRUE(fs::exists(png));
  const Image image = ReadImage(png);
  EXPECT_EQ(image.width, 64);
  EXPECT_EQ(image.height, 64 + kHudHeight);   // the heads-up display is on by default
  EXPECT_EQ(GlContext::contexts_alive(), 0);  // the rasterizer's context went with the viewer

  try {
    ViewCommand({(*dir_ / "scene.toml").string(), "--screenshot", png.string()});
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--screenshot"));
    EXPECT_THAT(e.what(), HasSubstr("--frames"));
  }
}

#else  // SUPERZ_HAS_VIEWER

TEST(ViewerTest, ViewCommandSaysNotCompiled) {
  try {
    ViewCommand({"any.toml"});
    ADD_FAILURE() << "no NotCompiledError";
  } catch (const NotCompiledError& e) {
    EXPECT_THAT(e.what(), HasSubstr("SUPERZ_WITH_VIEWER=OFF"));
  }
}

#endif  // SUPERZ_HAS_VIEWER

}  // namespace
}  // namespace superz
