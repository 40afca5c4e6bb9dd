// Haptic step benchmark (issue 13; DESIGN.md §7-8, §10) on the knee phantom (scenes/default.toml)
// and the solids (scenes/solids.toml, with the built-in probe added):
//  - HapticStep: HapticStepper::Step with 16 contact spheres, a VirtualDevice whose hand follows a
//    trajectory (the knee's touch_tibia.csv, the default scene's, and two that keep contact,
//    slide_bone.csv and press_hard.csv; on the solids a slide over the sphere made here): each
//    step's own time as median, p99 and max (µs), the steps over T/2, and the heap allocations
//    per step (operator new is counted: must be 0);
//  - ProxyUpdates: the proxies alone (GodObject::Update of every sphere) on the goals that run
//    gave; Nearest and MaterialAt: ListContact's queries alone at those goals;
//  - ListNearest and AnalyticNearest: the lists' nearest surface against the ground truth
//    (NearestOnAnalytic on the phantom's exact signed distance) at points up to 2 mm either side
//    of every material's surface: each side's cost, and the lists' depth and normal errors.
// --superz_smoke: 64³ phantoms at 128² (ctest), with --benchmark_min_time=0.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench/bench_flags.h"
#include "superz/devices/trajectory_io.h"
#include "superz/devices/virtual_device.h"
#include "superz/geometry/phantom.h"
#include "superz/geometry/surface_distance.h"
#include "superz/render/superz_builder.h"
#include "superz/sim/haptic_step.h"
#include "superz/sim/scene.h"
#include "tests/allocation_counter.h"

namespace superz {
namespace {

bool g_smoke = false;

constexpr double kT = 1e-3;  // s, the scenes' 1 kHz haptic rate
constexpr double kPi = 3.14159265358979323846;
const std::filesystem::path kScenes = std::filesystem::path(SUPERZ_SOURCE_DIR) / "scenes";

// A scene's lists and what its contact queries need, built once per process.
struct Lists {
  std::unique_ptr<SceneModel> scene;
  std::unique_ptr<Camera> camera;
  std::vector<RenderMaterial> materials;
  SuperZBuffer buffer;

  Lists(const std::string& file, std::vector<std::string> overrides) {
    if (g_smoke) {
      // 64³ over the same millimetres: the layouts, and so the trajectories, are unchanged.
      const PhantomSpec full = *ParseSceneFile(kScenes / file).volume.phantom;
      const double spacing = full.spacing.x() * full.size.x() / 64;
      overrides.insert(overrides.end(),
                       {"volume.size=[64, 64, 64]",
                        "volume.spacing=[" + std::to_string(spacing) + ", " +
                            std::to_string(spacing) + ", " + std::to_string(spacing) + "]",
                        "render.width=128", "render.height=128"});
    }
    scene = std::make_unique<SceneModel>(LoadScene(ParseSceneFile(kScenes / file, overrides)));
    camera = std::make_unique<Camera>(scene->description.camera);
    materials = RenderMaterials(*scene);
    buffer = SuperZBuilder(*camera, scene->description.render, {.threads = 2}).Build(materials);
  }
};

const Lists& Knee() {
  static const Lists lists("default.toml", {});
  return lists;
}
const Lists& Solids() {
  static const Lists lists("solids.toml", {"probe.mesh=probe"});
  return lists;
}

// The solids' sphere (phantom.cpp: centre C + L·(−0.10, −0.10, 0.05), radius 0.20 L).
void SolidsSphere(const SceneModel& scene, Eigen::Vector3d* centre, double* radius) {
  const PhantomSpec& spec = *scene.description.volume.phantom;
  const Eigen::Vector3d C =
      0.5 * (spec.size.cast<double>() - Eigen::Vector3d::Ones()).cwiseProduct(spec.spacing);
  const double L = spec.size.cast<double>().cwiseProduct(spec.spacing).minCoeff();
  *centre = C + L * Eigen::Vector3d(-0.10, -0.10, 0.05);
  *radius = 0.20 * L;
}

// The tip 1 mm into the sphere's front, sliding 40° either way about z and back in 6 s, the shaft
// tilted back as on the knee (45° about x: towards the eye and up), at 250 Hz as the recordings.
Trajectory SlideOverSphere(const SceneModel& scene) {
  Eigen::Vector3d centre;
  double radius;
  SolidsSphere(scene, &centre, &radius);
  constexpr double kTip = 1.5, kDepth = 1.0;  // mm: the probe's radius, the press
  Trajectory slide;
  for (int i = 0; i <= 1500; ++i) {
    TrajectorySample s;
    s.t = i * 0.004;
    const double a = 40 * kPi / 180 * std::sin(2 * kPi * s.t / 6.0);
    s.p_WD = centre + (radius + kTip - kDepth) * Eigen::Vector3d(std::sin(a), -std::cos(a), 0);
    s.R_WD = Eigen::Quaterniond(0.923879533, 0.382683432, 0, 0);
    slide.AddSample(s, false, false);
  }
  return slide;
}

// A device on a trajectory: the VirtualDevice's hand follows it (dynamic replay), so contact
// forces push back as they would on the hand.
struct Rig {
  const Lists& lists;
  Trajectory trajectory;
  VirtualDevice device;
  HapticStepper stepper;

