#pragma once
// The loop (DESIGN.md §8): a haptic step at haptic_rate (device pose → probe pose → contact
// queries on the super-z lists and on the volume → force → device) and a graphics frame at
// frame_rate (rasterize the probe, re-composite its dirty rectangle), on a simulated clock so a
// replay is bit-reproducible. What the scene builds once is a SceneRuntime; each run is a fresh
// SimState on it, written out by RunOutputs. Only what the scene has is built: no device, no
// haptic loop; no probe, no GL context.

#include <csignal>
#include <filesystem>
#include <optional>

#include "superz/sim/run_observer.h"
#include "superz/sim/run_outputs.h"
#include "superz/sim/scene.h"
#include "superz/sim/scene_runtime.h"

namespace superz {

struct RunOptions {
  std::filesystem::path out_dir;    // frames/, frames.csv, haptics.csv, summary.json
  bool write_frames = true;         // PNG per frame
  std::optional<double> duration;   // s; overrides the scene's
  RunObserver* observer = nullptr;  // also sees every step and frame (not owned; may be null)
  /** When set, non-zero (from a signal handler) ends the run after the frame in progress: the
   * outputs hold the frames so far and the summary says "complete": false. */
  const volatile std::sig_atomic_t* stop = nullptr;
};

class Simulation {
 public:
  /** Casts the super-z lists (progress on stderr) and builds the contact runs when the scene
   * has a device. `scene` must outlive the simulation. */
  explicit Simulation(const SceneModel& scene);

  /** Runs from the start to the end of the duration (the scene's [sim] duration, else the
   * trajectory's length), or until *options.stop, and writes the outputs under
   * options.out_dir. */
  RunSummary Run(const RunOptions& options) const;

  const SceneRuntime& runtime() const { return runtime_; }

 private:
  SceneRuntime runtime_;
};

}  // namespace superz
