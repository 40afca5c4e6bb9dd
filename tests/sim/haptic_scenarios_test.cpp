// The haptic scenarios of scenes/trajectories on the default knee scene, each run as `superz run`
// runs it and checked against the phantom's analytic shape (the ground truth), not against a
// second estimate from the lists: from behind, obliquely, from the side, through the skin at its
// yield force and at 5 m/s, a press on bone at 10× the device's rated stiffness in dynamic
// replay, and a stall.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "superz/geometry/surface_distance.h"
#include "superz/sim/contact_spheres.h"
#include "superz/sim/haptic_step.h"
#include "superz/sim/scene.h"
#include "superz/sim/simulation.h"
#include "tests/support/csv_table.h"
#include "tests/support/read_file.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

namespace fs = std::filesystem;

constexpr int kTibia = 1, kSkin = 5;  // material ids of scenes/default.toml

using testing::ReadFile;

// One step of haptics.csv, the fields these tests read.
struct Step {
  double t = 0;
  Eigen::Vector3d device = Eigen::Vector3d::Zero(), proxy = Eigen::Vector3d::Zero();
  bool contact = false;
  int material = -1;
  double penetration = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  int spheres_in_contact = 0, yields = 0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), output = Eigen::Vector3d::Zero();
  bool missed_deadline = false;
};

struct Scenario {
  std::unique_ptr<SceneModel> scene;
  std::vector<Step> steps;
  nlohmann::json summary;
  double tip_radius = 0;  // mm, the tip's contact sphere

  // The analytic signed distance of material m at p (mm, < 0 inside).
  double Sdf(int m, const Eigen::Vector3d& p) const {
    return scene->materials[std::size_t(m)].signed_distance(p);
  }
  Eigen::Vector3d TrueNormal(int m, const Eigen::Vector3d& p) const {
    return NearestOnAnalytic(scene->materials[std::size_t(m)].signed_distance, p).normal_W;
  }
};

// Runs scenes/default.toml with the trajectory and overrides, as `superz run` does.
Scenario RunScenario(const std::string& name, const std::string& trajectory,
                     std::vector<std::string> overrides = {}) {
  overrides.push_back("device.trajectory=trajectories/" + trajectory + ".csv");
  Scenario s;
  s.scene = std::make_unique<SceneModel>(LoadScene(
      ParseSceneFile(fs::path(SUPERZ_SOURCE_DIR) / "scenes" / "default.toml", overrides)));
  const testing::TempDir dir("scenario_" + name);
  const fs::path out = dir / "out";
  Simulation(*s.scene).Run({out, false, std::nullopt});
  s.summary = nlohmann::json::parse(ReadFile(out / "summary.json"));
  s.tip_radius =
      ContactSpheresAlongAxis(*s.scene->probe_mesh, s.scene->description.probe->contact_spheres)
          .front()
          .radius;
  const testing::CsvTable csv = testing::ParseCsv(ReadFile(out / "haptics.csv"));
  const auto column = [&](const char* n) { return csv.Column(n); };
  const std::size_t x = column("x"), px = column("proxy_x"), contact = column("contact"),
                    material = column("material"), pen = column("penetration"), nx = column("nx"),
                    spheres = column("spheres_in_contact"), yields = column("yields"),
                    fx = column("fx"), fo = column("fx_out"), missed = column("missed_deadline");
  for (const auto& row : csv.rows) {
    const auto num = [&](std::size_t i) { return std::stod(row[i]); };
    const auto vec = [&](std::size_t i) { return Eigen::Vector3d(num(i), num(i + 1), num(i + 2)); };
    Step st;
    st.t = num(0);
    st.device = vec(x);
    st.proxy = vec(px);
    st.contact = row[contact] == "1";
    st.material = std::stoi(row[material]);
    st.penetration = num(pen);
    st.normal = vec(nx);
    st.spheres_in_contact = std::stoi(row[spheres]);
    st.yields = std::stoi(row[yields]);
    st.force = vec(fx);
    st.output = vec(fo);
    st.missed_deadline = row[missed] == "1";
    s.steps.push_back(st);
  }
  return s;
}

