#include "superz/devices/device_spec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "superz/base/check.h"

namespace superz {
namespace {

using ::testing::HasSubstr;

TEST(DevicePreset, TouchFiguresInSuperzUnits) {
  const DevicePreset touch = TouchPreset();
  EXPECT_EQ(touch.spec.name, "touch");
  EXPECT_DOUBLE_EQ(touch.spec.max_force, 3.3);
  EXPECT_DOUBLE_EQ(touch.spec.max_continuous_force, 0.88);
  EXPECT_DOUBLE_EQ(touch.spec.max_stiffness, 0.4);  // 400 N/m
  // CHAI3D's 4 N·s/m is what the Touch can render, 0.004 N·s/mm; its mechanism's own damping
  // is our estimate, 1.5 × Colgate's bound 0.4 N/mm × 1 ms / 2.
  EXPECT_DOUBLE_EQ(touch.spec.max_virtual_damping, 0.004);
  EXPECT_DOUBLE_EQ(touch.spec.physical_damping, 0.0003);
  EXPECT_DOUBLE_EQ(touch.spec.physical_friction, 0.26);  // the maker's backdrive friction
  EXPECT_DOUBLE_EQ(touch.spec.workspace_radius, 75.0);
  EXPECT_LE(touch.spec.max_continuous_force, touch.spec.max_force);
}

TEST(DevicePreset, FalconAndOmega3) {
  const DevicePreset falcon = FalconPreset();
  EXPECT_DOUBLE_EQ(falcon.spec.max_force, 8.0);
  EXPECT_DOUBLE_EQ(falcon.spec.max_stiffness, 3.0);
  EXPECT_DOUBLE_EQ(falcon.spec.max_virtual_damping, 0.020);
  EXPECT_DOUBLE_EQ(falcon.spec.physical_damping, 0.00225);
  EXPECT_DOUBLE_EQ(falcon.spec.physical_friction, 0.135);  // 1.5 × 3 N/mm × 0.06 mm / 2
  EXPECT_DOUBLE_EQ(falcon.spec.workspace_radius, 40.0);
  const DevicePreset omega = Omega3Preset();
  EXPECT_DOUBLE_EQ(omega.spec.max_force, 12.0);
  EXPECT_DOUBLE_EQ(omega.spec.max_continuous_force, 12.0);
  EXPECT_DOUBLE_EQ(omega.spec.max_stiffness, 5.0);
  EXPECT_DOUBLE_EQ(omega.spec.max_virtual_damping, 0.030);
  EXPECT_DOUBLE_EQ(omega.spec.physical_damping, 0.00375);
  EXPECT_DOUBLE_EQ(omega.spec.physical_friction, 0.0375);  // 1.5 × 5 N/mm × 0.01 mm / 2
  EXPECT_DOUBLE_EQ(omega.spec.workspace_radius, 75.0);
}

TEST(DevicePreset, EveryPresetIsPassiveAtItsMaxStiffness) {
  // Colgate: a wall K at period T is passive when b > K·T/2, b the mechanism's own damping. The
  // stiffest passive wall 2b/T must be above the rating, but not far above it: a bound many
  // times the rating (as when max virtual damping was taken for b) makes every stability test at
  // the rating pass whatever the renderer does.
  const double T = kRatedServoPeriod;
  for (const char* name : {"touch", "falcon", "omega3"}) {
    const DevicePreset preset = ParseDevicePreset(name);
    const double K = preset.spec.max_stiffness;
    const double b = preset.spec.physical_damping;
    EXPECT_GT(b, K * T / 2) << name;
    EXPECT_LE(2 * b / T, 3 * K) << name;
    EXPECT_GE(2 * b / T, 1.25 * K) << name;
    // Rendering damping is another figure, larger than what the mechanism dissipates by itself.
    EXPECT_GT(preset.spec.max_virtual_damping, b) << name;
    EXPECT_GT(preset.mass, 0) << name;
    EXPECT_GT(preset.max_force_step, 0) << name;
  }
}

TEST(DevicePreset, EveryPresetsFrictionAbsorbsItsEncoderSteps) {
  // Abbott & Okamura: a wall K sensed in steps Δ is passive only when the mechanism's Coulomb
  // friction f_c > K·Δ/2. Below a newton: the presets are backdrivable.
  for (const char* name : {"touch", "falcon", "omega3"}) {
    const DevicePreset preset = ParseDevicePreset(name);
    const double bound = preset.spec.max_stiffness * preset.spec.position_resolution / 2;
    EXPECT_GT(preset.spec.physical_friction, bound) << name;
    EXPECT_LT(preset.spec.physical_friction, 1.0) << name;
  }
}

TEST(DevicePreset, ParseNamesAndAlias) {
  for (const std::string& name : DevicePresetNames()) {
    EXPECT_EQ(ParseDevicePreset(name).spec.name, name);
  }
  EXPECT_EQ(ParseDevicePreset("omega.3").spec.name, "omega3");
}

TEST(DevicePreset, UnknownNameIsNamedInTheError) {
  try {
    ParseDevicePreset("phantom_premium");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'phantom_premium'"));
    EXPECT_THAT(e.what(), HasSubstr("touch, falcon, omega3, null"));
  }
}

TEST(DevicePreset, NullHasNoCapabilities) {
  const DevicePreset null = NullPreset();
  EXPECT_EQ(null.spec.max_force, 0);
  EXPECT_EQ(null.spec.workspace_radius, 0);
  EXPECT_EQ(null.spec.physical_damping, 0);
  EXPECT_EQ(null.spec.physical_friction, 0);
  EXPECT_EQ(null.spec.max_virtual_damping, 0);
}

}  // namespace
}  // namespace superz
