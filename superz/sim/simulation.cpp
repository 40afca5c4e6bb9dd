#include "superz/sim/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "superz/base/progress_line.h"
#include "superz/sim/sim_state.h"

namespace superz {

Simulation::Simulation(const SceneModel& scene)
    : runtime_(scene, {.build = {.progress = CastProgress()}}) {}

RunSummary Simulation::Run(const RunOptions& options) const {
  const SimSettings& sim = runtime_.scene().description.sim;
  SimState state(runtime_);
  RunOutputs outputs(runtime_, options.out_dir, options.write_frames);

  const double duration =
      options.duration.value_or(sim.duration.value_or(state.trajectory_duration()));
  const double frame_period = 1.0 / sim.frame_rate;
  const long steps = long(std::llround(duration * sim.haptic_rate));
  const long num_frames = std::max(1L, long(std::floor(duration / frame_period + 1e-9)) + 1);
  RunObserver* observer = options.observer;
  if (observer) observer->Start(num_frames, frame_period);
  const auto record = [&](const HapticRecord& r) {
    outputs.AddHapticStep(r, *runtime_.contact());
    if (observer) observer->HapticStep(r);
  };
  bool stopped = false;
  ProgressLine line("run", double(num_frames), "frames");
  char detail[48];
  for (long frame = 0; frame < num_frames && !stopped; ++frame) {
    const double t_frame = frame * frame_period;
    std::snprintf(detail, sizeof detail, "t = %.2f of %.2f s", t_frame, duration);
    line.Update(double(frame), detail);
    state.StepHapticsUntil(t_frame, record, steps);
    const FrameStats& s = state.RenderFrame();
    outputs.AddFrame(frame, t_frame, s, state.frame_renderer().image());
    if (observer)
      observer->Frame(frame, t_frame, state.frame_renderer().image(), state.ProbePose(),
                      state.device() ? &state.device()->counters() : nullptr);
    stopped = options.stop && *options.stop != 0 && frame + 1 < num_frames;
  }
  if (stopped)
    line.Stop("interrupted");
  else
    line.Finish();
  return outputs.Finish(state, !stopped, std::size_t(num_frames));
}

}  // namespace superz