double AngleDegrees(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

// Behind the tibia (the side away from the camera, seen by the lists only as runs' backs): the
// tip's proxy rests on the true surface and the force points out of the bone, toward +y.
TEST(HapticScenarios, FromBehindTheForcePointsOutOfTheBone) {
  const Scenario s = RunScenario("behind", "behind_tibia");
  int touching = 0;
  for (const Step& st : s.steps) {
    if (!st.contact || st.material != kTibia) continue;
    ++touching;
    SCOPED_TRACE(::testing::Message() << "t = " << st.t);
    EXPECT_LT(AngleDegrees(st.normal, s.TrueNormal(kTibia, st.proxy)), 2.0);
    EXPECT_GT(st.force.y(), 0.0) << "the force pushes into the bone";
    EXPECT_NEAR(s.Sdf(kTibia, st.proxy), s.tip_radius, 0.1) << "the proxy is on the surface";
  }
  EXPECT_GT(touching, 1000);
}

// Around the tibia up to 60° from the view: the proxy on the true surface within 0.1 mm, so the
// spring k·(proxy − device) is k·depth within 10 % at the trajectory's 1 mm, and the normal
// within 5° of the analytic one in 99 % of the steps. The rest (0.3 %, up to 5.6°) is the
// volume's own: the trilinear 0.5-isosurface of a box-filtered occupancy ripples by up to
// 0.09 mm at the voxel scale, and a 5 × 5 pixel fit does not average all of it away.
TEST(HapticScenarios, AnObliqueSlideFollowsTheTrueSurface) {
  const Scenario s = RunScenario("oblique", "oblique_slide");
  const Eigen::Vector3d view = s.scene->description.camera.at - s.scene->description.camera.from;
  std::vector<double> errors, moved;  // degrees, per step and per step where the proxy moved
  double steepest = 0;
  Eigen::Vector3d last = Eigen::Vector3d::Constant(NAN);
  for (const Step& st : s.steps) {
    if (!st.contact || st.material != kTibia) continue;
    SCOPED_TRACE(::testing::Message() << "t = " << st.t);
    const Eigen::Vector3d n = s.TrueNormal(kTibia, st.proxy);
    steepest = std::max(steepest, 180.0 - AngleDegrees(n, view));
    errors.push_back(AngleDegrees(st.normal, n));
    if (st.proxy != last) moved.push_back(errors.back());
    last = st.proxy;
    EXPECT_LT(errors.back(), 6.0);
    EXPECT_NEAR(s.Sdf(kTibia, st.proxy), s.tip_radius, 0.1);
  }
  ASSERT_GT(errors.size(), 3000u);
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() * 99 / 100], 5.0);
  // Typically a degree off, the occupancy's own ripple: the median over the surface points
  // visited, not over steps, since the device's friction holds it still through the script's
  // holds (hundreds of steps on one point) and a median over steps would measure where the script
  // halts. Measured 1.03° (0.97° on the frictionless recording).
  std::sort(moved.begin(), moved.end());
  EXPECT_LT(moved[moved.size() / 2], 1.5);
  EXPECT_GT(steepest, 55.0) << "the slide reached surfaces 60° from the view";
}

// Square to the view (a silhouette of the lists): the normal is the side's, +x.
TEST(HapticScenarios, FromTheSideTheNormalIsTheSides) {
  const Scenario s = RunScenario("side", "side_entry");
  int touching = 0;
  for (const Step& st : s.steps) {
    if (!st.contact || st.material != kTibia) continue;
    ++touching;
    SCOPED_TRACE(::testing::Message() << "t = " << st.t);
    EXPECT_LT(AngleDegrees(st.normal, s.TrueNormal(kTibia, st.proxy)), 5.0);
    EXPECT_GT(st.force.x(), 0.0);
    // The lists know a silhouette to half a pixel (0.27 mm here).
    EXPECT_NEAR(s.Sdf(kTibia, st.proxy), s.tip_radius, 0.3);
  }
  EXPECT_GT(touching, 1000);
}

// Pressed slowly, the skin holds the tip until the tip's own force k·depth passes its yield force
// (0.8 N at the coupled stiffness), then lets it through, and not before. (The tilted shaft
// presses the skin too; each of its spheres yields at its own force.)
TEST(HapticScenarios, TheSkinYieldsAtItsYieldForceAndNotBelow) {
  const Scenario s = RunScenario("puncture", "puncture_skin");
  const double k = 0.1 * 0.4 / (0.1 + 0.4);  // skin in series with the Touch's max stiffness
  const double yield = 0.8;
  bool punctured = false, through = false;
  for (const Step& st : s.steps) {
    SCOPED_TRACE(::testing::Message() << "t = " << st.t);
    if (!punctured) {
      if (st.contact) {
        EXPECT_EQ(st.material, kSkin);
      }
      if (k * st.penetration > yield) {
        punctured = true;
        EXPECT_GE(st.yields, 1) << "the tip yields in the step its force passes the yield force";
        EXPECT_LT(k * st.penetration, yield + 0.01) << "and not later";
      }
    } else {
      through = through || s.Sdf(kSkin, st.proxy) < -s.tip_radius;
    }
  }
  EXPECT_TRUE(punctured);
  EXPECT_TRUE(through) << "the tip's proxy went into the skin";
}

