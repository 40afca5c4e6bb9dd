#include "superz/sim/scene_runtime.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "superz/render/gl_context.h"
#include "superz/sim/sim_state.h"
#include "tests/support/small_knee_scene.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

// Down into the knee's front over 0.3 s, so that the proxies meet the skin.
constexpr const char* kTrajectory =
    "t,x,y,z,qw,qx,qy,qz\n"
    "0,23.5,-5,23.5,1,0,0,0\n"
    "0.3,23.5,14,23.5,1,0,0,0\n";

class SceneRuntimeTest : public ::testing::Test {
 protected:
  void SetUp() override { std::ofstream(dir_ / "probe.csv") << kTrajectory; }
  SceneModel Load(const std::string& extra) {
    return LoadScene(
        ParseSceneText(testing::SmallKneeScene(32) + extra, "runtime_test.toml", dir_.path()));
  }
  testing::TempDir dir_;
};

constexpr const char* kDevice = R"(
[device]
kind = "trajectory"
trajectory = "probe.csv"
[sim]
haptic_rate = 1000
)";

// The forces of a state's steps up to t, one a step.
std::vector<Eigen::Vector3d> Forces(SimState& state, double t) {
  std::vector<Eigen::Vector3d> forces;
  state.StepHapticsUntil(t, [&](const HapticRecord& r) { forces.push_back(r.f_out_W); });
  return forces;
}

TEST_F(SceneRuntimeTest, AStillOfASceneWithADeviceBuildsNoDeviceNorContactRuns) {
  const SceneModel scene = Load(kDevice);
  const SceneRuntime haptic(scene);
  ASSERT_TRUE(haptic.has_haptics());
  EXPECT_NE(haptic.MakeDevice(), nullptr);

  const SceneRuntime still(scene, {.haptics = RuntimeHaptics::kNone});
  EXPECT_FALSE(still.has_haptics());
  EXPECT_EQ(still.contact(), nullptr);
  EXPECT_EQ(still.MakeDevice(), nullptr);
  const int contexts_before = GlContext::contexts_created();
  SimState state(still);
  EXPECT_EQ(state.device(), nullptr);
  EXPECT_EQ(state.stepper(), nullptr);
  state.StepHapticsUntil(1.0);
  EXPECT_EQ(state.haptic_steps(), 0);
  EXPECT_GT(state.RenderFrame().pixels, 0u);
  EXPECT_EQ(GlContext::contexts_created(), contexts_before) << "no geometry: no GL context";
}

