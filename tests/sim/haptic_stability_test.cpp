#include "superz/sim/haptic_step.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "superz/devices/trajectory_player.h"
#include "superz/devices/virtual_device.h"
#include "superz/devices/waypoint_script.h"
#include "tests/sim/phantom_lists.h"

// Closed-loop stability of the haptic step (DESIGN.md §7-8): a simulated device, held by a hand,
// presses the sphere phantom's front pole through HapticStepper. Where a test is about stability
// the hand has no damping of its own: a damped hand keeps walls far above a device's rating
// passive by itself, and the test could not fail.

namespace superz {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kT = 1e-3;   // s
constexpr double kTip = 1.5;  // mm, the built-in probe's tip radius
// At the front pole the surface faces the camera: the tip presses along the view, +y.
const Vector3d kIn = Vector3d::UnitY();
// The shaft points back out of the sphere: only the tip touches.
const Quaterniond kShaftOut = Quaterniond::FromTwoVectors(Vector3d::UnitZ(), -kIn);

const testing::PhantomLists& Sphere() {
  static const testing::PhantomLists lists(
      "sphere", "[[material]]\nname = \"bone\"\nlabel = 1\n[probe]\nmesh = \"probe\"\n");
  return lists;
}

// How deep (mm) the tip's sphere, centred at p_W on the pole's axis, is inside the phantom.
double AnalyticDepth(const Vector3d& p_W) {
  return testing::kSphereRadius + kTip - (p_W - testing::kSphereCentre).norm();
}

// The wall the stepper renders begins where the lists see the surface, a fraction of a sample
// step outside the phantom's (about 0.24 mm at the pole): depths below are measured from there.
double ListSurfaceDepth() {
  static const double depth = [] {
    const Vector3d p = testing::kSphereCentre - (testing::kSphereRadius + kTip) * kIn;
    return Sphere().contact->Nearest(p, 3.0, {1}).distance - kTip;
  }();
  return depth;
}

// The tip's centre `depth` mm inside the rendered wall at the pole (negative: outside), and back.
Vector3d AtDepth(double depth) {
  return testing::kSphereCentre -
         (testing::kSphereRadius + kTip - ListSurfaceDepth() - depth) * kIn;
}
double Depth(const Vector3d& p_W) { return AnalyticDepth(p_W) - ListSurfaceDepth(); }

SceneModel WithHaptics(double stiffness, double damping, double friction) {
  SceneModel scene = *Sphere().scene;
  MaterialHaptics& h = scene.materials[0].haptics;
  h.stiffness = stiffness;
  h.damping = damping;
  h.friction = friction;
  return scene;
}

HandParams SoftHand() {
  HandParams hand;
  hand.stiffness = 0.3;  // N/mm
  hand.damping = 0;
  return hand;
}

const std::vector<DevicePreset>& Presets() {
  static const std::vector<DevicePreset> presets = {TouchPreset(), FalconPreset(), Omega3Preset()};
  return presets;
}

// Touches of the pole in dynamic replay: the hand's target from 3 mm outside the wall to 1 mm
// outside, into `depth` mm in `press` s (minimum jerk, as WaypointScript moves it), held 0.3 s,
// and out again. `ends`: when each touch is over (s).
struct TouchReplay {
  Trajectory trajectory;
  std::vector<double> ends;
};

TouchReplay Touches(int touches, double depth, double press) {
  WaypointScript script;
  TouchReplay replay;
  double t = 0;
  const auto to = [&](double dt, double d) {
    t += dt;
    script.waypoints.push_back(Waypoint{t, AtDepth(d), kShaftOut});
  };
  to(0, -3);
  for (int i = 0; i < touches; ++i) {
    to(0.4, -1);
    to(press, depth);
    to(0.3, depth);
    to(0.5, -3);
    replay.ends.push_back(t);
  }
  for (int i = 0; i * kT <= t; ++i) {
    const HandPose pose = script.PoseAt(i * kT);
    replay.trajectory.AddSample(TrajectorySample{i * kT, pose.p_W, pose.R_W, 0, Vector3d::Zero()},
                                false, false);
  }
  return replay;
}

PlayerOptions DynamicReplay(const DevicePreset& preset) {
  PlayerOptions options;
  options.mode = ReplayMode::kDynamic;
  options.device.preset = preset;
  options.device.workspace_centre_W = AtDepth(0);
  options.device.hand = SoftHand();
  return options;
}

struct TouchRun {
  std::vector<int> transitions;    // (touches) into or out of contact
  std::vector<double> peak_force;  // (touches) N, output
  double max_command = 0;          // N, |f_W|
  double max_tick_move = 0;        // mm, sensed position in one tick
  double min_energy = 0;           // N·mm, the observer's, before each tick's correction
  DeviceCounters counters;
};

TouchRun RunTouches(const DevicePreset& preset, const TouchReplay& replay,
                    const HapticOptions& options = {}) {
  const SceneModel scene = WithHaptics(preset.spec.max_stiffness, 0, 0);
  TrajectoryPlayer player(replay.trajectory, DynamicReplay(preset));
  HapticStepper stepper(scene, Sphere().looks, *Sphere().camera, Sphere().buffer, preset.spec,
                        options);
  player.Open();
  TouchRun run;
  run.transitions.assign(replay.ends.size(), 0);
  run.peak_force.assign(replay.ends.size(), 0);
  bool was_in = false;
  Vector3d previous = player.position();
  for (int i = 0; !player.finished(); ++i) {
    const HapticRecord r = stepper.Step(player, i * kT, kT);
    const std::size_t touch = std::size_t(
        std::upper_bound(replay.ends.begin(), replay.ends.end(), r.t) - replay.ends.begin());
    if (touch >= replay.ends.size()) break;
    const bool in = r.spheres_in_contact > 0;
    if (in != was_in) ++run.transitions[touch];
    was_in = in;
    run.peak_force[touch] = std::max(run.peak_force[touch], r.f_out_W.norm());
    run.max_command = std::max(run.max_command, r.f_W.norm());
    run.max_tick_move = std::max(run.max_tick_move, (r.p_WT - previous).norm());
    previous = r.p_WT;
  }
  run.min_energy = stepper.passivity().min_energy();
  run.counters = player.counters();
  return run;
}

// Each preset at its rated stiffness, five brisk touches (the hand's target crosses the surface at
// about 14 mm/s), the stepper's defaults (coupling and controller on, 16 contact spheres).
TEST(HapticStability, PresetsAtTheirMaxStiffnessStayPassiveAndDoNotChatter) {
  constexpr double kDepth = 4;  // mm, of the touches' target
  const TouchReplay replay = Touches(5, kDepth, 0.5);
  for (const DevicePreset& preset : Presets()) {
    SCOPED_TRACE(preset.spec.name);
    const TouchRun run = RunTouches(preset, replay);
    // Held, the hand and the coupled wall share the target's depth as springs in series, less the
    // mechanism's friction: sliding in, it stops once the hand outpushes the wall by f_c or less.
    const double k = preset.spec.max_stiffness / 2, k_h = SoftHand().stiffness;
    const double held = k * (k_h * kDepth - preset.spec.physical_friction) / (k + k_h);
    // The observer learns of a tick's energy only once the tick is over: the environment can give
    // out at most |f|·|Δx| in that tick before the controller answers, and while the tick
    // velocity is within the encoders' noise (two counts) the controller damps a smoother,
    // later estimate. Below that, the deficit would be carried over from tick to tick, which the
    // controller exists to prevent (with it off the observer ends 3 to 11 times further down).
    const double epsilon =
        run.max_command *
        (run.max_tick_move + PassivityController::kNoiseCounts * preset.spec.position_resolution);
    EXPECT_GE(run.min_energy, -epsilon);
    for (std::size_t i = 0; i < replay.ends.size(); ++i) {
      SCOPED_TRACE(::testing::Message() << "touch " << i);
      EXPECT_EQ(run.transitions[i], 2) << "one contact, no chatter";
      EXPECT_GT(run.peak_force[i], 0.9 * held) << "the wall was felt";
    }
    EXPECT_EQ(run.counters.errors(), 0u);
  }
}

// A gentle touch (the hand's target crosses the surface at about 3.5 mm/s) does not chatter on the
// presets' quantised encoders. Where the wall's surface falls between two counts, the device
// creeping across a count boundary sees its tip jump one count Δ into the wall and the force jump
// by K·Δ (0.09 N on the Falcon's coupled 1.5 N/mm × 0.06 mm); without friction that kick threw it
// back across the boundary and the force dropped to zero, until the hand's push exceeded K·Δ (6
// contact transitions per touch on the Falcon, 4 on the omega.3). The mechanism's Coulomb friction
// takes that energy: Abbott & Okamura's wall is passive when f_c > K·Δ/2 (and b > K·T/2), which
// every preset's physical_friction meets at its rated stiffness.
TEST(HapticStability, GentleTouchesDoNotChatter) {
  const TouchReplay replay = Touches(5, 4.0, 2.0);
  for (const DevicePreset& preset : Presets()) {
    SCOPED_TRACE(preset.spec.name);
    const TouchRun run = RunTouches(preset, replay);
    for (std::size_t i = 0; i < replay.ends.size(); ++i)
      EXPECT_EQ(run.transitions[i], 2) << "touch " << i;
  }
}

// A mechanism for the virtual wall: mass (kg), physical damping b and the most damping it can
// render (N·s/mm), from a preset.
struct Mechanism {
  std::string name;
  double mass, damping, max_virtual_damping;
};

std::vector<Mechanism> Mechanisms() {
  std::vector<Mechanism> mechanisms;
  for (const DevicePreset& p : Presets())
    mechanisms.push_back(
        {p.spec.name, p.mass, p.spec.physical_damping, p.spec.max_virtual_damping});
  return mechanisms;
}

// Colgate & Schenkel's 1-D virtual wall through the project's own force model: the mechanism
// (exact encoders, no saturation, no safety: the bound is about sampling alone) is held by a hand
// spring of 0.05 N/mm, no damping, stretched 10 mm into the wall (a nearly constant 0.5 N push),
// and released at rest 30% of its equilibrium depth beyond the equilibrium. The wall is the
// stepper's spring-damper of stiffness K and damping B on the tip's proxy, coupling off, held by
// the zero-order hold at period T. Returns the peaks of the tip's depth (its local maxima), less
// the equilibrium depth, and the release's (mm).
struct WallRun {
  std::vector<double> peaks;
  double release = 0;
};

WallRun ReleaseIntoWall(const Mechanism& mech, double K, double B, double T, bool controller) {
  DevicePreset preset;
  preset.spec.name = mech.name;
  preset.spec.max_force = 1e9;
  preset.spec.max_stiffness = K;
  preset.spec.physical_damping = mech.damping;
  // Zero leaves B as it is; with the controller, the device's own cap (above every B here).
  preset.spec.max_virtual_damping = controller ? mech.max_virtual_damping : 0;
  preset.mass = mech.mass;
  VirtualDeviceOptions options;
  options.preset = preset;
  options.workspace_centre_W = AtDepth(0);
  options.hand.stiffness = 0.05;
  options.hand.damping = 0;
  constexpr double kReach = 10;  // mm, the hand's target beyond the surface
  const double equilibrium = options.hand.stiffness * kReach / (K + options.hand.stiffness);
  WallRun run;
  run.release = 0.3 * equilibrium;
  VirtualDevice device(options, SafetyLimits::None());
  device.PlaceAt(AtDepth(equilibrium + run.release), kShaftOut);
  device.SetHandTarget(AtDepth(kReach), kShaftOut);
  device.Open();
  const SceneModel scene = WithHaptics(K, B, 0);
  HapticOptions ho;
  ho.coupling = false;
  ho.passivity_control = controller;
  ho.contact_spheres = 1;
  HapticStepper stepper(scene, Sphere().looks, *Sphere().camera, Sphere().buffer, preset.spec, ho);
  double before = equilibrium + run.release, now = before;
  for (int i = 0; i * T < 2.0; ++i) {
    stepper.Step(device, i * T, T);
    const double next = Depth(device.dynamics().position());
    if (now > before && now >= next) run.peaks.push_back(now - equilibrium);
    before = now;
    now = next;
  }
  return run;
}

// An overdamped release has no peak: nothing beyond the equilibrium.
double Highest(const std::vector<double>& peaks) {
  return peaks.empty() ? 0 : *std::max_element(peaks.begin(), peaks.end());
}
double Last(const std::vector<double>& peaks) { return peaks.empty() ? 0 : peaks.back(); }

// The grid: b, m from the three presets × T ∈ {0.5, 1, 2} ms × B ∈ {0, b/5} × K chosen for
// r = (K·T/2 + |B|) / b ∈ {0.25, 0.5, 0.9, 2, 4}. Detection, on the peaks after the release:
//  - settles (r < 1): no peak reaches the release's amplitude (the energy never comes back), and
//    where the bound holds twice over (r ≤ 0.5) the last peak is below a tenth of it;
//  - rings (r ≥ 2): the peaks grow past 4× the release's and are still there at the end.
// (A positive B damps the contact's own mode: only where K·T/2 alone passes b + B does the ring
// grow, which here holds in every cell with r ≥ 2; a B of b with r = 2 breaks the bound yet
// settles. Colgate's bound is for passivity against any hand, not for this one.)
TEST(HapticStability, ColgateBoundSeparatesSettlingWallsFromRingingOnes) {
  for (const Mechanism& mech : Mechanisms())
    for (double T : {0.5e-3, 1e-3, 2e-3})
      for (double beta : {0.0, 0.2})
        for (double r : {0.25, 0.5, 0.9, 2.0, 4.0}) {
          const double B = beta * mech.damping;
          const double K = 2 * (r * mech.damping - B) / T;
          SCOPED_TRACE(::testing::Message()
                       << mech.name << " T " << T << " K " << K << " B " << B << " r " << r);
          const WallRun run = ReleaseIntoWall(mech, K, B, T, false);
          const double highest = Highest(run.peaks), last = Last(run.peaks);
          if (r < 1) {
            EXPECT_LT(highest, run.release);
            if (r <= 0.5) {
              EXPECT_LT(last, 0.1 * run.release);
            }
          } else {
            EXPECT_GT(highest, 4 * run.release);
            EXPECT_GT(last, 4 * run.release);
          }
        }
}

// The ringing cells above, with the passivity controller on (damping capped at the preset's max
// virtual damping): the release's oscillation only decays.
TEST(HapticStability, PassivityControllerHoldsWallsBeyondTheColgateBound) {
  for (const Mechanism& mech : Mechanisms())
    for (double T : {0.5e-3, 1e-3, 2e-3})
      for (double beta : {0.0, 0.2})
        for (double r : {2.0, 4.0}) {
          const double B = beta * mech.damping;
          const double K = 2 * (r * mech.damping - B) / T;
          SCOPED_TRACE(::testing::Message()
                       << mech.name << " T " << T << " K " << K << " B " << B << " r " << r);
          const WallRun run = ReleaseIntoWall(mech, K, B, T, true);
          EXPECT_LT(Highest(run.peaks), run.release);
          EXPECT_LT(Last(run.peaks), 0.1 * run.release);
        }
}

// A wall 10× the preset's rated stiffness reaches the device as it is (coupling off); the
// passivity controller alone holds it through the five touches.
TEST(HapticStability, TenTimesTheMaxStiffnessStaysBounded) {
  constexpr double kDepth = 4;  // mm, of the touches' target
  const TouchReplay replay = Touches(5, kDepth, 0.5);
  for (const DevicePreset& preset : Presets()) {
    SCOPED_TRACE(preset.spec.name);
    const SceneModel scene = WithHaptics(10 * preset.spec.max_stiffness, 0, 0);
    TrajectoryPlayer player(replay.trajectory, DynamicReplay(preset));
    HapticOptions options;
    options.coupling = false;
    HapticStepper stepper(scene, Sphere().looks, *Sphere().camera, Sphere().buffer, preset.spec,
                          options);
    EXPECT_EQ(stepper.stiffness_warnings().size(), 1u);
    player.Open();
    // The hand pushes with at most k_h·depth, while the device is at the surface, and its spring
    // then holds ½·k_h·depth². Bounds: no deeper than that push would hold the device in a wall
    // of the rated stiffness (ten times what this wall gives held), and no more kinetic energy
    // than the hand's spring holds. Without the controller the device rings past both.
    const double push = SoftHand().stiffness * kDepth;
    const double deepest = push / preset.spec.max_stiffness;
    const double most_energy = 0.5 * SoftHand().stiffness * kDepth * kDepth;
    double max_force = 0, max_depth = 0, max_energy = 0;
    bool finite = true;
    for (int i = 0; !player.finished(); ++i) {
      const HapticRecord r = stepper.Step(player, i * kT, kT);
      finite = finite && r.f_out_W.allFinite() && player.dynamics().position().allFinite();
      max_force = std::max(max_force, r.f_out_W.norm());
      max_depth = std::max(max_depth, Depth(player.dynamics().position()));
      max_energy = std::max(max_energy, player.dynamics().kinetic_energy());
    }
    EXPECT_TRUE(finite);
    EXPECT_LE(max_force, preset.spec.max_force);
    EXPECT_LT(max_depth, deepest);
    EXPECT_LT(max_energy, most_energy);
    EXPECT_EQ(player.counters().nan_commands + player.counters().nan_poses, 0u);
    EXPECT_GT(stepper.passivity().acted_steps(), 0u);
  }
}

// The device starts with its tip inside the sphere, held there by a firm hand: zero force for
// the safety's 20 ms hold-off although the stepper commands one, a linear ramp over 100 ms
// (DESIGN.md §7, ForceSafety), then the coupled wall's force k·k_c/(k + k_c) · depth, or the max
// force where that is more, out of the sphere.
TEST(HapticStability, StartInContactHoldsOffThenRampsToTheWallsForce) {
  constexpr double kHoldOff = 0.02, kRamp = 0.1;  // s
  struct Case {
    DevicePreset preset;
    double depth;  // mm, at the start
  };
  for (const Case& c : {Case{TouchPreset(), 2}, Case{FalconPreset(), 2}, Case{Omega3Preset(), 2},
                        Case{FalconPreset(), 8}, Case{Omega3Preset(), 8}}) {
    const DeviceSpec& spec = c.preset.spec;
    SCOPED_TRACE(::testing::Message() << spec.name << " from " << c.depth << " mm");
    const double K = spec.max_stiffness;
    const double coupled = K * K / (K + K);
    // Frictionless: the force is the wall's alone (a friction cone would tilt it by up to
    // atan μ wherever the device has slid while the proxy stuck).
    const SceneModel scene = WithHaptics(K, MaterialHaptics{}.damping, 0.0);
    VirtualDeviceOptions options;
    options.preset = c.preset;
    options.workspace_centre_W = AtDepth(0);
    options.hand.stiffness = 5;  // N/mm
    VirtualDevice device(options);
    device.PlaceAt(AtDepth(c.depth), kShaftOut);
    device.Open();
    // The tip alone: 8 mm deep, the shaft's spheres behind it would press too.
    HapticOptions ho;
    ho.contact_spheres = 1;
    HapticStepper stepper(scene, Sphere().looks, *Sphere().camera, Sphere().buffer, spec, ho);
    const int hold_off = int(std::lround(kHoldOff / kT)), ramp = int(std::lround(kRamp / kT));
    const int settled = hold_off + ramp + 200, end = settled + 100;
    double force = 0, expected = 0;  // N, means over the last 100 ms
    for (int i = 0; i < end; ++i) {
      const HapticRecord r = stepper.Step(device, i * kT, kT);
      const double commanded = std::min(r.f_W.norm(), spec.max_force);
      SCOPED_TRACE(::testing::Message() << "tick " << i);
      if (i < hold_off) {
        ASSERT_GT(commanded, 0.1);
        ASSERT_EQ(r.f_out_W.norm(), 0.0);
      } else if (i < hold_off + ramp) {
        ASSERT_NEAR(r.f_out_W.norm(), double(i - hold_off) / ramp * commanded, 1e-9);
      } else if (i >= settled) {
        // Within 2°: the controller damps the windowed velocity of encoder flips, not the flips.
        ASSERT_GT(-r.f_out_W.normalized().dot(kIn), std::cos(2 * kPi / 180));
        force += r.f_out_W.norm() / (end - settled);
        expected += std::min(spec.max_force, coupled * Depth(r.p_WT)) / (end - settled);
      }
    }
    // Within 2%, over the last 100 ms: the passivity controller's damping on single encoder counts
    // made the omega.3's force flicker tick to tick (PassivityControllerIsQuietAtRestInContact).
    EXPECT_NEAR(force, expected, 0.02 * expected);
    EXPECT_EQ(device.counters().held_off, std::uint64_t(hold_off));
    EXPECT_EQ(device.counters().errors(), 0u);
  }
}

// At rest in contact the force holds still: the omega.3 held 2 mm into its rated wall sits on a
// boundary between encoder counts. Without the mechanism's friction its sensed position flipped by
// a count q = 0.01 mm, which the controller read as q/T = 10 mm/s and damped at its cap, a 0.3 N
// pulse (a 0.66 N swing; 0.11 N once the controller damped the windowed velocity within encoder
// noise). With the mechanism's friction the device stays within its count and the force within
// the encoders' own 2 counts × k.
TEST(HapticStability, PassivityControllerIsQuietAtRestInContact) {
  const DevicePreset preset = Omega3Preset();
  const double K = preset.spec.max_stiffness;
  const SceneModel scene = WithHaptics(K, MaterialHaptics{}.damping, MaterialHaptics{}.friction);
  VirtualDeviceOptions options;
  options.preset = preset;
  options.workspace_centre_W = AtDepth(0);
  options.hand.stiffness = 5;
  VirtualDevice device(options);
  device.PlaceAt(AtDepth(2), kShaftOut);
  device.Open();
  HapticOptions ho;
  ho.contact_spheres = 1;
  HapticStepper stepper(scene, Sphere().looks, *Sphere().camera, Sphere().buffer, preset.spec, ho);
  double lo = INFINITY, hi = 0;
  for (int i = 0; i < 400; ++i) {
    const HapticRecord r = stepper.Step(device, i * kT, kT);
    if (i < 300) continue;
    lo = std::min(lo, r.f_out_W.norm());
    hi = std::max(hi, r.f_out_W.norm());
  }
  const double coupled = K / 2;  // N/mm, the rated wall in series with the coupling
  EXPECT_LE(hi - lo, 2 * coupled * preset.spec.position_resolution);
}

// In contact, the material's stiffness jumps from 0.1 N/mm to 5 N/mm (the stepper is rebuilt
// for the new material and Reset on the device where it is; the device is not reopened): the
// coupled wall's force step is shaped, nothing trips or saturates, and the wall holds.
TEST(HapticStability, StiffnessJumpInContactDoesNotTrip) {
  const SceneModel soft = WithHaptics(0.1, MaterialHaptics{}.damping, MaterialHaptics{}.friction);
  const SceneModel hard = WithHaptics(5.0, MaterialHaptics{}.damping, MaterialHaptics{}.friction);
  for (const DevicePreset& preset : Presets()) {
    SCOPED_TRACE(preset.spec.name);
    VirtualDeviceOptions options;
    options.preset = preset;
    options.workspace_centre_W = AtDepth(0);
    options.hand = SoftHand();
    VirtualDevice device(options);
    device.PlaceAt(AtDepth(-1), kShaftOut);
    device.SetHandTarget(AtDepth(4), kShaftOut);
    device.Open();
    const Camera& camera = *Sphere().camera;
    HapticStepper before(soft, Sphere().looks, camera, Sphere().buffer, preset.spec);
    HapticStepper after(hard, Sphere().looks, camera, Sphere().buffer, preset.spec);
    constexpr int kJump = 1500, kEnd = 3000;  // ticks
    double max_force = 0, max_change = 0, previous = 0;
    int last_out_of_contact = -1;
    for (int i = 0; i < kEnd; ++i) {
      if (i == kJump) {
        ASSERT_GT(Depth(device.position()), 1.0) << "in contact before the jump";
        after.Reset(device);
      }
      const HapticRecord r = (i < kJump ? before : after).Step(device, i * kT, kT);
      const double f = r.f_out_W.norm();
      max_force = std::max(max_force, f);
      max_change = std::max(max_change, std::abs(f - previous));
      previous = f;
      if (r.spheres_in_contact == 0) last_out_of_contact = i;
    }
    const DeviceCounters& counters = device.counters();
    EXPECT_EQ(counters.velocity_trips, 0u);
    EXPECT_EQ(counters.reengagements, 0u);
    EXPECT_EQ(counters.errors(), 0u);
    const double hold_off = device.safety().limits().engage_hold_off;
    EXPECT_EQ(counters.held_off, std::uint64_t(std::lround(hold_off / kT))) << "only after Open";
    EXPECT_EQ(counters.saturated, 0u);
    EXPECT_LE(max_force, preset.spec.max_force);
    EXPECT_LE(max_change, preset.max_force_step * (1 + 1e-12));
    EXPECT_LT(last_out_of_contact, kEnd - 500) << "the stiff wall holds the last 0.5 s";
  }
}

}  // namespace
}  // namespace superz
