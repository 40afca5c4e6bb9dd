#include "superz/sim/haptic_step.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "superz/base/warnings.h"
#include "superz/render/superz_builder.h"
#include "superz/sim/scene.h"
#include "tests/support/small_knee_scene.h"

namespace superz {
namespace {

// A device whose pose the test sets before each tick (kinematic, as a trajectory replay).
class ScriptedDevice final : public HapticDevice {
 public:
  explicit ScriptedDevice(const DevicePreset& preset)
      : HapticDevice(preset.spec, SafetyLimits::FromPreset(preset)) {}
  Eigen::Vector3d next = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation_next = Eigen::Quaterniond::Identity();

 protected:
  void DoOpen(DeviceState* state) override {
    state->p_WD = next;
    state->R_WD = rotation_next;
  }
  bool DoStep(double, const Eigen::Vector3d&, const Eigen::Vector3d&, DeviceState* state,
              DeviceCounters*) override {
    state->p_WD = next;
    state->R_WD = rotation_next;
    return false;
  }
};

// The 48³ knee (tibia: a cylinder of radius 6 mm about x = y = 23.5, z 5.0 .. 22.25; the skin
// left out) with the built-in probe, its shaft turned to +y (behind the tip as it comes from +y).
struct KneeRig {
  explicit KneeRig(double delta, double stiffness = 0.3, double damping = 0.0,
                   double yield_force = 1e9) {
    const std::string haptics =
        "{ stiffness = " + std::to_string(stiffness) + ", damping = " + std::to_string(damping) +
        ", friction = 0.0, yield_force = " + std::to_string(yield_force) + " }";
    scene = std::make_unique<SceneModel>(LoadScene(
        ParseSceneText(testing::SmallKneeScene(96) + "delta = " + std::to_string(delta) +
                           "\n[[material]]\nname = \"tibia\"\nlabel = 2\nhaptics = " + haptics +
                           "\n[probe]\nmesh = \"probe\"\n",
                       "knee.toml", ".")));
    camera = std::make_unique<Camera>(scene->description.camera);
    materials = RenderMaterials(*scene);
    SuperZBuilder builder(*camera, scene->description.render);
    buffer = builder.Build(materials);
  }
  std::unique_ptr<SceneModel> scene;
  std::unique_ptr<Camera> camera;
  std::vector<RenderMaterial> materials;
  SuperZBuffer buffer;
};

constexpr double kT = 1e-3;
const Eigen::Vector3d kAxis(23.5, 23.5, 14.0);  // on the tibia's axis, mid-height
constexpr double kTibiaRadius = 6.0;
constexpr double kTipRadius = 1.5;

// Runs the probe tip from `from` to `to` (W, mm) in `steps` ticks after 200 ticks at `from`
// (the safety's hold-off and ramp), then holds it `hold` ticks; returns the last record.
HapticRecord Press(HapticStepper* stepper, ScriptedDevice* device, const Eigen::Vector3d& from,
                   const Eigen::Vector3d& to, int steps, int hold,
                   std::vector<HapticRecord>* all = nullptr) {
  device->next = from;
  device->Open();
  stepper->Reset(*device);
  HapticRecord r;
  double t = 0;
  const auto tick = [&](const Eigen::Vector3d& p) {
    device->next = p;
    r = stepper->Step(*device, t, kT);
    t += kT;
    if (all) all->push_back(r);
  };
  for (int i = 0; i < 200; ++i) tick(from);
  for (int i = 1; i <= steps; ++i) tick(from + (to - from) * (double(i) / steps));
  for (int i = 0; i < hold; ++i) tick(to);
  return r;
}

Eigen::Quaterniond ShaftAlong(const Eigen::Vector3d& d) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d);
}

// From behind (+y, away from the camera), the tip pressed 1 mm into the tibia: the force points
// out of the bone (+y) at every contact step, never into it.
TEST(HapticStepper, FromBehindTheForcePointsOutOfTheBone) {
  const KneeRig rig(1.0);
  ScriptedDevice device(TouchPreset());
  device.rotation_next = ShaftAlong(Eigen::Vector3d::UnitY());
  HapticStepper stepper(*rig.scene, rig.materials, *rig.camera, rig.buffer, device.spec());
  const Eigen::Vector3d from = kAxis + Eigen::Vector3d(0, kTibiaRadius + kTipRadius + 3, 0);
  const Eigen::Vector3d to = kAxis + Eigen::Vector3d(0, kTibiaRadius + kTipRadius - 1, 0);
  std::vector<HapticRecord> all;
  const HapticRecord last = Press(&stepper, &device, from, to, 400, 100, &all);
  int contacts = 0;
  for (const HapticRecord& r : all)
    if (r.spheres_in_contact > 0) {
      ++contacts;
      EXPECT_GE(r.f_W.y(), 0.0) << r.t;
      EXPECT_LT(std::abs(r.f_W.x()) + std::abs(r.f_W.z()), 0.2 * r.f_W.norm() + 1e-9) << r.t;
    }
  EXPECT_GT(contacts, 100);
  // k_c = 0.4 N/mm in series with 0.3 N/mm: 0.171 N/mm at 1 mm.
  EXPECT_NEAR(last.f_out_W.y(), 0.3 * 0.4 / 0.7 * 1.0, 0.3 * 0.4 / 0.7 * 0.3);
  EXPECT_EQ(device.counters().errors(), 0u);
}

