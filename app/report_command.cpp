#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app/command_options.h"
#include "app/commands.h"
#include "app/report.h"
#include "superz/base/progress_line.h"
#include "superz/sim/scene.h"

namespace superz {
namespace {

constexpr const char* kDescription =
    R"(Error against run time (the paper's Figs. 29-32). For delta in 0, 0.1, ..., 1,
both criteria (linear, optical), both modes (paper, exact) and a global transparency t in
0.1, ..., 1 given to every material: builds the lists, composites (median of N runs, one thread)
and compares with the per-sample reference of the same mode. Writes under DIR: index.html (a
self-contained page: the Pareto view of error against composite time, list size and
reference/composite ratio against delta, the error surfaces over delta and t, sample pictures
and error maps, each with a caption), report.csv (one row per combination, columns documented in
summary.md), the figures as PNG, and summary.md with the target (exact mode, delta = 1: mean
opacity error <= 0.01 for every t) marked PASS/FAIL.)";

}  // namespace

int ReportCommand(const Args& args) {
  CommandOptions cli("report", kDescription);
  std::string scene_file, out_dir;
  std::vector<std::string> overrides;
  std::optional<std::string> machine;
  std::optional<long> repeats;
  bool quick = false;
  cli.AddScene(scene_file);
  cli.AddRequiredValue("--out", out_dir, "DIR", "the report's folder (made when missing)");
  cli.AddOverrides(overrides);
  cli.AddSwitch("--quick", quick, "a small sweep for tests: delta in {0, 0.5, 1}, t in {0.5, 1}");
  cli.AddInteger("--repeats", repeats, 1, 1000, "N",
                 "composites timed per combination (default 3)");
  cli.AddValue("--machine", machine, "TEXT",
               "where it ran, for the summary (default: \"N hardware threads\")");
  if (const auto status = cli.Parse(args)) return *status;
  const SceneModel scene = LoadScene(ParseSceneFile(scene_file, overrides));
  ReportOptions options;
  options.quick = quick;
  options.composite_repeats = int(repeats.value_or(3));
  std::unique_ptr<ProgressLine> line;
  options.progress = [&](int done, int total, const std::string& next) {
    if (!line) line = std::make_unique<ProgressLine>("report", total, "steps");
    line->Update(done, next);
  };
  const std::string machine_text =
      machine.value_or(std::to_string(std::thread::hardware_concurrency()) + " hardware threads");
  const ReportResult result = RunReport(scene, options);
  line.reset();
  const std::vector<ReportRow>& rows = result.rows;
  WriteReport(out_dir, scene, result, machine_text);

  std::printf(
      "superz report: %zu combinations; exact mode at delta = %g (targets: mean opacity "
      "error <= %g, mean colour error <= %g):\n",
      rows.size(), ReportDeltas(options).back(), kExactDeltaOneTarget, kExactColourTarget);
  bool pass = true;
  for (const ReportRow& r : rows) {
    if (r.mode != CompositeMode::kExact || r.delta != ReportDeltas(options).back()) continue;
    const bool ok = MeetsExactTargets(r);
    pass = pass && ok;
    std::printf("  %-7s t=%-4g opacity mean %.5f max %.4f, colour mean %.5f  %s\n",
                ToString(r.criterion).c_str(), r.transparency, r.errors.mean_opacity,
                r.errors.max_opacity, r.errors.mean_color, ok ? "PASS" : "FAIL");
  }
  std::printf("superz report: target %s; wrote %s\n", pass ? "PASS" : "FAIL", out_dir.c_str());
  return 0;
}

}  // namespace superz