  Rig(const Lists& l, Trajectory t)
      : lists(l),
        trajectory(std::move(t)),
        device([&] {
          VirtualDeviceOptions o;
          o.workspace_centre_W = trajectory.p_WD.front();
          return o;
        }()),
        stepper(*l.scene, l.materials, *l.camera, l.buffer, device.spec()) {
    device.Open();
    Restart();
  }
  void Restart() {
    device.PlaceAt(trajectory.p_WD.front(), trajectory.R_WD.front());
    stepper.Reset(device);
  }
  // One haptic step at step index k along the trajectory (wrapped), the hand on its pose.
  HapticRecord Step(long k) {
    const double t = trajectory.start_time() + double(k) * kT;
    const TrajectorySample s = trajectory.SampleAt(t);
    device.SetHandTarget(s.p_WD, s.R_WD);
    return stepper.Step(device, t, kT);
  }
  long steps() const { return long(std::floor(trajectory.duration() / kT)) + 1; }
};

// "knee/<trajectory>" (a recording in scenes/trajectories) or "solids/slide".
std::unique_ptr<Rig> MakeRig(const std::string& name) {
  if (name.starts_with("knee/"))
    return std::make_unique<Rig>(
        Knee(), ReadTrajectory((kScenes / "trajectories" / (name.substr(5) + ".csv")).string()));
  return std::make_unique<Rig>(Solids(), SlideOverSphere(*Solids().scene));
}

// The spheres' goals (device sphere centres, W, mm) at every step of one replay: (steps × spheres).
struct Goals {
  int spheres = 0;
  std::vector<Eigen::Vector3d> points;
};
const Goals& GoalsOf(const std::string& name) {
  static std::vector<std::pair<std::string, Goals>> cache;
  for (const auto& [n, g] : cache)
    if (n == name) return g;
  std::unique_ptr<Rig> rig = MakeRig(name);
  Goals goals;
  goals.spheres = int(rig->stepper.spheres().size());
  const long n = g_smoke ? 50 : rig->steps();
  for (long k = 0; k < n; ++k) {
    const Eigen::Quaterniond R = rig->device.rotation().normalized();
    for (const ContactSphere& s : rig->stepper.spheres())
      goals.points.push_back(rig->device.position() + R * s.centre_P);
    rig->Step(k);
  }
  cache.emplace_back(name, std::move(goals));
  return cache.back().second;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const std::size_t i = std::min(v.size() - 1, std::size_t(q * double(v.size())));
  std::nth_element(v.begin(), v.begin() + long(i), v.end());
  return v[i];
}

double Mean(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return v.empty() ? 0 : sum / double(v.size());
}

void BM_HapticStep(benchmark::State& state, const std::string& name) {
  std::unique_ptr<Rig> rig = MakeRig(name);
  std::vector<double> step_us(std::size_t(state.max_iterations)),
      query_us(std::size_t(state.max_iterations));
  const std::uint64_t over_half_before = rig->stepper.totals().steps_over_half_period;
  long allocations = 0, contact_steps = 0, queries = 0, k = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    if (k == rig->steps()) {  // the trajectory again from its start
      state.PauseTiming();
      rig->Restart();
      k = 0;
      state.ResumeTiming();
    }
    const long before = testing::Allocations();
    const HapticRecord r = rig->Step(k++);
    allocations += testing::Allocations() - before;
    step_us[i] = r.step_seconds * 1e6;
    query_us[i++] = r.query_seconds * 1e6;
    contact_steps += r.spheres_in_contact > 0;
    queries += r.queries;
  }
  step_us.resize(i);
  query_us.resize(i);
  const double n = double(std::max<std::size_t>(i, 1));
  state.counters["median_us"] = Percentile(step_us, 0.5);
  state.counters["p99_us"] = Percentile(step_us, 0.99);
  state.counters["max_us"] = Percentile(step_us, 1.0);
  state.counters["query_median_us"] = Percentile(query_us, 0.5);
  state.counters["over_T/2"] =
      double(rig->stepper.totals().steps_over_half_period - over_half_before);
  state.counters["allocs/step"] = double(allocations) / n;
  state.counters["contact"] = double(contact_steps) / n;
  state.counters["queries/step"] = double(queries) / n;
}

// Every sphere's proxy, copied from a stepper (same materials and sub-step), replaying the goals.
void BM_ProxyUpdates(benchmark::State& state, const std::string& name) {
  const Goals& goals = GoalsOf(name);
  std::unique_ptr<Rig> rig = MakeRig(name);
  std::vector<GodObject> proxies = rig->stepper.proxies();
  const std::size_t steps = goals.points.size() / std::size_t(goals.spheres);
  std::size_t k = 0;
  long queries = 0, contacts = 0;
  for (auto _ : state) {
    if (k == steps) k = 0;
    for (std::size_t s = 0; s < proxies.size(); ++s) {
      const Eigen::Vector3d& goal = goals.points[k * proxies.size() + s];
      if (k == 0) proxies[s].Reset(goal);
      const ProxyContact c = proxies[s].Update(goal);
      queries += c.queries;
      contacts += c.in_contact;
    }
    ++k;
  }
  const double n = double(std::max<benchmark::IterationCount>(state.iterations(), 1));
  state.counters["queries/step"] = double(queries) / n;
  state.counters["contacts/step"] = double(contacts) / n;
  state.SetItemsProcessed(state.iterations() * long(proxies.size()));
}

void BM_Nearest(benchmark::State& state, const std::string& name) {
  const Goals& goals = GoalsOf(name);
  std::unique_ptr<Rig> rig = MakeRig(name);
  const ListContact& contact = rig->stepper.contact();
  const std::vector<GodObject>& proxies = rig->stepper.proxies();
  const std::vector<std::uint8_t> blocking(std::size_t(contact.runs().num_materials()), 1);
  std::size_t i = 0;
  long found = 0, work = 0;
  for (auto _ : state) {
    if (i == goals.points.size()) i = 0;
    const GodObject& proxy = proxies[i % proxies.size()];
    const ListSurface s =
        contact.Nearest(goals.points[i++], proxy.radius() + proxy.substep(), blocking);
    benchmark::DoNotOptimize(s);
    found += s.found();
    work += s.work;
  }
  const double n = double(std::max<benchmark::IterationCount>(state.iterations(), 1));
  state.counters["found"] = double(found) / n;
  state.counters["runs/query"] = double(work) / n;
  state.SetItemsProcessed(state.iterations());
}

void BM_MaterialAt(benchmark::State& state, const std::string& name) {
  const Goals& goals = GoalsOf(name);
  const std::unique_ptr<Rig> rig = MakeRig(name);
  const ListContact& contact = rig->stepper.contact();
  std::size_t i = 0;
  long work = 0, inside = 0;
  for (auto _ : state) {
    if (i == goals.points.size()) i = 0;
    const int m = contact.MaterialAt(goals.points[i++], &work);
    benchmark::DoNotOptimize(m);
    inside += m >= 0;
  }
  const double n = double(std::max<benchmark::IterationCount>(state.iterations(), 1));
  state.counters["inside"] = double(inside) / n;
  state.counters["runs/query"] = double(work) / n;
  state.SetItemsProcessed(state.iterations());
}

// Points up to 2 mm either side of each material's surface (a random point of its box, moved to
// its nearest surface point, then off along the normal), each with its material and the truth.
struct SurfaceProbes {
  std::unique_ptr<ListContact> contact;
  Phantom phantom;  // for its signed distances
  std::vector<Eigen::Vector3d> points;
  std::vector<int> material;                // list material id of each point
  std::vector<const PhantomMaterial*> sdf;  // its solid
  std::vector<SurfacePoint> truth;
};

const SurfaceProbes& ProbesOf(const Lists& lists) {
  static std::vector<std::pair<const Lists*, std::unique_ptr<SurfaceProbes>>> cache;
  for (const auto& [l, p] : cache)
    if (l == &lists) return *p;
  auto probes = std::make_unique<SurfaceProbes>();
  probes->contact = std::make_unique<ListContact>(lists.buffer, *lists.camera, lists.materials);
  probes->phantom = MakePhantom(*lists.scene->description.volume.phantom);
  const Eigen::AlignedBox3d bounds = lists.scene->bounds;
  std::mt19937 random(13);
  const int per_material = g_smoke ? 20 : 1000;
  for (std::size_t m = 0; m < lists.scene->materials.size(); ++m) {
    const PhantomMaterial* solid = nullptr;
    for (const PhantomMaterial& pm : probes->phantom.materials)
      if (pm.label == lists.scene->materials[m].label) solid = &pm;
    if (!solid) continue;
    const Eigen::AlignedBox3d box = solid->occupancy.geometry().Bounds();
    std::uniform_real_distribution<double> unit(0, 1), off(-2, 2);
    for (int n = 0, tries = 0; n < per_material && tries < 50 * per_material; ++tries) {
      const Eigen::Vector3d x = box.min() + box.sizes().cwiseProduct(Eigen::Vector3d(
                                                unit(random), unit(random), unit(random)));
      const SurfacePoint on = NearestOnAnalytic(solid->signed_distance, x);
      if (!on.valid) continue;
      const Eigen::Vector3d p = on.closest_W + off(random) * on.normal_W;
      if (!bounds.contains(p)) continue;
      const SurfacePoint truth = NearestOnAnalytic(solid->signed_distance, p);
      // Half way through a thin shell (the skin, the cartilage) either face is nearest: the
      // truth's normal would be a toss-up there.
      if (!truth.valid || (truth.closest_W - on.closest_W).norm() > 0.5) continue;
      probes->points.push_back(p);
      probes->material.push_back(int(m));
      probes->sdf.push_back(solid);
      probes->truth.push_back(truth);
      ++n;
    }
  }
  cache.emplace_back(&lists, std::move(probes));
  return *cache.back().second;
}

// The lists' answer with only the point's own material blocking, as a proxy on it queries.
ListSurface ListAnswer(const SurfaceProbes& probes, std::size_t i,
                       std::vector<std::uint8_t>* blocking) {
  constexpr double kReach = 3.0;  // mm: past the 2 mm the points lie off the surface
  std::fill(blocking->begin(), blocking->end(), std::uint8_t(0));
  (*blocking)[std::size_t(probes.material[i])] = 1;
  return probes.contact->Nearest(probes.points[i], kReach, *blocking);
}

// `material`: a list material id, or -1 for every material's points.
std::vector<std::size_t> PointsOf(const SurfaceProbes& probes, int material) {
  std::vector<std::size_t> chosen;
  for (std::size_t i = 0; i < probes.points.size(); ++i)
    if (material < 0 || probes.material[i] == material) chosen.push_back(i);
  return chosen;
}

void BM_ListNearest(benchmark::State& state, const Lists* lists, int material) {
  const SurfaceProbes& probes = ProbesOf(*lists);
  const std::vector<std::size_t> chosen = PointsOf(probes, material);
  std::vector<std::uint8_t> blocking(std::size_t(probes.contact->runs().num_materials()), 0);
  // The errors, once: the answers do not change between iterations.
  std::vector<double> depth, normal;
  long missed = 0;
  for (std::size_t i : chosen) {
    const ListSurface s = ListAnswer(probes, i, &blocking);
    if (!s.found()) {
      ++missed;
      continue;
    }
    depth.push_back(std::abs(s.distance - probes.truth[i].signed_distance));
    normal.push_back(std::acos(std::clamp(s.normal_W.dot(probes.truth[i].normal_W), -1.0, 1.0)) *
                     180 / kPi);
  }
  std::size_t k = 0;
  for (auto _ : state) {
    if (k == chosen.size()) k = 0;
    benchmark::DoNotOptimize(ListAnswer(probes, chosen[k++], &blocking));
  }
  state.counters["points"] = double(chosen.size());
  state.counters["missed"] = double(missed);
  state.counters["depth_err_mm"] = Mean(depth);
  state.counters["depth_p95_mm"] = Percentile(depth, 0.95);
  state.counters["normal_err_deg"] = Mean(normal);
  state.counters["normal_p95_deg"] = Percentile(normal, 0.95);
  state.SetItemsProcessed(state.iterations());
}

void BM_AnalyticNearest(benchmark::State& state, const Lists* lists, int material) {
  const SurfaceProbes& probes = ProbesOf(*lists);
  const std::vector<std::size_t> chosen = PointsOf(probes, material);
  std::size_t k = 0;
  for (auto _ : state) {
    if (k == chosen.size()) k = 0;
    const std::size_t i = chosen[k++];
    benchmark::DoNotOptimize(NearestOnAnalytic(probes.sdf[i]->signed_distance, probes.points[i]));
  }
  state.SetItemsProcessed(state.iterations());
}

void Register() {
  // The default scene's own trajectory (through the skin to the bone and back), then two that
  // keep contact on the bone, and a slide on the solids' sphere.
  const std::vector<std::string> rigs = {"knee/touch_tibia", "knee/slide_bone", "knee/press_hard",
                                         "solids/slide"};
  for (const std::string& r : rigs)
    benchmark::RegisterBenchmark(("HapticStep/" + r).c_str(), BM_HapticStep, r)
        ->Unit(benchmark::kMicrosecond);
  for (const std::string& r : rigs)
    benchmark::RegisterBenchmark(("ProxyUpdates/" + r).c_str(), BM_ProxyUpdates, r)
        ->Unit(benchmark::kMicrosecond);
  for (const std::string& r : rigs) {
    benchmark::RegisterBenchmark(("Nearest/" + r).c_str(), BM_Nearest, r);
    benchmark::RegisterBenchmark(("MaterialAt/" + r).c_str(), BM_MaterialAt, r);
  }
  // Every material's points together, then each material's alone (names from the scene files).
  const std::pair<const char*, const Lists& (*)()> scenes[] = {{"knee", &Knee},
                                                               {"solids", &Solids}};
  for (const auto& [scene, lists] : scenes) {
    const char* file = std::string(scene) == "knee" ? "default.toml" : "solids.toml";
    const SceneDescription d = ParseSceneFile(kScenes / file);
    for (int m = -1; m < int(d.materials.size()); ++m) {
      const std::string suffix =
          std::string(scene) + (m < 0 ? "" : "/" + d.materials[std::size_t(m)].look.name);
      benchmark::RegisterBenchmark(
          ("ListNearest/" + suffix).c_str(),
          [lists = lists, m](benchmark::State& s) { BM_ListNearest(s, &lists(), m); });
      benchmark::RegisterBenchmark(
          ("AnalyticNearest/" + suffix).c_str(),
          [lists = lists, m](benchmark::State& s) { BM_AnalyticNearest(s, &lists(), m); });
    }
  }
}

}  // namespace
}  // namespace superz

int main(int argc, char** argv) {
  if (!superz::InitializeBenchmarks(argc, argv, &superz::g_smoke)) return 1;
  superz::Register();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
