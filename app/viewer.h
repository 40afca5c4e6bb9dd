#pragma once
// `superz view` (DESIGN.md §11): a GLFW window showing the super-z composite with the probe merged.
// The FrameRenderer makes a CPU image every frame; the window shows it as a texture on a
// full-window quad, with the heads-up display of `run`'s preview (run_hud.h: time, force, contact,
// events, an arrow at the tip) drawn below and on it by the same code. The probe follows the
// scene's device: a trajectory replays on the clock, a virtual device's hand target follows the
// mouse. The window's GL is called only through glfwGetProcAddress pointers, never libOSMesa's
// exported gl* symbols (DESIGN.md §6).
//
//   Viewer viewer(scene, {});   // opens the window, builds the lists
//   return viewer.Run();        // until Esc/q or the window closes
//
// Headless (Xvfb): ViewerOptions{.frames = 30, .screenshot = "v.png"} renders 30 frames on the
// simulated clock (1/frame_rate a frame) and writes the window's framebuffer.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/run_hud.h"
#include "superz/render/frame_renderer.h"
#include "superz/sim/scene.h"

namespace superz {

struct ViewerOptions {
  long frames = 0;                   // > 0: stop after this many frames, on the simulated clock
  std::filesystem::path screenshot;  // .png written after the last frame (empty: none)
  int scale = 0;                     // window pixels per image pixel; 0: 1 with frames > 0, else
                                     // the smallest that makes the window ≥ 512 px
  bool visible = true;               // false: a hidden window (reading it back is then driver
                                     // dependent; Xvfb needs no hiding)
  bool hud = true;                   // the heads-up display of `run`'s preview (run_hud.h) below
                                     // the frame, the arrow at the tip; the h key toggles it
};

/** What the window shows and how the probe moves; the keys change it. */
struct ViewerStatus {
  long frame = 0;   // frames rendered
  double time = 0;  // s on the viewer's clock (the replay's time)
  bool paused = false;
  int material = 0;          // selected material (index into the scene's materials)
  double frame_ms = 0;       // the last frame: FrameRenderer time
  double loop_ms = 0;        // the last frame: everything (haptic steps, render, upload, swap)
  double mean_frame_ms = 0;  // means over the frames after the first (full) one
  double mean_loop_ms = 0;
  std::string mode;  // "trajectory", "virtual (mouse)", "null", "fixed probe", "no probe"
};

class Viewer {
 public:
  /** Opens the window (throws std::runtime_error when GLFW or the display fails), builds the
   * super-z lists, the frame renderer and the scene's device. Throws NotCompiledError when
   * superz was built without the viewer. */
  Viewer(const SceneModel& scene, const ViewerOptions& options);
  ~Viewer();
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;

  /** Throws NotCompiledError when superz was built without the viewer; otherwise nothing. */
  static void RequireCompiled();

  /** Steps until the window closes, Esc/q, or options.frames; then writes the screenshot.
   * Returns the exit status (0). */
  int Run();
  /** One frame: events, haptic steps up to the clock, render, upload, draw, swap. Returns false
   * once the viewer should stop (closed, quit, or options.frames reached). */
  bool Step();

  // What the keys do (1..9, +/-, space, r), callable directly.
  void SelectMaterial(int index);         // ignored outside the scene's materials
  void ChangeTransparency(double delta);  // the selected material's t, clamped to [0, 1]
  void TogglePause();
  void ToggleHud();  // h: the heads-up display on or off (the window keeps its size)
  void Restart();    // the replay (or the virtual hand) back to its start
  /** Virtual device: the hand target at window point (x, y) (window pixels, row 0 at the top)
   * at the target's current depth; `depth_mm` moves it along the view direction. */
  void DragHandTo(double x, double y);
  void MoveHandInDepth(double depth_mm);

  /** The window's framebuffer as drawn now (glReadPixels through the window's context): 8-bit
   * RGBA, row 0 at the top, *width × *height. */
  std::vector<std::uint8_t> ReadFramebuffer(int* width, int* height);
  /** Writes ReadFramebuffer() as a PNG. Throws InputError for an unwritable file. */
  void WriteScreenshot(const std::filesystem::path& path);

  const FrameRenderer& frame_renderer() const;
  /** The probe's pose X_WP now (mm, W; the tip at the origin, the shaft along +z). */
  Eigen::Isometry3d probe_pose() const;
  const ViewerStatus& status() const;
  /** The title bar line: frame time and mode. */
  std::string StatusLine() const;
  double transparency(int material) const;
  bool hud_shown() const;
  /** What the heads-up display showed last (default while it is off). */
  const FrameHud& hud() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace superz
