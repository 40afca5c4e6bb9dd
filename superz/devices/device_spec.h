#pragma once
// What a haptic device can do (its spec) and presets that mimic common devices.

#include <string>
#include <vector>

namespace superz {

/** Capabilities of a haptic device, in superz units (DESIGN.md §2); CHAI3D's cHapticDeviceInfo is
 * the model. Two dampings are kept apart: the mechanism's own (physical_damping, what makes a
 * sampled wall passive: Colgate's b > K·T/2) and the most a device can render
 * (max_virtual_damping, CHAI3D's m_maxLinearDamping), which caps the damping a controller adds.
 * The mechanism's Coulomb friction (physical_friction) is what absorbs the encoders' quantisation:
 * a wall K sensed in steps Δ is passive only when f_c > K·Δ/2 as well (Abbott & Okamura, "Effects
 * of position quantization and sampling rate on virtual-wall passivity", IEEE T-RO 2005). */
struct DeviceSpec {
  std::string name;
  double max_force = 0;             // N, peak force the device may output
  double max_continuous_force = 0;  // N, force it can hold (thermal limit)
  double max_torque = 0;            // N·mm; 0 for devices without torque output
  double max_stiffness = 0;         // N/mm, highest wall stiffness stable at 1 kHz
  double physical_damping = 0;      // N·s/mm, viscous damping b of the mechanism itself
  double physical_friction = 0;     // N, Coulomb (dry) friction f_c of the mechanism itself
  double max_virtual_damping = 0;   // N·s/mm, highest damping the device can render
  double workspace_radius = 0;      // mm, radius of the reachable sphere
  double position_resolution = 0;   // mm, the smallest step of the positions it reports (0: exact)
};

/** A spec plus what a simulated copy of the device needs (VirtualDevice) and the safety limits
 * its API enforces (ForceSafety). Where each figure comes from (CHAI3D, the maker, or our
 * estimate) is written beside it in devices/device_spec.cpp. */
struct DevicePreset {
  DeviceSpec spec;
  double mass = 0;            // kg, apparent mass at the end effector
  double max_velocity = 0;    // mm/s, above it a force trips the safety (0: no limit)
  double max_force_step = 0;  // N, largest output change in one servo tick (0: no limit)
};

/** 1 kg expressed in superz units: F[N] = m · a[mm/s²] needs m in N·s²/mm. */
constexpr double kKilogram = 1e-3;
/** 1 N·s/m in superz units (N·s/mm). */
constexpr double kNewtonSecondPerMetre = 1e-3;
/** 1 N/m in superz units (N/mm). */
constexpr double kNewtonPerMetre = 1e-3;

/** 3D Systems Touch (ex SensAble Phantom Omni): 3.3 N peak, 0.88 N continuous, 0.4 N/mm, renders
 * up to 4 N·s/m, 75 mm; physical damping 0.3 N·s/m (our estimate), friction 0.26 N (the maker's
 * backdrive friction). */
DevicePreset TouchPreset();
/** Novint Falcon: 8 N, 3 N/mm, renders up to 20 N·s/m, 40 mm; physical damping 2.25 N·s/m and
 * friction 0.135 N (our estimates). */
DevicePreset FalconPreset();
/** Force Dimension omega.3: 12 N, 5 N/mm, renders up to 30 N·s/m, 75 mm; physical damping
 * 3.75 N·s/m and friction 0.0375 N (our estimates). */
DevicePreset Omega3Preset();
/** A device that does nothing: zero spec, identity pose at the origin. */
DevicePreset NullPreset();

/** Period (s) at which the presets' max stiffness is rated: CHAI3D's and the makers' 1 kHz. */
constexpr double kRatedServoPeriod = 1e-3;
/** Margin of the presets' estimated physical damping over Colgate's bound K·T/2 at the rated max
 * stiffness and kRatedServoPeriod. */
constexpr double kPhysicalDampingMargin = 1.5;
/** Margin of the presets' estimated physical friction over Abbott & Okamura's bound K·Δ/2 at the
 * rated max stiffness and the encoders' resolution Δ. */
constexpr double kPhysicalFrictionMargin = 1.5;

/** "touch" | "falcon" | "omega3" (also "omega.3") | "null"; throws InputError naming the value and
 * the accepted names. */
DevicePreset ParseDevicePreset(const std::string& name);
std::vector<std::string> DevicePresetNames();

}  // namespace superz
