#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "app/command_options.h"
#include "app/commands.h"
#include "app/viewer.h"
#include "superz/base/check.h"
#include "superz/sim/scene.h"

namespace superz {
namespace {

constexpr const char* kDescription =
    R"(Opens a window showing the scene's super-z composite with the probe merged, the probe driven by
the scene's device: a trajectory replays on the wall clock; a virtual device's hand follows the
mouse (drag with the left button: move in the image plane at the probe's depth; scroll: depth).
A heads-up display below the frame shows the time, the force vector and its magnitude, the
material in contact and the events (yield, saturation), with an arrow along the force at the
probe's tip: the display of `superz run`'s preview.
Keys: 1..9 select a material, +/- change its transparency (re-composite only), h toggles the
heads-up display, space pauses, r restarts, Esc or q quits. The title bar shows the mode and frame
times.)";

constexpr const char* kFooter =
    "Headless: xvfb-run -a superz view scenes/default.toml --frames 30 --screenshot v.png";

}  // namespace

int ViewCommand(const Args& args) {
  CommandOptions cli("view", kDescription, kFooter);
  std::string scene_file;
  std::vector<std::string> overrides;
  std::optional<long> frames, scale;
  std::optional<std::string> screenshot;
  cli.AddScene(scene_file);
  cli.AddOverrides(overrides);
  cli.AddInteger("--scale", scale, 1, 64, "N",
                 "window pixels per image pixel (default: 1 headless, else the\n"
                 "window ≥ 512)");
  cli.AddInteger("--frames", frames, 1, 100000000, "N",
                 "stop after N frames, on the simulated clock (frame i at\n"
                 "i / sim.frame_rate)");
  cli.AddValue("--screenshot", screenshot, "FILE.png",
               "after the last frame, write the window's framebuffer as PNG (with\n"
               "--frames, the window is at 1 window pixel per image pixel unless\n"
               "--scale says; the heads-up display's strip below the frame makes it\n"
               "50 pixels taller)");
  if (const auto status = cli.Parse(args)) return *status;
  Viewer::RequireCompiled();  // before the scene's (long) load
  ViewerOptions options;
  options.frames = frames.value_or(0);
  if (screenshot) options.screenshot = *screenshot;
  options.scale = int(scale.value_or(0));
  if (!options.screenshot.empty() && options.frames == 0)
    throw InputError("--screenshot " + options.screenshot.string() +
                     ": needs --frames N (how many frames to render before it)");
  const SceneModel scene = LoadScene(ParseSceneFile(scene_file, overrides));
  Viewer viewer(scene, options);
  const int status = viewer.Run();
  std::printf("superz view: %s\n", viewer.StatusLine().c_str());
  std::printf("superz view: %ld frames, mean after the first: %.3f ms render, %.3f ms total\n",
              viewer.status().frame, viewer.status().mean_frame_ms, viewer.status().mean_loop_ms);
  if (!options.screenshot.empty())
    std::printf("superz view: wrote %s\n", options.screenshot.c_str());
  return status;
}

}  // namespace superz
