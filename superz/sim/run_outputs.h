#pragma once
// The files a run writes into its folder (DESIGN.md §10), apart from the loop that feeds them:
//   frames.csv     a row per graphics frame (dirty rectangle, counts, rasterize/merge/total ms)
//   haptics.csv    a row per haptic step (pose, proxy, contact, forces, timings) with the lists'
//                  own answer at the tip against the scene's contact ground truth
//   frames/        frame_NNNNN.png per frame (optional), last_frame.png beside
//   summary.json   percentiles of it all, list sizes, ground truth errors, device counters, and
//                  every warning's key, first message and count; "complete" false when the run
//                  was stopped early (its "frames" say which frame files exist)
// Every file goes through OutputFile (base/output_file.h): the CSVs grow under temporary names
// and take their final names in Finish(), summary.json last, so a killed run leaves nothing
// under a final name that looks complete.
// The tip's list query and its ground truth are measured here, off the haptic clock.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "superz/base/output_file.h"
#include "superz/base/warnings.h"
#include "superz/devices/haptic_device.h"
#include "superz/render/frame_renderer.h"
#include "superz/sim/contact_ground_truth.h"
#include "superz/sim/haptic_step.h"
#include "superz/sim/percentiles.h"
#include "superz/sim/scene_runtime.h"

namespace superz {

class SimState;

struct RunSummary {
  double build_seconds = 0;
  bool complete = true;    // false: stopped before the end (interrupted)
  std::size_t frames = 0;  // frames written: frame_00000.png … frame_(frames-1).png
  std::size_t frames_planned = 0;
  std::size_t haptic_steps = 0;
  Percentiles frame_total_ms, frame_rasterize_ms, frame_merge_ms, frame_pixels;
  Percentiles haptic_step_us;     // the whole step
  Percentiles haptic_query_us;    // the proxies' queries and motion alone
  std::size_t contact_steps = 0;  // steps with a contact sphere in contact
  HapticTotals haptics;
  double passivity_min_energy = 0;  // N·mm, the observer's minimum
  std::uint64_t passivity_acted_steps = 0;
  DeviceCounters device_counters;
  /** The warning channel's keys and counts when the run ended (loading the scene included). */
  std::vector<WarningCount> warnings;
};

class RunOutputs {
 public:
  /** Creates out_dir (and out_dir/frames when `write_frames`) and opens both CSV files (under
   * temporary names) with their headers. Throws InputError naming the folder when it cannot. */
  RunOutputs(const SceneRuntime& runtime, const std::filesystem::path& out_dir, bool write_frames);

  /** One haptic step's row; `contact` answers the tip query the row reports. */
  void AddHapticStep(const HapticRecord& r, const ListContact& contact);
  /** One frame's row (and its PNG when writing frames). */
  void AddFrame(long frame, double t, const FrameStats& s, const Image& image);
  /** Gives both CSVs their final names, then writes last_frame.png and summary.json, from the
   * state as the run left it; `complete` false marks a run stopped after `frames_` of
   * `frames_planned` frames. Returns the summary. */
  RunSummary Finish(const SimState& state, bool complete, std::size_t frames_planned);

 private:
  const SceneRuntime& runtime_;
  std::filesystem::path out_dir_;
  bool write_frames_;
  std::optional<OutputFile> frames_csv_, haptics_csv_;
  ContactGroundTruth truth_;
  ContactErrorLog errors_;
  std::vector<std::uint8_t> every_material_;  // (num materials) the tip query sees all
  std::vector<double> total_ms_, rasterize_ms_, merge_ms_, pixels_, step_us_, query_us_;
  std::size_t frames_ = 0, haptic_steps_ = 0, contact_steps_ = 0;
};

}  // namespace superz
