#include <cstdio>
#include <optional>

#include "app/command_line.h"
#include "app/commands.h"
#include "app/interrupt.h"
#include "app/run_preview.h"
#include "superz/sim/run_folder.h"
#include "superz/sim/scene.h"
#include "superz/sim/simulation.h"

namespace superz {
namespace {

constexpr const char* kUsage =
    R"(usage: superz run SCENE --out DIR [--set KEY=VALUE]... [--duration S]
                  [--no-frames] [--no-preview] [--force]

Replays the scene's device (its trajectory) through the loop on a simulated clock and writes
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
With an ffmpeg program on PATH, also preview.mp4 (the preview's frames as H.264, else MPEG-4).
  --no-preview       write none of preview.gif, contact_sheet.png and preview.mp4

DIR must be new or empty. --force replaces an earlier run's outputs there: it removes the files
a run writes (frames/frame_NNNNN.png, frames.csv, haptics.csv, summary.json, last_frame.png,
preview.gif, contact_sheet.png, preview.mp4) and
refuses, removing nothing, a folder that holds anything else.

Ctrl-C (SIGINT) or SIGTERM finishes the frame in progress, writes the outputs so far with
"complete": false in summary.json (its "frames" say how many frame files exist) and exits 130 or
143; a second Ctrl-C ends it at once, leaving only temporary .superz-tmp-* files beside the
finished frames and no CSV or summary.
)";

}  // namespace

int RunCommand(const Args& args) {
  if (WantsHelp(args, kUsage)) return 0;
  const CommandLine cl(args, {"--out", "--set", "--duration"},
                       {"--no-frames", "--no-preview", "--force"});
  if (cl.positionals().size() != 1 || !cl.Value("--out")) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const SceneDescription description = ParseSceneFile(cl.positionals()[0], cl.Values("--set"));
  RunOptions options;
  options.out_dir = *cl.Value("--out");
  options.write_frames = !cl.Switch("--no-frames");
  options.duration = cl.Number("--duration", 0, 1e6);
  PrepareRunFolder(options.out_dir, cl.Switch("--force"), "--out");  // before the cast
  const SceneModel scene = LoadScene(description);
  Simulation simulation(scene);
  std::optional<RunPreview> preview;
  if (!cl.Switch("--no-preview"))
    options.observer = &preview.emplace(simulation.runtime(), options.out_dir);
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
