#pragma once
// What a haptic device can do (its spec) and presets that mimic common devices.

#include <string>
#include <vector>

namespace superz {

/** Capabilities of a haptic device, in superz units (DESIGN.md §2). */
struct DeviceSpec {
  std::string name;
  double max_force = 0;             // N, peak force the device may output
  double max_continuous_force = 0;  // N, force it can hold (thermal limit)
  double max_torque = 0;            // N·mm; 0 for devices without torque output
  double max_stiffness = 0;         // N/mm, highest wall stiffness stable at 1 kHz
  double damping = 0;               // N·s/mm, physical damping of the mechanism
  double workspace_radius = 0;      // mm, radius of the reachable sphere
};

/** A spec plus what a simulated copy of the device needs (VirtualDevice) and the safety limits
 * its API enforces (ForceSafety). The vendor figures are the issue's; mass, encoder resolution and
 * the safety limits are our estimates, documented in devices/device_spec.cpp. */
struct DevicePreset {
  DeviceSpec spec;
  double mass = 0;                // kg, apparent mass at the end effector
  double encoder_resolution = 0;  // mm, position quantum of the encoders (0: exact)
  double max_velocity = 0;        // mm/s, above it forces are refused (0: no limit)
  double max_force_step = 0;      // N, largest force change in one servo tick (0: no limit)
};

/** 1 kg expressed in superz units: F[N] = m · a[mm/s²] needs m in N·s²/mm. */
constexpr double kKilogram = 1e-3;
/** 1 N·s/m in superz units (N·s/mm). */
constexpr double kNewtonSecondPerMetre = 1e-3;

/** 3D Systems Touch: 3.3 N, 0.4 N/mm, 4 N·s/m, 75 mm. */
DevicePreset TouchPreset();
/** Novint Falcon: 8 N, 3 N/mm, 20 N·s/m, 40 mm. */
DevicePreset FalconPreset();
/** Force Dimension omega.3: 12 N, 5 N/mm, 30 N·s/m, 75 mm. */
DevicePreset Omega3Preset();
/** A device that does nothing: zero spec, identity pose at the origin. */
DevicePreset NullPreset();

/** "touch" | "falcon" | "omega3" (also "omega.3") | "null"; throws InputError naming the value and
 * the accepted names. */
DevicePreset ParseDevicePreset(const std::string& name);
std::vector<std::string> DevicePresetNames();

}  // namespace superz