// Through the tibia made penetrable: once punctured, the tissue drags each sphere inside it by its
// damping, −b·v, all spheres together capped at the device's max virtual damping; held still,
// nothing.
TEST(HapticStepper, InsideAPuncturedMaterialTheProbeIsDragged) {
  constexpr double b = 0.001;  // N·s/mm
  const KneeRig rig(1.0, 0.3, b, 0.05);
  ScriptedDevice device(TouchPreset());
  device.rotation_next = ShaftAlong(Eigen::Vector3d::UnitY());
  HapticStepper stepper(*rig.scene, rig.materials, *rig.camera, rig.buffer, device.spec());
  const Eigen::Vector3d from = kAxis + Eigen::Vector3d(0, kTibiaRadius + kTipRadius + 3, 0);
  const Eigen::Vector3d to = kAxis;  // 10.5 mm in 500 ticks: 21 mm/s
  std::vector<HapticRecord> all;
  Press(&stepper, &device, from, to, 500, 100, &all);
  int dragged = 0, held = 0;
  for (std::size_t k = 1; k < all.size(); ++k) {
    const HapticRecord& r = all[k];
    if (r.spheres_inside == 0 || r.spheres_in_contact > 0) continue;
    const Eigen::Vector3d v = (r.p_WT - all[k - 1].p_WT) / kT;
    if (v.norm() > 1) {
      ++dragged;
      // Against the motion, b·|v| a sphere inside, up to the device's cap in all.
      EXPECT_GT(-r.drag_W.normalized().dot(v.normalized()), 0.99) << r.t;
      const double per_sphere = b * v.norm();
      EXPECT_GT(r.drag_W.norm(), 0.5 * per_sphere) << r.t;
      EXPECT_LE(r.drag_W.norm(), std::min(r.spheres_inside * per_sphere,
                                          device.spec().max_virtual_damping * v.norm()) *
                                     1.5)
          << r.t;
    } else if (k + 1 == all.size()) {
      ++held;
      EXPECT_LT(r.drag_W.norm(), 1e-3) << "at rest, no drag";
    }
  }
  EXPECT_GT(dragged, 100);
  EXPECT_EQ(held, 1);
  EXPECT_GT(stepper.totals().yields, 0u);
}

// The chain of contact spheres is the scene's [probe] contact_spheres unless the options say.
TEST(HapticStepper, TheSceneSetsTheContactSpheres) {
  KneeRig rig(1.0);
  ScriptedDevice device(TouchPreset());
  EXPECT_EQ(HapticStepper(*rig.scene, rig.materials, *rig.camera, rig.buffer, device.spec())
                .spheres()
                .size(),
            16u);
  rig.scene->description.probe->contact_spheres = 5;
  EXPECT_EQ(HapticStepper(*rig.scene, rig.materials, *rig.camera, rig.buffer, device.spec())
                .spheres()
                .size(),
            5u);
  HapticOptions tip;
  tip.contact_spheres = 1;
  EXPECT_EQ(HapticStepper(*rig.scene, rig.materials, *rig.camera, rig.buffer, device.spec(), tip)
                .spheres()
                .size(),
            1u);
}

// δ only changes how the lists are cut into segments, never the runs: the same press gives the
// same force.
TEST(HapticStepper, DeltaDoesNotChangeTheForce) {
  std::vector<double> forces;
  for (double delta : {0.0, 0.05, 1.0}) {
    const KneeRig rig(delta);
    ScriptedDevice device(TouchPreset());
    device.rotation_next = ShaftAlong(-Eigen::Vector3d::UnitY());
    HapticStepper stepper(*rig.scene, rig.materials, *rig.camera, rig.buffer, device.spec());
    const Eigen::Vector3d from = kAxis - Eigen::Vector3d(0, kTibiaRadius + kTipRadius + 3, 0);
    const Eigen::Vector3d to = kAxis - Eigen::Vector3d(0, kTibiaRadius + kTipRadius - 2, 0);
    forces.push_back(Press(&stepper, &device, from, to, 300, 50).f_out_W.norm());
  }
  ASSERT_GT(forces[0], 0.1);
  EXPECT_NEAR(forces[1], forces[0], 0.01 * forces[0]);
  EXPECT_NEAR(forces[2], forces[0], 0.01 * forces[0]);
}

