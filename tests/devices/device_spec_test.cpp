#include "devices/device_spec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "geometry/check.h"

namespace superz {
namespace {

using ::testing::HasSubstr;

TEST(DevicePreset, TouchFiguresInSuperzUnits) {
  const DevicePreset touch = TouchPreset();
  EXPECT_EQ(touch.spec.name, "touch");
  EXPECT_DOUBLE_EQ(touch.spec.max_force, 3.3);
  EXPECT_DOUBLE_EQ(touch.spec.max_stiffness, 0.4);
  // 4 N·s/m is 0.004 N·s/mm.
  EXPECT_DOUBLE_EQ(touch.spec.damping, 0.004);
  EXPECT_DOUBLE_EQ(touch.spec.workspace_radius, 75.0);
  EXPECT_LE(touch.spec.max_continuous_force, touch.spec.max_force);
}

TEST(DevicePreset, FalconAndOmega3) {
  const DevicePreset falcon = FalconPreset();
  EXPECT_DOUBLE_EQ(falcon.spec.max_force, 8.0);
  EXPECT_DOUBLE_EQ(falcon.spec.max_stiffness, 3.0);
  EXPECT_DOUBLE_EQ(falcon.spec.damping, 0.020);
  EXPECT_DOUBLE_EQ(falcon.spec.workspace_radius, 40.0);
  const DevicePreset omega = Omega3Preset();
  EXPECT_DOUBLE_EQ(omega.spec.max_force, 12.0);
  EXPECT_DOUBLE_EQ(omega.spec.max_stiffness, 5.0);
  EXPECT_DOUBLE_EQ(omega.spec.damping, 0.030);
  EXPECT_DOUBLE_EQ(omega.spec.workspace_radius, 75.0);
}

TEST(DevicePreset, EveryPresetIsPassiveAtItsMaxStiffness) {
  // Colgate: a wall K at period T is passive when b > K·T/2.
  const double T = 1e-3;
  for (const char* name : {"touch", "falcon", "omega3"}) {
    const DevicePreset preset = ParseDevicePreset(name);
    EXPECT_GT(preset.spec.damping, preset.spec.max_stiffness * T / 2) << name;
    EXPECT_GT(preset.mass, 0) << name;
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
}

}  // namespace
}  // namespace superz
