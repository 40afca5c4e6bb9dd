#include "devices/device_spec.h"

#include "geometry/check.h"

namespace superz {
namespace {

// Safety limits common to the presets: velocity above which a device API refuses forces (the
// fast sweep trajectory stays well below it) and the largest force jump allowed in one tick.
constexpr double kDefaultMaxVelocity = 2000.0;  // mm/s
constexpr double kDefaultForceStepFraction = 0.5;

DevicePreset Make(const char* name, double max_force, double max_continuous_force,
                  double max_stiffness, double damping_ns_per_m, double workspace_radius,
                  double mass_kg, double encoder_resolution) {
  DevicePreset preset;
  preset.spec.name = name;
  preset.spec.max_force = max_force;
  preset.spec.max_continuous_force = max_continuous_force;
  preset.spec.max_torque = 0;  // all three presets are 3-DoF output devices
  preset.spec.max_stiffness = max_stiffness;
  preset.spec.damping = damping_ns_per_m * kNewtonSecondPerMetre;
  preset.spec.workspace_radius = workspace_radius;
  preset.mass = mass_kg;
  preset.encoder_resolution = encoder_resolution;
  preset.max_velocity = kDefaultMaxVelocity;
  preset.max_force_step = kDefaultForceStepFraction * max_force;
  return preset;
}

}  // namespace

// Continuous forces: Touch 0.88 N (vendor), omega.3 12 N (vendor), Falcon 4 N (our estimate).
// Masses and encoder resolutions are estimates of the apparent values at the handle.
DevicePreset TouchPreset() { return Make("touch", 3.3, 0.88, 0.4, 4.0, 75.0, 0.045, 0.055); }
DevicePreset FalconPreset() { return Make("falcon", 8.0, 4.0, 3.0, 20.0, 40.0, 0.15, 0.06); }
DevicePreset Omega3Preset() { return Make("omega3", 12.0, 12.0, 5.0, 30.0, 75.0, 0.2, 0.01); }

DevicePreset NullPreset() {
  DevicePreset preset;
  preset.spec.name = "null";
  return preset;
}

std::vector<std::string> DevicePresetNames() { return {"touch", "falcon", "omega3", "null"}; }

DevicePreset ParseDevicePreset(const std::string& name) {
  if (name == "touch") return TouchPreset();
  if (name == "falcon") return FalconPreset();
  if (name == "omega3" || name == "omega.3") return Omega3Preset();
  if (name == "null") return NullPreset();
  throw InputError("device preset '" + name +
                   "' is unknown; expected one of touch, falcon, omega3, null");
}

}  // namespace superz