// A press far beyond the device's force (10× its max force): the output is the max force,
// exactly, and nothing is refused or counted as an error.
TEST(HapticStepper, ASaturatedPressOutputsTheMaxForce) {
  const KneeRig rig(1.0, 50.0);
  ScriptedDevice device(TouchPreset());
  device.rotation_next = ShaftAlong(-Eigen::Vector3d::UnitY());
  HapticOptions options;
  options.coupling = false;  // the 50 N/mm wall as it is
  ResetWarnings();
  HapticStepper stepper(*rig.scene, rig.materials, *rig.camera, rig.buffer, device.spec(), options);
  EXPECT_EQ(stepper.stiffness_warnings().size(), 1u);
  // ... and reported through the channel, once however many steppers are built.
  HapticStepper again(*rig.scene, rig.materials, *rig.camera, rig.buffer, device.spec(), options);
  ASSERT_EQ(WarningCounts().size(), 1u);
  EXPECT_EQ(WarningCounts()[0].first_message, stepper.stiffness_warnings()[0]);
  EXPECT_EQ(WarningCounts()[0].count, 2);
  const Eigen::Vector3d from = kAxis - Eigen::Vector3d(0, kTibiaRadius + kTipRadius + 2, 0);
  const Eigen::Vector3d to = kAxis - Eigen::Vector3d(0, kTibiaRadius + kTipRadius - 0.9, 0);
  const HapticRecord r = Press(&stepper, &device, from, to, 300, 300);
  EXPECT_GT(r.f_W.norm(), 9 * device.spec().max_force);
  EXPECT_LE(r.f_out_W.norm(), device.spec().max_force);
  // Within a hundredth: after 0.5 s above the Touch's continuous force its thermal gain has
  // begun, smoothly, to lower the output.
  EXPECT_NEAR(r.f_out_W.norm(), device.spec().max_force, 0.01);
  EXPECT_EQ(device.counters().errors(), 0u);
  EXPECT_GT(device.counters().saturated, 0u);
}

// A NaN pose gives zero force and is counted; an injected stall of 3 ms is a missed deadline.
TEST(HapticStepper, NanPoseAndStallAreZeroForceAndCounted) {
  const KneeRig rig(1.0);
  ScriptedDevice device(TouchPreset());
  device.rotation_next = ShaftAlong(-Eigen::Vector3d::UnitY());
  HapticStepper stepper(*rig.scene, rig.materials, *rig.camera, rig.buffer, device.spec());
  const Eigen::Vector3d from = kAxis - Eigen::Vector3d(0, kTibiaRadius + kTipRadius + 3, 0);
  const Eigen::Vector3d to = kAxis - Eigen::Vector3d(0, kTibiaRadius + kTipRadius - 2, 0);
  ASSERT_GT(Press(&stepper, &device, from, to, 300, 200).f_out_W.norm(), 0.1);
  device.next = Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  const HapticRecord nan = stepper.Step(device, 1.0, kT);
  EXPECT_TRUE(nan.f_out_W.allFinite());
  EXPECT_EQ(device.counters().nan_poses, 1u);
  device.next = to;
  for (int i = 0; i < 200; ++i) stepper.Step(device, 1.0 + i * kT, kT);
  const HapticRecord stalled = stepper.Step(device, 1.3, kT, 3e-3);
  EXPECT_TRUE(stalled.missed_deadline);
  EXPECT_EQ(stalled.f_out_W.norm(), 0.0);
  EXPECT_EQ(device.counters().missed_deadlines, 1u);
  const HapticRecord next = stepper.Step(device, 1.301, kT);
  EXPECT_FALSE(next.missed_deadline);
}

// Two replays of the same press give bit-identical forces.
TEST(HapticStepper, ReplaysAreBitIdentical) {
  const KneeRig rig(1.0);
  std::vector<HapticRecord> a, b;
  for (std::vector<HapticRecord>* run : {&a, &b}) {
    ScriptedDevice device(TouchPreset());
    device.rotation_next = ShaftAlong(Eigen::Vector3d(0.3, -1, 0.2).normalized());
    HapticStepper stepper(*rig.scene, rig.materials, *rig.camera, rig.buffer, device.spec());
    Press(&stepper, &device, kAxis - Eigen::Vector3d(3, 12, 0), kAxis - Eigen::Vector3d(0, 5, 1),
          300, 50, run);
  }
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].f_W, b[i].f_W) << i;
    ASSERT_EQ(a[i].tau_W, b[i].tau_W) << i;
  }
}

}  // namespace
}  // namespace superz