// A still shows the probe where the run starts: the trajectory's first sample, not the scene's
// pose (which stays the pose of a scene without a trajectory).
TEST_F(SceneRuntimeTest, AStillPutsTheProbeAtItsTrajectorysFirstPose) {
  constexpr const char* kProbe = "[probe]\nmesh = \"sphere\"\nposition = [1, 2, 3]\n";
  const SceneModel replay = Load(std::string(kProbe) + kDevice);
  const SceneRuntime still(replay, {.haptics = RuntimeHaptics::kNone});
  const Eigen::Vector3d first(23.5, -5, 23.5);
  EXPECT_TRUE(still.ProbePose(nullptr).translation().isApprox(first));
  EXPECT_TRUE(still.ProbePose(nullptr).linear().isIdentity(1e-12));
  ASSERT_FALSE(still.objects().empty());
  EXPECT_TRUE(still.objects()[0].X_WB.translation().isApprox(first));

  const SceneModel fixed = Load(kProbe);
  const SceneRuntime fixed_still(fixed);
  EXPECT_TRUE(fixed_still.ProbePose(nullptr).translation().isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST_F(SceneRuntimeTest, StepsFollowTheSimulatedClock) {
  const SceneModel scene = Load(kDevice);
  const SceneRuntime runtime(scene);
  SimState state(runtime);
  EXPECT_DOUBLE_EQ(state.haptic_period(), 1e-3);
  EXPECT_DOUBLE_EQ(state.trajectory_duration(), 0.3);
  state.StepHapticsUntil(0.0);  // a frame at t = 0 takes step 0
  EXPECT_EQ(state.haptic_steps(), 1);
  state.StepHapticsUntil(0.0105);  // steps 1..10 (at 1 ms .. 10 ms)
  EXPECT_EQ(state.haptic_steps(), 11);
  state.StepHapticsUntil(0.0105);  // nothing more is due
  EXPECT_EQ(state.haptic_steps(), 11);
  state.StepHapticsUntil(1.0, {}, 20);  // the limit holds
  EXPECT_EQ(state.haptic_steps(), 20);
}

TEST_F(SceneRuntimeTest, StatesOnOneRuntimeShareNothingThatChanges) {
  const SceneModel scene = Load(kDevice);
  const SceneRuntime runtime(scene);
  SimState alone(runtime);
  const std::vector<Eigen::Vector3d> expected = Forces(alone, 0.3);
  double peak = 0;
  for (const Eigen::Vector3d& f : expected) peak = std::max(peak, f.norm());
  ASSERT_GT(peak, 0.1) << "the trajectory must reach the skin for this test to mean anything";

  // Two states stepped in turn give each the same forces as a state stepped alone.
  SimState a(runtime), b(runtime);
  std::vector<Eigen::Vector3d> fa, fb;
  for (int ms = 0; ms <= 300; ++ms) {
    const double t = ms * 1e-3;
    a.StepHapticsUntil(t, [&](const HapticRecord& r) { fa.push_back(r.f_out_W); });
    if (ms % 3 == 0) b.StepHapticsUntil(t, [&](const HapticRecord& r) { fb.push_back(r.f_out_W); });
  }
  b.StepHapticsUntil(0.3, [&](const HapticRecord& r) { fb.push_back(r.f_out_W); });
  ASSERT_EQ(fa.size(), expected.size());
  ASSERT_EQ(fb.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(fa[i], expected[i]) << "step " << i;
    EXPECT_EQ(fb[i], expected[i]) << "step " << i;
  }
}

TEST_F(SceneRuntimeTest, ARestartReplaysWithoutARecast) {
  const SceneModel scene = Load(kDevice);
  const SceneRuntime runtime(scene);
  const SuperZBuffer* buffer = &runtime.buffer();
  const double build_seconds = runtime.build_stats().seconds;
  SimState state(runtime);
  const std::vector<Eigen::Vector3d> first = Forces(state, 0.3);
  state.Restart();
  EXPECT_EQ(state.haptic_steps(), 0);
  const std::vector<Eigen::Vector3d> again = Forces(state, 0.3);
  ASSERT_EQ(again.size(), first.size());
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(again[i], first[i]) << "step " << i;
  EXPECT_EQ(&runtime.buffer(), buffer);
  EXPECT_EQ(runtime.build_stats().seconds, build_seconds) << "a restart casts nothing";
}

TEST_F(SceneRuntimeTest, TheScenesStallHoldsUpTheStepsItCovers) {
  const SceneModel scene = Load(std::string(kDevice) + "stall = { at = 0.05, duration = 0.003 }\n");
  const SceneRuntime runtime(scene);
  SimState state(runtime);
  std::vector<double> missed;
  state.StepHapticsUntil(0.1, [&](const HapticRecord& r) {
    if (r.missed_deadline) missed.push_back(r.t);
  });
  ASSERT_EQ(missed.size(), 3u) << "a 3 ms stall misses three 1 ms ticks";
  EXPECT_NEAR(missed[0], 0.050, 1e-12);
  EXPECT_NEAR(missed[2], 0.052, 1e-12);
}

// A program's own device: it glides along +y at 60 mm/s from in front of the knee, into it.
class GlidingDevice final : public HapticDevice {
 public:
  GlidingDevice() : HapticDevice(TouchPreset().spec, SafetyLimits::FromPreset(TouchPreset())) {}
  int opened = 0;

 protected:
  void DoOpen(DeviceState* state) override {
    ++opened;
    state->p_WD = Eigen::Vector3d(23.5, -5, 23.5);
  }
  bool DoStep(double T, const Eigen::Vector3d&, const Eigen::Vector3d&, DeviceState* state,
              DeviceCounters*) override {
    state->p_WD.y() += 60.0 * T;
    return false;
  }
};

TEST_F(SceneRuntimeTest, AProgramsOwnDevicePlugsIn) {
  const SceneModel scene = Load("");  // no [device]: the program brings its own
  EXPECT_FALSE(SceneRuntime(scene).has_haptics()) << "as the scene says: no device, no runs";
  const SceneRuntime runtime(scene, {.haptics = RuntimeHaptics::kAlways});
  ASSERT_TRUE(runtime.has_haptics());
  auto owned = std::make_unique<GlidingDevice>();
  const GlidingDevice* device = owned.get();
  SimState state(runtime, std::move(owned));
  ASSERT_EQ(state.device(), device);
  EXPECT_EQ(device->opened, 1);
  const std::vector<Eigen::Vector3d> forces = Forces(state, 0.3);
  ASSERT_EQ(forces.size(), 301u);
  EXPECT_NEAR(forces.front().norm(), 0.0, 1e-12) << "in front of the knee, nothing";
  // Gliding in along +y, the knee pushes back along −y.
  EXPECT_LT(forces.back().y(), -0.1);

  // A restart keeps the program's device where it is (it is not re-opened) and starts the
  // clock and the proxies again there.
  state.Restart();
  EXPECT_EQ(state.device(), device);
  EXPECT_EQ(device->opened, 1);
  EXPECT_EQ(state.haptic_steps(), 0);
}

TEST_F(SceneRuntimeTest, ADeviceWithoutContactRunsIsRefused) {
  const SceneModel scene = Load("");
  const SceneRuntime runtime(scene);
  EXPECT_THROW(SimState(runtime, std::make_unique<GlidingDevice>()), std::invalid_argument);
}

TEST_F(SceneRuntimeTest, OtherRenderSettingsCastOtherLists) {
  const SceneModel scene = Load("");
  const SceneRuntime scenes(scene, {.haptics = RuntimeHaptics::kNone});
  RenderSettings coarse = scene.description.render;
  coarse.step = 2.0;
  const SceneRuntime other(scene, {.settings = coarse, .haptics = RuntimeHaptics::kNone});
  EXPECT_EQ(scenes.buffer().step, 1.0);
  EXPECT_EQ(other.buffer().step, 2.0);
  EXPECT_LT(other.build_stats().samples, scenes.build_stats().samples)
      << "twice the step: about half the samples";
}

}  // namespace
}  // namespace superz
