#include "superz/sim/sim_state.h"

#include <cmath>
#include <stdexcept>

namespace superz {

SimState::SimState(const SceneRuntime& runtime, const HapticOptions& haptics)
    : runtime_(&runtime), haptics_(haptics) {
  MakeFrameRendererAndClocks();
  Start(runtime.MakeDevice(&trajectory_duration_));
}

SimState::SimState(const SceneRuntime& runtime, std::unique_ptr<HapticDevice> device,
                   const HapticOptions& haptics)
    : runtime_(&runtime), haptics_(haptics), own_device_(true) {
  if (!device) throw std::invalid_argument("SimState: the device is null");
  if (!runtime.has_haptics())
    throw std::invalid_argument(
        "SimState: a device needs a runtime with contact runs (RuntimeHaptics::kAlways)");
  MakeFrameRendererAndClocks();
  Start(std::move(device));
}

SimState::~SimState() {
  if (device_) device_->Close();
}

void SimState::MakeFrameRendererAndClocks() {
  frame_renderer_ =
      std::make_unique<FrameRenderer>(runtime_->camera(), runtime_->settings(), runtime_->buffer(),
                                      runtime_->looks(), runtime_->objects());
  const SimSettings& sim = runtime_->scene().description.sim;
  period_ = 1.0 / sim.haptic_rate;
  if (sim.stall_duration > 0) {
    stall_step_ = long(std::llround(sim.stall_at / period_));
    stall_ticks_ = long(std::ceil(sim.stall_duration / period_ - 1e-9));
  }
}

void SimState::Start(std::unique_ptr<HapticDevice> device) {
  if (device_) device_->Close();
  device_ = std::move(device);
  haptic_steps_ = 0;
  if (!device_) return;
  device_->Open();
  if (!stepper_)
    stepper_ = std::make_unique<HapticStepper>(runtime_->scene(), runtime_->contact(),
                                               runtime_->materials(), runtime_->buffer(),
                                               device_->spec(), haptics_);
  stepper_->Reset(*device_);
}

void SimState::Restart() {
  if (!own_device_) return Start(runtime_->MakeDevice(&trajectory_duration_));
  haptic_steps_ = 0;  // the caller's device stays open where it is
  stepper_->Reset(*device_);
}

void SimState::StepHapticsUntil(double t, const std::function<void(const HapticRecord&)>& on_step,
                                long step_limit) {
  if (!device_) return;
  for (; haptic_steps_ < step_limit && double(haptic_steps_) * period_ < t + 1e-12;
       ++haptic_steps_) {
    // A stall holds up every step until it is over (a 3 ms stall misses three 1 ms ticks).
    const long held = haptic_steps_ - stall_step_;
    const double stall = stall_step_ >= 0 && held >= 0 && held < stall_ticks_
                             ? double(stall_ticks_ - held) * period_
                             : 0.0;
    const HapticRecord r =
        stepper_->Step(*device_, double(haptic_steps_) * period_, period_, stall);
    if (on_step) on_step(r);
  }
}

const FrameStats& SimState::RenderFrame() {
  return frame_renderer_->num_moving() > 0 ? frame_renderer_->RenderFrame(ProbePose())
                                           : frame_renderer_->RenderFrame();
}

}  // namespace superz
