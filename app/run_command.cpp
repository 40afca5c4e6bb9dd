#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "app/command_options.h"
#include "app/commands.h"
#include "app/interrupt.h"
#include "app/run_preview.h"
#include "superz/sim/run_folder.h"
#include "superz/sim/scene.h"
#include "superz/sim/simulation.h"

namespace superz {
namespace {

constexpr const char* kDescription =
    R"(Replays the scene's device (its trajectory) through the loop on a simulated clock and writes
under DIR: frames/frame_NNNNN.png (one per graphics frame), last_frame.png, frames.csv (per frame:
dirty rectangle, pixels, segments, fragments, rasterize/merge/total ms), haptics.csv (per haptic
step: device tip and its proxy, the contact, the lists' query at the tip, force and torque,
output force, the passivity controller's damping, timings) and summary.json (medians and p99s,
list statistics, contacts and yields, the passivity observer, every device counter by name).
For a person to look at, also preview.gif (every frame, looping, with a display: time, force
vector and magnitude, the material in contact, yield and saturation events, an arrow along the
force at the tip) and contact_sheet.png (12 evenly spaced frames with their displays, each
labelled with its time and force); the frames themselves stay pure composites. A scene's
[preview] side_camera adds a second view, from its own lists, right of each frame in both.
With an ffmpeg program on PATH, also preview.mp4 (the preview's frames as H.264, else MPEG-4).)";

constexpr const char* kFooter =
    R"(DIR must be new or empty. --force replaces an earlier run's outputs there: it removes the files
a run writes (frames/frame_NNNNN.png, frames.csv, haptics.csv, summary.json, last_frame.png,
preview.gif, contact_sheet.png, preview.mp4) and
refuses, removing nothing, a folder that holds anything else.

Ctrl-C (SIGINT) or SIGTERM finishes the frame in progress, writes the outputs so far with
"complete": false in summary.json (its "frames" say how many frame files exist) and exits 130 or
143; a second Ctrl-C ends it at once, leaving only temporary .superz-tmp-* files beside the
finished frames and no CSV or summary.)";

}  // namespace

int RunCommand(const Args& args) {
  CommandOptions cli("run", kDescription, kFooter);
  std::string scene_file, out_dir;
  std::vector<std::string> overrides;
  std::optional<double> duration;
  bool no_frames = false, no_preview = false, force = false;
  cli.AddScene(scene_file);
  cli.AddRequiredValue("--out", out_dir, "DIR", "the run's folder (made when missing)");
  cli.AddOverrides(overrides);
  cli.AddNumber("--duration", duration, 0, 1e6, "S",
                "simulated seconds to run, from the start (default: the scene's\n"
                "[sim] duration, else its trajectory's)");
  cli.AddSwitch("--no-frames", no_frames, "write no frames/frame_NNNNN.png");
  cli.AddSwitch("--no-preview", no_preview,
                "write none of preview.gif, contact_sheet.png and preview.mp4");
  cli.AddSwitch("--force", force, "replace an earlier run's outputs in DIR (see below)");
  if (const auto status = cli.Parse(args)) return *status;
  const SceneDescription description = ParseSceneFile(scene_file, overrides);
  RunOptions options;
  options.out_dir = out_dir;
  options.write_frames = !no_frames;
  options.duration = duration;
  PrepareRunFolder(options.out_dir, force, "--out");  // before the cast
  const SceneModel scene = LoadScene(description);
  Simulation simulation(scene);
  std::optional<RunPreview> preview;
  if (!no_preview) options.observer = &preview.emplace(simulation.runtime(), options.out_dir);
  const InterruptGuard interrupt;  // from here on a signal ends the run after its frame
  options.stop = interrupt.flag();
  const RunSummary s = simulation.Run(options);
  if (preview) {
    preview->Finish();  // the frames so far, also after an interrupt
    std::printf("superz run: %s (%zu frames with the display), %s\n",
                preview->preview_file().filename().c_str(), s.frames,
                preview->sheet_file().filename().c_str());
  }
  if (!s.complete) {
    std::fprintf(stderr,
                 "superz run: stopped by %s after %zu of %zu frames; %s holds them, with "
                 "\"complete\": false in summary.json\n",
                 SignalName(interrupt.signal()), s.frames, s.frames_planned,
                 options.out_dir.c_str());
    return interrupt.exit_status();
  }
  std::printf("superz run: built the lists in %.2f s; %zu frames, %zu haptic steps\n",
              s.build_seconds, s.frames, s.haptic_steps);
  std::printf(
      "superz run: frame total median %.3f ms, p99 %.3f ms (rasterize %.3f, merge %.3f); "
      "%.0f px per frame\n",
      s.frame_total_ms.median, s.frame_total_ms.p99, s.frame_rasterize_ms.median,
      s.frame_merge_ms.median, s.frame_pixels.median);
  std::printf(
      "superz run: haptic step median %.2f us, p99 %.2f us (queries median %.2f us); contact in "
      "%zu steps, %llu yields; passivity observer minimum %.4g N.mm, controller acted in %llu "
      "steps; device errors %llu, saturated %llu\n",
      s.haptic_step_us.median, s.haptic_step_us.p99, s.haptic_query_us.median, s.contact_steps,
      (unsigned long long)s.haptics.yields, s.passivity_min_energy,
      (unsigned long long)s.passivity_acted_steps, (unsigned long long)s.device_counters.errors(),
      (unsigned long long)s.device_counters.saturated);
  std::printf("superz run: wrote %s\n", options.out_dir.c_str());
  return 0;
}

}  // namespace superz
