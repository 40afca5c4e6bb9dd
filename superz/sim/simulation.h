#pragma once
// The loop (DESIGN.md §8): a haptic step at haptic_rate (device pose → probe pose → contact
// queries on the super-z lists and on the volume → force → device) and a graphics frame at
// frame_rate (rasterize the probe, re-composite its dirty rectangle), on a simulated clock so a
// replay is bit-reproducible. Only what the scene has is built: no device, no haptic loop; no
// probe, no GL context.

#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "superz/devices/haptic_device.h"
#include "superz/render/camera.h"
#include "superz/render/frame_renderer.h"
#include "superz/render/superz_buffer.h"
#include "superz/sim/haptic_step.h"
#include "superz/sim/percentiles.h"
#include "superz/sim/scene.h"

namespace superz {

struct RunOptions {
  std::filesystem::path out_dir;   // frames/, frames.csv, haptics.csv, summary.json
  bool write_frames = true;        // PNG per frame
  std::optional<double> duration;  // s; overrides the scene's
};

struct RunSummary {
  double build_seconds = 0;
  std::size_t frames = 0;
  std::size_t haptic_steps = 0;
  Percentiles frame_total_ms, frame_rasterize_ms, frame_merge_ms, frame_pixels;
  Percentiles haptic_step_us;     // the whole step
  Percentiles haptic_query_us;    // the proxies' queries and motion alone
  std::size_t contact_steps = 0;  // steps with a contact sphere in contact
  HapticTotals haptics;
  double passivity_min_energy = 0;  // N·mm, the observer's minimum
  std::uint64_t passivity_acted_steps = 0;
  DeviceCounters device_counters;
};

class Simulation {
 public:
  /** Builds the super-z buffer, and the frame renderer and device the scene asks for. */
  explicit Simulation(const SceneModel& scene);
  ~Simulation();

  /** Runs to the end of the duration (the trajectory's length by default) and writes the outputs
   * under options.out_dir. */
  RunSummary Run(const RunOptions& options);

  const SuperZBuffer& buffer() const { return buffer_; }
  const FrameRenderer& frames() const { return *frames_; }
  bool has_device() const { return device_ != nullptr; }

 private:
  const SceneModel& scene_;
  Camera camera_;
  std::vector<RenderMaterial> materials_;
  SuperZBuffer buffer_;
  double build_seconds_ = 0;
  std::unique_ptr<FrameRenderer> frames_;
  std::unique_ptr<HapticDevice> device_;  // null: no haptic loop
  double default_duration_ = 0;
};

}  // namespace superz
