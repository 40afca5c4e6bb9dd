// The one-off cast (issue 15): building every material's super-z lists, and the per-sample
// reference render, on the knee (scenes/default.toml, 128^3) and the solids (scenes/solids.toml,
// 256^3) at 256^2 and 512^2, and on the large knee (scenes/knee_large.toml, ~25 M voxels) at 512^2.
// For each it prints, measured in one run: build time on two threads and on one, the samples of the
// global grid and how each was resolved (classified one by one, in a uniform macro cell, skipped in
// an empty one), the builder's throughput in classified samples per second per core beside what
// those samples read (eight 4-byte voxels each) against this machine's read bandwidth measured
// here, and the reference render's time against the build's. Then Google Benchmark timings.
// Flags: --superz_smoke (64^3 over the same millimetres at 64^2, one pass, for ctest).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_flags.h"
#include "bench/read_bandwidth.h"
#include "superz/render/reference_renderer.h"
#include "superz/render/superz_builder.h"
#include "superz/sim/scene.h"

namespace superz {
namespace {

bool g_smoke = false;

using Clock = std::chrono::steady_clock;
const std::filesystem::path kScenes = std::filesystem::path(SUPERZ_SOURCE_DIR) / "scenes";

struct CastScene {
  std::string name;
  std::unique_ptr<SceneModel> model;
  std::unique_ptr<Camera> camera;
  std::vector<RenderMaterial> materials;
};

CastScene LoadCastScene(const std::string& file, int pixels) {
  std::vector<std::string> overrides = {"render.width=" + std::to_string(pixels),
                                        "render.height=" + std::to_string(pixels)};
  if (g_smoke) {  // 64³ over the same millimetres
    const PhantomSpec full = *ParseSceneFile(kScenes / file).volume.phantom;
    const std::string h = std::to_string(full.spacing.x() * full.size.x() / 64);
    overrides = {"volume.size=[64, 64, 64]", "volume.spacing=[" + h + ", " + h + ", " + h + "]",
                 "render.width=64", "render.height=64"};
  }
  CastScene s;
  s.model = std::make_unique<SceneModel>(LoadScene(ParseSceneFile(kScenes / file, overrides)));
  const Eigen::Vector3i& dims = s.model->labels->geometry().dims;
  s.name = file + " " + std::to_string(dims.x()) + "x" + std::to_string(dims.y()) + "x" +
           std::to_string(dims.z()) + " at " + std::to_string(s.model->description.camera.width) +
           "^2";
  s.camera = std::make_unique<Camera>(s.model->description.camera);
  s.materials = RenderMaterials(*s.model);
  return s;
}

struct Timed {
  double seconds = 1e300;
  BuildStats stats;
};

Timed BestBuild(const CastScene& s, int threads, int repeats) {
  Timed best;
  for (int r = 0; r < repeats; ++r) {
    SuperZBuilder builder(*s.camera, s.model->description.render, {.threads = threads});
    const SuperZBuffer b = builder.Build(s.materials);
    benchmark::DoNotOptimize(b.offset.data());
    if (builder.last_stats().seconds < best.seconds)
      best = {builder.last_stats().seconds, builder.last_stats()};
  }
  return best;
}

double BestReference(const CastScene& s, int repeats) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    ReferenceRenderer renderer(*s.camera, s.model->description.render, {.threads = 2});
    const auto t0 = Clock::now();
    const Image image = renderer.Render(s.materials);
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
    benchmark::DoNotOptimize(image.pixel(0, 0));
  }
  return best;
}

void Report(const CastScene& s, double bandwidth1, double bandwidth2) {
  const int repeats = g_smoke ? 1 : 3;
  const Timed two = BestBuild(s, 2, repeats), one = BestBuild(s, 1, g_smoke ? 1 : 2);
  const double reference = BestReference(s, g_smoke ? 1 : 2);
  const BuildStats& st = two.stats;
  const double grid = double(st.samples + st.uniform_samples + st.skipped_samples);
  const double per_core = double(st.samples) / one.seconds;  // one thread: one core's rate
  const double bytes_per_sample = 8 * sizeof(float);         // the trilinear neighbourhood
  std::printf(
      "%s: build %.1f ms on 2 threads, %.1f ms on 1 (%.2fx); reference %.1f ms (%.2fx the build)\n"
      "  %zu rays, %.2f M grid samples: %.1f%% classified one by one, %.1f%% in uniform cells, "
      "%.1f%% skipped as empty; %zu segments\n"
      "  %.1f M classified samples/s per core (%.0f ns each): %.2f GB/s of voxel reads against "
      "%.2f GB/s sequential read bandwidth (1 thread; %.2f GB/s on 2)\n",
      s.name.c_str(), two.seconds * 1e3, one.seconds * 1e3, one.seconds / two.seconds,
      reference * 1e3, reference / two.seconds, st.rays, grid * 1e-6,
      100 * double(st.samples) / std::max(1.0, grid),
      100 * double(st.uniform_samples) / std::max(1.0, grid),
      100 * double(st.skipped_samples) / std::max(1.0, grid), st.segments, per_core * 1e-6,
      1e9 / std::max(1.0, per_core), per_core * bytes_per_sample / 1e9, bandwidth1 / 1e9,
      bandwidth2 / 1e9);
}

struct Config {
  const char* file;
  int pixels;
};

std::vector<Config> Configs() {
  if (g_smoke) return {{"default.toml", 64}, {"solids.toml", 64}};
  std::vector<Config> c = {
      {"default.toml", 256}, {"default.toml", 512}, {"solids.toml", 256}, {"solids.toml", 512}};
  if (std::filesystem::exists(kScenes / "knee_large.toml")) c.push_back({"knee_large.toml", 512});
  return c;
}

void BM_Build(benchmark::State& state, const Config& config) {
  const CastScene s = LoadCastScene(config.file, config.pixels);
  for (auto _ : state) {
    SuperZBuilder builder(*s.camera, s.model->description.render, {.threads = 2});
    benchmark::DoNotOptimize(builder.Build(s.materials).offset.data());
  }
}

}  // namespace
}  // namespace superz

int main(int argc, char** argv) {
  if (!superz::InitializeBenchmarks(argc, argv, &superz::g_smoke)) return 1;
  const double bandwidth1 = superz::ReadBandwidth(1, superz::g_smoke),
               bandwidth2 = superz::ReadBandwidth(2, superz::g_smoke);
  const std::vector<superz::Config> configs = superz::Configs();
  for (const superz::Config& c : configs) {
    superz::Report(superz::LoadCastScene(c.file, c.pixels), bandwidth1, bandwidth2);
    std::fflush(stdout);
  }
  if (superz::g_smoke) return 0;
  for (const superz::Config& c : configs)
    benchmark::RegisterBenchmark(
        ("BM_Build/" + std::string(c.file) + "/" + std::to_string(c.pixels)).c_str(),
        [c](benchmark::State& state) { superz::BM_Build(state, c); })
        ->Unit(benchmark::kMillisecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
