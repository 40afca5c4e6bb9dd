// Loads a scene, plugs its own HapticDevice into a superz SimState and runs its own servo loop,
// printing the forces. The device is a stylus held by a hand that pushes it with a constant force
// from outside the volume towards its centre, along the camera's view direction: it falls onto the
// first surface and comes to rest where the scene pushes back as hard as the hand pushes.
//   custom_device SCENE.toml [KEY=VALUE ...]      (the scene's --set overrides)
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <superz/devices/device_spec.h>
#include <superz/devices/force_safety.h>
#include <superz/devices/haptic_device.h>
#include <superz/render/camera.h>
#include <superz/sim/haptic_step.h>
#include <superz/sim/scene.h>
#include <superz/sim/scene_runtime.h>
#include <superz/sim/sim_state.h>

namespace {

// A point mass m (the device preset's) pushed by the hand's force and the force superz commands,
// with viscous damping b: m·dv/dt = f_hand + f_W − b·v, one semi-implicit Euler step per tick.
// Velocities come from the base class's finite difference (DoStep returns false).
class PushedStylus final : public superz::HapticDevice {
 public:
  PushedStylus(const superz::DevicePreset& preset, const Eigen::Vector3d& start,
               const Eigen::Vector3d& hand_force)
      : HapticDevice(preset.spec, superz::SafetyLimits::FromPreset(preset)),
        mass_(preset.mass * superz::kKilogram),
        start_(start),
        hand_force_(hand_force) {}

 protected:
  void DoOpen(superz::DeviceState* state) override {
    v_.setZero();
    state->p_WD = start_;
  }
  bool DoStep(double T, const Eigen::Vector3d& f_W, const Eigen::Vector3d& tau_W,
              superz::DeviceState* state, superz::DeviceCounters* counters) override {
    v_ += T / mass_ * (hand_force_ + f_W - kDamping * v_);
    state->p_WD += T * v_;
    return false;
  }

 private:
  static constexpr double kDamping = 0.01;       // N·s/mm (10 N·s/m: the hand's grip)
  double mass_;                                  // N·s²/mm
  Eigen::Vector3d start_;                        // mm, W
  Eigen::Vector3d hand_force_;                   // N, W
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero();  // mm/s, W
};

}  // namespace

int main(int argc, char** argv) try {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENE.toml [KEY=VALUE ...]\n", argv[0]);
    return 2;
  }
  const std::vector<std::string> overrides(argv + 2, argv + argc);
  const superz::SceneModel scene = superz::LoadScene(superz::ParseSceneFile(argv[1], overrides));

  // What the scene builds once: the camera, the materials and their super-z lists, and the lists'
  // contact runs, built whatever the scene's [device] says since the device is ours.
  const superz::SceneRuntime runtime(scene, {.haptics = superz::RuntimeHaptics::kAlways});
  const superz::Camera& camera = runtime.camera();
  std::printf("lists built in %.2f s (%d x %d pixels, %zu materials)\n",
              runtime.build_stats().seconds, camera.width(), camera.height(),
              runtime.materials().size());

  // Our device, with the scene's device preset (a Touch when the scene names none).
  const superz::DevicePreset preset = superz::ParseDevicePreset(
      scene.description.device ? scene.description.device->preset : "touch");
  const double kHandForce = 1.0;  // N
  const Eigen::Vector3d start =
      scene.bounds.center() - 0.75 * scene.bounds.diagonal().norm() * camera.forward();
  auto owned = std::make_unique<PushedStylus>(preset, start, kHandForce * camera.forward());
  const PushedStylus& stylus = *owned;
  // What a run changes: the proxies on the lists, the device (opened here), the clocks.
  superz::SimState state(runtime, std::move(owned));

  // Our own servo loop: 2 s at 1 kHz on the simulated clock, a haptic step each tick.
  const double T = state.haptic_period();
  const long kSteps = std::lround(2.0 / T);
  double max_force = 0;
  long contact_steps = 0;
  std::printf("%8s %10s %10s %10s %9s %9s %9s\n", "t_s", "x_mm", "y_mm", "z_mm", "fx_N", "fy_N",
              "fz_N");
  for (long step = 0; step < kSteps; ++step)
    state.StepHapticsUntil(step * T, [&](const superz::HapticRecord& r) {
      max_force = std::max(max_force, r.f_out_W.norm());
      if (r.spheres_in_contact > 0) ++contact_steps;
      if (step % 100 == 0)
        std::printf("%8.3f %10.3f %10.3f %10.3f %9.4f %9.4f %9.4f\n", r.t, r.p_WT.x(), r.p_WT.y(),
                    r.p_WT.z(), r.f_out_W.x(), r.f_out_W.y(), r.f_out_W.z());
    });
  const double rest_force = stylus.output_force().norm();
  std::printf(
      "steps in contact: %ld of %ld, largest force output: %.4f N, at rest: %.4f N "
      "(the hand pushes %.1f N)\n",
      contact_steps, kSteps, max_force, rest_force, kHandForce);
  if (contact_steps == 0 || !(max_force > 0)) {
    std::fprintf(stderr, "custom_device: the stylus never touched the scene\n");
    return 1;
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "custom_device: %s\n", e.what());
  return 1;
}
