#include "superz/devices/device_spec.h"

#include "superz/base/check.h"

namespace superz {
namespace {

// Safety limits common to the presets: velocity above which the safety trips (the fast sweep
// trajectory stays well below it) and the largest output change allowed in one tick (a slew
// limit, never a trip).
constexpr double kDefaultMaxVelocity = 2000.0;  // mm/s
constexpr double kDefaultForceStepFraction = 0.5;

// A device's figures as their sources give them (SI: N, N/m, N·s/m, m, kg).
struct Figures {
  const char* name;
  double max_force;             // N
  double max_continuous_force;  // N
  double max_stiffness;         // N/m, at 1 kHz
  double max_virtual_damping;   // N·s/m
  double workspace_radius;      // m
  double mass;                  // kg
  double encoder_resolution;    // mm
  double physical_friction;     // N
};

// No maker publishes the viscous damping of the mechanism. A maker's (and CHAI3D's) max stiffness
// is the stiffest wall the device renders stably at 1 kHz, and Colgate's condition for that is
// b > K·T/2; so our estimate is that bound at the rated stiffness with a modest margin. Taking
// CHAI3D's max *virtual* damping for b instead (4 N·s/m for the Touch) would make walls 20× the
// rated stiffness passive, and no stability test at the rating could fail.
double EstimatedPhysicalDamping(double max_stiffness_n_per_m) {
  return kPhysicalDampingMargin * max_stiffness_n_per_m * kRatedServoPeriod / 2;  // N·s/m
}

// Nor do most makers publish the mechanism's Coulomb friction. Abbott & Okamura's condition for a
// wall K sensed in steps Δ to stay passive is f_c > K·Δ/2; the rated stiffness is stable on the
// real encoders, so, as for the damping, our estimate is that bound with a margin.
double EstimatedPhysicalFriction(double max_stiffness_n_per_m, double encoder_resolution_mm) {
  return kPhysicalFrictionMargin * max_stiffness_n_per_m * encoder_resolution_mm * 1e-3 / 2;  // N
}

DevicePreset Make(const Figures& f) {
  DevicePreset preset;
  preset.spec.name = f.name;
  preset.spec.max_force = f.max_force;
  preset.spec.max_continuous_force = f.max_continuous_force;
  preset.spec.max_torque = 0;  // all three presets are 3-DoF output devices
  preset.spec.max_stiffness = f.max_stiffness * kNewtonPerMetre;
  preset.spec.physical_damping = EstimatedPhysicalDamping(f.max_stiffness) * kNewtonSecondPerMetre;
  preset.spec.physical_friction = f.physical_friction;
  preset.spec.max_virtual_damping = f.max_virtual_damping * kNewtonSecondPerMetre;
  preset.spec.workspace_radius = f.workspace_radius * 1e3;
  preset.mass = f.mass;
  preset.spec.position_resolution = f.encoder_resolution;
  preset.max_velocity = kDefaultMaxVelocity;
  preset.max_force_step = kDefaultForceStepFraction * f.max_force;
  return preset;
}

}  // namespace

// "CHAI3D" below is CHAI3D 3.3.0's device classes (github.com/chai3d/chai3d, src/devices/): the
// m_maxLinearForce, m_maxLinearStiffness, m_maxLinearDamping and m_workspaceRadius it reports for
// the device. Masses and encoder resolutions are our estimates of the apparent values at the
// handle, unless a comment says otherwise.

DevicePreset TouchPreset() {
  Figures f;
  f.name = "touch";
  f.max_force = 3.3;              // CHAI3D (CPhantomDevices.cpp, "Touch"); the maker's peak
  f.max_continuous_force = 0.88;  // 3D Systems' data sheet (continuous exertable force)
  f.max_stiffness = 400.0;        // CHAI3D
  f.max_virtual_damping = 4.0;    // CHAI3D
  f.workspace_radius = 0.075;     // CHAI3D
  f.mass = 0.045;                 // estimate
  f.encoder_resolution = 0.055;   // the maker's nominal position resolution (~450 dpi)
  // 3D Systems' Touch data sheet: backdrive friction < 0.26 N. We take the bound itself, 24× the
  // K·Δ/2 = 0.011 N that Abbott & Okamura ask for at the rated stiffness.
  f.physical_friction = 0.26;
  return Make(f);
}

DevicePreset FalconPreset() {
  Figures f;
  f.name = "falcon";
  f.max_force = 8.0;             // CHAI3D (CDeltaDevices.cpp, DHD_DEVICE_FALCON)
  f.max_continuous_force = 4.0;  // estimate: half the peak; Novint publishes no figure
  f.max_stiffness = 3000.0;      // CHAI3D
  f.max_virtual_damping = 20.0;  // CHAI3D
  f.workspace_radius = 0.04;     // CHAI3D
  f.mass = 0.15;                 // estimate
  f.encoder_resolution = 0.06;   // estimate (Novint quotes about 400 dpi, 0.064 mm)
  // Estimate, no figure published: 1.5 × K·Δ/2 = 0.135 N.
  f.physical_friction = EstimatedPhysicalFriction(f.max_stiffness, f.encoder_resolution);
  return Make(f);
}

DevicePreset Omega3Preset() {
  Figures f;
  f.name = "omega3";
  f.max_force = 12.0;             // CHAI3D (CDeltaDevices.cpp, "omega.3")
  f.max_continuous_force = 12.0;  // Force Dimension's data sheet: 12 N is its continuous force
  f.max_stiffness = 5000.0;       // CHAI3D
  f.max_virtual_damping = 30.0;   // CHAI3D
  f.workspace_radius = 0.075;     // CHAI3D
  f.mass = 0.2;                   // estimate
  f.encoder_resolution = 0.01;    // estimate (the maker quotes a resolution below 0.01 mm)
  // Estimate, no figure published: 1.5 × K·Δ/2 = 0.0375 N.
  f.physical_friction = EstimatedPhysicalFriction(f.max_stiffness, f.encoder_resolution);
  return Make(f);
}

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
