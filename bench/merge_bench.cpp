// Frame-time benchmark of the volume-geometry merge (DESIGN.md §6, §10): a moving probe (about
// 1160 triangles) over a two-material volume at 256^2 and 512^2. Prints, measured in one run:
// rasterize, merge and total per frame (median, p99) of the dirty-rectangle path, against a
// full-frame re-composite and a full re-cast, as ratios; then the error of both merge modes
// against the per-sample reference with exact ray-mesh hits over volume opacity × geometry
// opacity (the paper's Fig. 30). Then the Google Benchmark timings. --superz_smoke: tiny run.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "bench/bench_flags.h"
#include "superz/geometry/mesh.h"
#include "superz/geometry/phantom.h"
#include "superz/render/compositor.h"
#include "superz/render/frame_renderer.h"
#include "superz/render/mesh_reference.h"
#include "superz/render/superz_builder.h"

namespace superz {
namespace {

bool g_smoke = false;

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The default scene (scenes/default.toml): the knee phantom, 1 mm voxels over 128 mm (or 2 mm
// for the error sweep), its six materials, the front orthographic camera and the built-in probe.
struct BenchScene {
  Camera camera;
  RenderSettings settings;
  Phantom phantom;
  std::vector<RenderMaterial> materials;
  std::vector<MeshObject> objects;

  explicit BenchScene(int size, int voxels = 128)
      : camera([&] {
          CameraSpec s;
          s.from = {63.5, -200, 63.5};
          s.at = {63.5, 63.5, 63.5};
          s.up = {0, 0, 1};
          s.view_width = 140;
          s.width = size;
          s.height = size;
          return s;
        }()),
        phantom(MakePhantom({PhantomKind::kKnee, Eigen::Vector3i::Constant(voxels),
                             Eigen::Vector3d::Constant(128.0 / voxels)})) {
    struct Look {
      const char* name;
      Eigen::Vector3f color;
      double opacity;
    };
    const Look looks[] = {{"femur", {0.95f, 0.92f, 0.84f}, 0.8},
                          {"tibia", {0.93f, 0.90f, 0.80f}, 0.8},
                          {"femoral_cartilage", {0.55f, 0.75f, 0.95f}, 0.3},
                          {"tibial_cartilage", {0.55f, 0.85f, 0.80f}, 0.3},
                          {"patella", {0.90f, 0.85f, 0.70f}, 0.8},
                          {"skin", {0.90f, 0.65f, 0.55f}, 0.04}};
    for (const PhantomMaterial& pm : phantom.materials) {
      RenderMaterial m;
      m.name = pm.name;
      m.field = std::make_shared<ScalarVolume>(pm.occupancy);
      for (const Look& l : looks)
        if (pm.name == l.name) {
          m.color = l.color;
          m.opacity = l.opacity;
        }
      materials.push_back(m);
    }
    MeshObject probe;
    probe.name = "probe";
    probe.mesh = std::make_shared<Mesh>(MakeProbeMesh());
    probe.material.color = {0.2f, 0.4f, 0.9f};
    objects = {probe};
  }
};

// The probe circles in front of the bones, inside the skin, its shaft out towards the viewer.
Eigen::Isometry3d ProbePose(int frame) {
  const double a = 0.05 * frame;
  return Eigen::Translation3d(63.5 + 18 * std::cos(a), 33.5 + 5 * std::sin(2 * a),
                              63.5 + 20 * std::sin(a)) *
         Eigen::AngleAxisd(-2.2 + 0.2 * std::sin(a), Eigen::Vector3d(1, 0.2, 0).normalized());
}

struct Percentiles {
  double median = 0, p99 = 0;
};
Percentiles Of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return {};
  return {v[v.size() / 2], v[std::min(v.size() - 1, std::size_t(0.99 * double(v.size())))]};
}

// Both merges and the full re-composite are measured interleaved, frame by frame, so that load
// from other processes falls on all of them alike and the ratios hold.
void FrameReport(int size) {
  BenchScene scene(size);
  SuperZBuilder builder(scene.camera, scene.settings, {.threads = 2});
  const auto t_cast = std::chrono::steady_clock::now();
  const SuperZBuffer buffer = builder.Build(scene.materials);
  const double cast = Seconds(t_cast);
  const std::vector<MaterialLook> looks = LooksOf(scene.materials);
  Compositor compositor;
  Image full;
  compositor.Composite(buffer, looks, scene.settings, full);
  const MergeMethod merges[2] = {MergeMethod::kExact, MergeMethod::kPaper};
  std::unique_ptr<FrameRenderer> renderers[2];
  FrameStats first[2];
  for (int m = 0; m < 2; ++m) {
    RenderSettings settings = scene.settings;
    settings.merge = merges[m];
    renderers[m] =
        std::make_unique<FrameRenderer>(scene.camera, settings, buffer, looks, scene.objects);
    first[m] = renderers[m]->RenderFrame(ProbePose(0));
    for (int f = 1; f <= 10; ++f)
      renderers[m]->RenderFrame(ProbePose(-f));  // warm up (JIT, caches)
  }
  std::vector<double> raster[2], merged[2], total[2], pixels, fragments, recomposite;
  const int n = g_smoke ? 5 : 400;
  for (int f = 1; f <= n; ++f) {
    for (int m = 0; m < 2; ++m) {
      const FrameStats& s = renderers[m]->RenderFrame(ProbePose(f));
      raster[m].push_back(s.rasterize_seconds);
      merged[m].push_back(s.merge_seconds);
      total[m].push_back(s.total_seconds);
      if (m == 0) {
        pixels.push_back(double(s.pixels));
        fragments.push_back(double(s.fragments));
      }
    }
    if (f % 10 == 0) {
      const auto t0 = std::chrono::steady_clock::now();
      compositor.Composite(buffer, looks, scene.settings, full);
      recomposite.push_back(Seconds(t0));
    }
  }
  if (recomposite.empty()) recomposite.push_back(0);
  const double recomp = Of(recomposite).median;
  std::printf(
      "%dx%d: %zu segments (%.2f/pixel); median %.0f pixels and %.0f fragments a frame; "
      "full re-composite %.2f ms, full re-cast %.1f ms\n",
      size, size, buffer.num_segments(),
      double(buffer.num_segments()) / double(buffer.num_pixels()), Of(pixels).median,
      Of(fragments).median, recomp * 1e3, cast * 1e3);
  for (int m = 0; m < 2; ++m) {
    const Percentiles r = Of(raster[m]), g = Of(merged[m]), t = Of(total[m]);
    std::printf(
        "  %s merge: rect frame rasterize %.3f/%.3f ms, merge %.3f/%.3f ms, total %.3f/%.3f ms "
        "(median/p99) = %.0f frames/s; first full frame %.2f ms; full re-composite / rect frame "
        "%.1f, full re-cast / rect frame %.0f\n",
        ToString(merges[m]).c_str(), r.median * 1e3, r.p99 * 1e3, g.median * 1e3, g.p99 * 1e3,
        t.median * 1e3, t.p99 * 1e3, 1.0 / t.median, first[m].total_seconds * 1e3,
        recomp / t.median, cast / t.median);
  }
}

// Fig. 30: mean colour error (|dRGB| averaged over the channels) of both merges against the
// reference with exact ray-mesh hits, over volume transparency t x probe opacity, delta = 1, on
// the pixels the probe covers (elsewhere both merges are the plain composite), and the error of
// the volume alone there (no probe in either) to separate the super-z error from the merge's.
void ErrorReport() {
  const int size = g_smoke ? 24 : 128;
  BenchScene scene(size, g_smoke ? 32 : 64);
  scene.settings.delta = 1.0;
  const SuperZBuffer buffer =
      SuperZBuilder(scene.camera, scene.settings, {.threads = 2}).Build(scene.materials);
  const Eigen::Isometry3d pose = ProbePose(3);
  const std::vector<double> values =
      g_smoke ? std::vector<double>{0.3, 1.0} : std::vector<double>{0.1, 0.3, 0.5, 0.7, 1.0};
  const ReferenceOptions ref_options{.apply_alpha_min = true, .threads = 2};
  const PixelRect all = PixelRect::Full(size, size);
  // The reference is cast only where the probe can be: errors are taken there.
  const PixelRect probe_rect = ScreenRect(scene.camera, *scene.objects[0].mesh, pose);
  // Which pixels the probe covers.
  FragmentLayers cover;
  Rasterizer(scene.camera, scene.settings.light_direction, scene.objects)
      .Rasterize(std::span(&pose, 1), all, &cover);
  auto probe_error = [&](const Image& a, const Image& b) {
    double sum = 0;
    int n = 0;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        if (!(cover.depth[cover.Index(0, x, y)] < FragmentLayers::kNone)) continue;
        double e = 0;
        for (int c = 0; c < 3; ++c) e += std::abs(double(a.pixel(x, y)[c]) - b.pixel(x, y)[c]);
        sum += e / 3;
        ++n;
      }
    return sum / std::max(1, n);
  };
  std::printf(
      "error against the reference (exact hits), %dx%d, delta 1, mean |dRGB| over the %ld probe "
      "pixels: rows volume t, columns probe opacity\n",
      size, size, cover.fragments);
  const MeshReference no_meshes(scene.camera, scene.settings.light_direction, {});
  for (std::size_t ti = 0; ti < values.size(); ++ti) {
    std::vector<MaterialLook> looks = LooksOf(scene.materials);
    for (MaterialLook& l : looks) l.transparency = values[ti];
    // Volume alone: composite vs reference without the probe.
    Image volume(size, size);
    Compositor().Composite(buffer, looks, scene.settings, volume);
    const Image volume_ref =
        RenderReferenceWithGeometry(scene.camera, scene.settings, scene.materials, looks,
                                    scene.settings.mode, no_meshes, {}, ref_options, probe_rect);
    std::printf("  t %.1f volume alone %.4f |", values[ti], probe_error(volume, volume_ref));
    for (MergeMethod merge : {MergeMethod::kExact, MergeMethod::kPaper}) {
      std::printf(" %s:", ToString(merge).c_str());
      for (double g : values) {
        RenderSettings settings = scene.settings;
        settings.merge = merge;
        std::vector<MeshObject> objects = scene.objects;
        objects[0].material.opacity = g;
        Rasterizer raster(scene.camera, settings.light_direction, objects);
        FragmentLayers f;
        raster.Rasterize(std::span(&pose, 1), all, &f);
        Merger merger(buffer);
        Image image(size, size);
        merger.Merge(buffer, looks, settings, f, all, image);
        const MeshReference meshes(scene.camera, settings.light_direction, objects);
        const Image ref = RenderReferenceWithGeometry(scene.camera, settings, scene.materials,
                                                      looks, settings.mode, meshes,
                                                      std::span(&pose, 1), ref_options, probe_rect);
        std::printf(" %.4f", probe_error(image, ref));
      }
      std::printf(" |");
    }
    std::printf("\n");
  }
}

void BM_RectFrame(benchmark::State& state) {
  const int size = int(state.range(0));
  BenchScene scene(size);
  const SuperZBuffer buffer =
      SuperZBuilder(scene.camera, scene.settings, {.threads = 2}).Build(scene.materials);
  FrameRenderer renderer(scene.camera, scene.settings, buffer, LooksOf(scene.materials),
                         scene.objects);
  renderer.RenderFrame(ProbePose(0));
  int f = 1;
  double pixels = 0;
  for (auto _ : state) pixels += double(renderer.RenderFrame(ProbePose(f++)).pixels);
  state.counters["pixels/frame"] = pixels / double(state.iterations());
  state.counters["frames/s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RectFrame)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond);

void BM_FullRecomposite(benchmark::State& state) {
  const int size = int(state.range(0));
  BenchScene scene(size);
  const SuperZBuffer buffer =
      SuperZBuilder(scene.camera, scene.settings, {.threads = 2}).Build(scene.materials);
  Compositor compositor;
  Image image;
  const std::vector<MaterialLook> looks = LooksOf(scene.materials);
  for (auto _ : state) compositor.Composite(buffer, looks, scene.settings, image);
}
BENCHMARK(BM_FullRecomposite)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace superz

int main(int argc, char** argv) {
  if (!superz::InitializeBenchmarks(argc, argv, &superz::g_smoke)) return 1;
#ifndef SUPERZ_HAS_OSMESA
  std::printf("merge_bench: skipped, superz was built without OSMesa\n");
  return 0;
#endif
  if (superz::g_smoke) {
    superz::FrameReport(64);
    superz::ErrorReport();
    return 0;
  }
  superz::FrameReport(256);
  superz::FrameReport(512);
  superz::ErrorReport();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