// Across the skin at 5 m/s, 5 mm a step: the tip's proxy stops on the skin's outer surface (it
// does not pass through its 4 mm between two steps) until the skin yields.
TEST(HapticScenarios, AtFiveMetresASecondTheProxyStopsOnTheOuterSkin) {
  const Scenario s = RunScenario("strike", "skin_strike");
  int on_skin = 0;
  for (const Step& st : s.steps) {
    if (st.yields > 0) break;
    if (!st.contact) continue;
    ++on_skin;
    SCOPED_TRACE(::testing::Message() << "t = " << st.t);
    EXPECT_EQ(st.material, kSkin);
    EXPECT_NEAR(s.Sdf(kSkin, st.proxy), s.tip_radius, 0.1);
    EXPECT_LT(st.proxy.y(), 19.5) << "in front of the outer surface";
  }
  EXPECT_GE(on_skin, 1);
  // 5 mm a step is faster than the device's safety allows: it trips, counted, and re-engages.
  EXPECT_GE(s.summary["device_counters"]["velocity_trips"].get<int>(), 1);
}

// The tibia at 10× the Touch's rated stiffness, pressed by the virtual hand in dynamic replay:
// the coupling and the passivity controller keep it passive, bounded and without chatter.
TEST(HapticScenarios, BoneAtTenTimesTheRatedStiffnessStaysStable) {
  const Scenario s = RunScenario("stiff", "press_hard",
                                 {"material.tibia.haptics.stiffness=4.0", "device.replay=dynamic"});
  EXPECT_EQ(s.summary["device_counters"]["errors"], 0);
  int entries = 0;
  bool before = false;
  double deepest = 0, pressed = 0;  // mm, the tip in the bone; its sphere below the proxy
  for (const Step& st : s.steps) {
    ASSERT_TRUE(st.output.allFinite());
    EXPECT_LE(st.output.norm(), 3.3 + 1e-9) << "t = " << st.t;
    const bool touching = st.contact && st.material == kTibia;
    entries += touching && !before;
    before = touching;
    if (touching) deepest = std::max(deepest, -s.Sdf(kTibia, st.device));
    if (touching) pressed = std::max(pressed, st.penetration);
  }
  EXPECT_EQ(entries, 1) << "one touch, one contact: no chatter";
  EXPECT_LT(deepest, 3.0) << "the device does not sink into the bone";
  // The observer's deficit stays within twice the energy the press stored, k·d²/2 at the coupled
  // stiffness: positions quantised to the Touch's 0.055 mm make it creep by k·q² a count flip
  // (what the mechanism's own damping takes), while an unstable contact would run away.
  const double k = 4.0 * 0.4 / (4.0 + 0.4);
  EXPECT_GT(s.summary["passivity"]["min_energy_nmm"].get<double>(), -k * pressed * pressed);
}

// A 3 ms stall in contact: three ticks of zero force, counted as missed deadlines, then the
// force is back at once, with no trip and no hold-off.
TEST(HapticScenarios, AStallIsThreeMissedDeadlinesAndTheForceComesBack) {
  const Scenario s = RunScenario("stall", "touch_tibia", {"sim.stall={at=5.0,duration=0.003}"});
  EXPECT_EQ(s.summary["device_counters"]["missed_deadlines"], 3);
  EXPECT_EQ(s.summary["device_counters"]["velocity_trips"], 0);
  for (const Step& st : s.steps) {
    if (st.t < 4.99 || st.t > 5.01) continue;
    SCOPED_TRACE(::testing::Message() << "t = " << st.t);
    const bool stalled = st.t > 5.0 - 1e-9 && st.t < 5.003 - 1e-9;
    EXPECT_EQ(st.missed_deadline, stalled);
    if (stalled)
      EXPECT_EQ(st.output.norm(), 0.0);
    else
      EXPECT_GT(st.output.norm(), 0.5) << "in contact, before and after";
  }
}

}  // namespace
}  // namespace superz
