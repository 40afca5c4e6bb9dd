#pragma once
// Frame-time regression check (DESIGN.md §10, `superz bench`): replays the scene's probe through
// the FrameRenderer and measures, in one run, the per-frame (dirty rectangle) times, a full-frame
// re-composite and a full re-cast. A baseline keeps deterministic work counters and ratios of
// times measured in the same run — never absolute times, which depend on the machine.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "superz/render/list_statistics.h"
#include "superz/sim/percentiles.h"
#include "superz/sim/scene.h"

namespace superz {

struct BenchOptions {
  int frames = 120;  // frames rendered (the first is the full frame)
  // The full re-composites and re-casts are spread over the replay (interleaved with the frames)
  // so that a shared machine's changing load affects them and the frames alike.
  int composite_repeats = 8;  // full re-composite time = median of this many
  int recast_repeats = 3;  // full re-cast time = median of this many (the first builds the lists)
  int build_threads = 1;   // threads of the timed full re-cast; 1 matches the frame path
};

/** Where the probe goes in the benchmark. */
enum class BenchProbePath {
  kTrajectory,  // the scene's device trajectory, frames spread evenly over its whole length
  kFixed,       // the scene's probe at its pose (no device): the same rectangle every frame
  kSweep,       // no probe in the scene: the built-in probe swept across the volume's centre
};
std::string ToString(BenchProbePath path);

struct BenchReplay {
  std::string scene;  // file name
  int width = 0, height = 0;
  int frames = 0;
  int build_threads = 0;  // of the timed full re-cast
  BenchProbePath probe_path = BenchProbePath::kTrajectory;
  Percentiles rasterize_ms, merge_ms, total_ms;  // per frame, frames 1..N-1 (dirty rectangles)
  double full_composite_ms = 0;                  // whole image, one thread, median
  double full_recast_ms = 0;                     // Build of every material, build_threads, median
  ListStatistics lists;
  /** Deterministic work: frames, width, height, pixels, segments, fragments, layers (summed over
   * every frame) and the list statistics (list_segments, list_covered_pixels, list_max_segments,
   * list_bytes). */
  std::map<std::string, double> counters;
  /** full_recast_over_frame = full_recast_ms / total_ms.median, full_composite_over_frame =
   * full_composite_ms / total_ms.median. */
  std::map<std::string, double> ratios;
};

/** Builds the lists (timed: the full re-cast), renders the frames, times the full re-composite.
 * Throws InputError for frames < 2; NotCompiledError without OSMesa. */
BenchReplay RunBenchReplay(const SceneModel& scene, const BenchOptions& options = {});

/** What a baseline file holds (bench/baselines/NAME.json). times_ms is for information only. */
struct BenchBaseline {
  std::string scene;
  std::string machine;
  std::map<std::string, double> counters, ratios, times_ms;
};

BenchBaseline BaselineOf(const BenchReplay& result, const std::string& machine);
/** Throws InputError when the file cannot be written. */
void WriteBaseline(const std::filesystem::path& file, const BenchBaseline& baseline);
/** Throws InputError naming the file for a missing file, bad JSON, or a missing or non-numeric
 * field (counters and ratios objects are required). */
BenchBaseline ReadBaseline(const std::filesystem::path& file);

struct BenchTolerances {
  double counters = 0.02;  // relative: |value − baseline| <= counters × |baseline|
  double ratios = 0.5;     // value >= baseline × (1 − ratios); the machine is noisy
};

struct BenchRegression {
  std::string metric;  // "counters.pixels", "ratios.full_recast_over_frame"
  double value = 0, baseline = 0;
  std::string rule;  // what was expected, e.g. "within 2% of the baseline"
  std::string ToString() const;
};

/** Every metric of the baseline that the result misses, differs in (counters) or falls below
 * (ratios); a metric missing from the result is a regression with value NaN. Frames must match
 * exactly. */
std::vector<BenchRegression> CompareToBaseline(const BenchReplay& result,
                                               const BenchBaseline& baseline,
                                               const BenchTolerances& tolerances = {});

/** The run as JSON (`superz bench --json`): scene, width, height, frames, probe_path,
 * full_recast_threads, times_ms {frame_rasterize, frame_merge, frame_total: {count, mean, median,
 * p99, max}; full_composite, full_recast}, ratios and counters as in the baseline. Throws
 * InputError naming the file when it cannot be written. */
void WriteBenchJson(const std::filesystem::path& file, const BenchReplay& result);

/** A text table of times, ratios and counters, with the baseline's values when given. */
std::string FormatBenchTable(const BenchReplay& result, const BenchBaseline* baseline,
                             const BenchTolerances& tolerances = {});

}  // namespace superz
