#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/bench_replay.h"
#include "app/command_options.h"
#include "app/commands.h"
#include "app/output_paths.h"
#include "superz/base/check.h"
#include "superz/sim/scene.h"

namespace superz {
namespace {

constexpr const char* kDescription =
    R"(Frame-time regression check. Replays the scene's probe through the frame
renderer for N frames (default 120; the scene's trajectory spread over its whole length, the
fixed probe without a device, or the built-in probe swept across the volume when the scene has
none) and measures in one run: per-frame rasterize, merge and total time (median, p99), a
full-frame re-composite and a full re-cast (one thread; medians of 8 and 3, interleaved with
the frames so that a changing load hits all alike), their ratios to the per-frame total,
and deterministic work counters (pixels, segments, fragments, layers summed over the frames;
list statistics). Against a baseline: counters must match within --counter-tolerance (default
0.02, relative) and ratios must not fall below baseline x (1 - --ratio-tolerance) (default 0.5);
absolute times are never compared. Exits 1 on a regression, naming the metric, the value and
the baseline.)";

constexpr const char* kFooter =
    "OSMesa's llvmpipe rasterizes on the calling thread (LP_NUM_THREADS=0 unless set).";

}  // namespace

int BenchCommand(const Args& args) {
  CommandOptions cli("bench", kDescription, kFooter);
  std::string scene_file;
  std::vector<std::string> overrides;
  std::optional<std::string> baseline_file, machine, json_file;
  std::optional<long> frames;
  std::optional<double> counter_tolerance, ratio_tolerance;
  bool update_baseline = false;
  cli.AddScene(scene_file);
  cli.AddValue("--baseline", baseline_file, "FILE.json",
               "compare with this baseline (bench/baselines/default.json)");
  cli.AddSwitch("--update-baseline", update_baseline,
                "write the run's counters and ratios to --baseline instead");
  cli.AddInteger("--frames", frames, 2, 1000000, "N", "frames to render (default 120)");
  cli.AddOverrides(overrides);
  cli.AddNumber("--counter-tolerance", counter_tolerance, 0, 1, "X",
                "relative difference allowed in a counter (default 0.02)");
  cli.AddNumber("--ratio-tolerance", ratio_tolerance, 0, 1, "X",
                "fraction a ratio may fall below its baseline (default 0.5)");
  cli.AddValue("--machine", machine, "TEXT", "where the baseline was made, stored in it");
  cli.AddValue("--json", json_file, "FILE.json",
               "also write the run's times (median, p99, ...), ratios and counters");
  if (const auto status = cli.Parse(args)) return *status;
  if (update_baseline && !baseline_file)
    throw InputError("bench: --update-baseline needs --baseline FILE.json to write");
  BenchTolerances tolerances;
  tolerances.counters = counter_tolerance.value_or(tolerances.counters);
  tolerances.ratios = ratio_tolerance.value_or(tolerances.ratios);
  // Read the baseline first: a bad file fails before minutes of work.
  BenchBaseline baseline;
  const bool compare = baseline_file && !update_baseline;
  if (compare) baseline = ReadBaseline(*baseline_file);
  if (json_file) CheckWritableFile(*json_file, "--json");

  const SceneModel scene = LoadScene(ParseSceneFile(scene_file, overrides));
  BenchOptions options;
  options.frames = int(frames.value_or(options.frames));
  const BenchReplay result = RunBenchReplay(scene, options);
  std::fputs(FormatBenchTable(result, compare ? &baseline : nullptr, tolerances).c_str(), stdout);
  if (json_file) {
    WriteBenchJson(*json_file, result);
    std::printf("superz bench: wrote %s\n", json_file->c_str());
  }

  if (update_baseline) {
    WriteBaseline(*baseline_file, BaselineOf(result, machine.value_or("")));
    std::printf("superz bench: wrote the baseline %s\n", baseline_file->c_str());
    return 0;
  }
  if (!compare) return 0;
  const std::vector<BenchRegression> regressions = CompareToBaseline(result, baseline, tolerances);
  for (const BenchRegression& r : regressions)
    std::fprintf(stderr, "superz bench: %s\n", r.ToString().c_str());
  std::printf("superz bench: %s against %s\n", regressions.empty() ? "no regression" : "REGRESSION",
              baseline_file->c_str());
  return regressions.empty() ? 0 : 1;
}

}  // namespace superz
