// Super-z list benchmark (issue 3; the paper's Figs. 29, 31, 32): on the concentric-spheres 128^3
// and solids 256^3 phantoms at 256^2 and 512^2 it prints, measured in one run,
//  - segments per pixel (mean over all pixels, mean over covered pixels, max) and bytes per pixel
//    against δ (0 to 1 by 0.1) for both criteria, with build time;
//  - full re-composite time (exact with the scene's looks; with every material at t = 0.5, its
//    transparencies kept as after a colour change or in a frame, and just changed to it from
//    t = 0.45 for one material and for all, with that composing alone and the least it can do;
//    paper; one and two threads), its throughput against this machine's sequential read
//    bandwidth measured here with as many threads, exact mode's one-off layout (tidy into SIMD
//    lanes) and its size, and the render/composite ratio (build time / exact re-composite time);
//  - mean opacity error against the per-sample reference against δ and t, in both modes.
// Then Google Benchmark timings. Flags: --superz_smoke (tiny sizes, one pass, for ctest),
// --superz_quick (fewer δ and t values, 256^2 errors only), --superz_no_report (timings only).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bench/bench_flags.h"
#include "bench/read_bandwidth.h"
#include "superz/geometry/phantom.h"
#include "superz/render/compositor.h"
#include "superz/render/internal/lane_lists.h"
#include "superz/render/internal/lane_opacities.h"
#include "superz/render/reference_renderer.h"
#include "superz/render/superz_builder.h"

namespace superz {
namespace {

bool g_smoke = false;
bool g_quick = false;
bool g_no_report = false;

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Scene {
  std::string name;
  Camera camera;
  std::vector<RenderMaterial> materials;
};

// A phantom's materials with distinct colours and opacities (per mm), seen orthographically
// along +y, framed on the grid.
Scene MakeScene(PhantomKind kind, int voxels, int pixels) {
  PhantomSpec spec;
  spec.kind = kind;
  spec.size = Eigen::Vector3i::Constant(voxels);
  const Phantom phantom = MakePhantom(spec);
  const double L = voxels * spec.spacing.x();
  const Eigen::Vector3d c = Eigen::Vector3d::Constant(0.5 * (L - spec.spacing.x()));
  CameraSpec cs;
  cs.from = c - Eigen::Vector3d(0, 2 * L, 0);
  cs.at = c;
  cs.up = {0, 0, 1};
  cs.view_width = 1.05 * L;
  cs.width = cs.height = pixels;
  cs.near = L;
  cs.far = 3 * L;
  const Eigen::Vector3f colours[] = {
      {0.95f, 0.3f, 0.2f}, {0.3f, 0.9f, 0.3f}, {0.3f, 0.4f, 0.95f}, {0.9f, 0.9f, 0.3f}};
  const double opacities[] = {0.3, 0.1, 0.05, 0.2};
  Scene s{ToString(kind) + " " + std::to_string(voxels) + "^3 at " + std::to_string(pixels) + "^2",
          Camera(cs),
          {}};
  for (std::size_t m = 0; m < phantom.materials.size(); ++m) {
    RenderMaterial r;
    r.name = phantom.materials[m].name;
    r.field = std::make_shared<ScalarVolume>(phantom.materials[m].occupancy);
    r.color = colours[m % 4];
    r.opacity = opacities[m % 4];
    s.materials.push_back(std::move(r));
  }
  return s;
}

struct ListStats {
  double mean_all = 0, mean_covered = 0;
  std::uint32_t max = 0;
  double bytes_per_pixel = 0;
};

ListStats Lists(const SuperZBuffer& b) {
  ListStats s;
  std::size_t covered = 0;
  for (std::size_t p = 0; p < b.num_pixels(); ++p) {
    const std::uint32_t n = b.offset[p + 1] - b.offset[p];
    covered += n > 0;
    s.max = std::max(s.max, n);
  }
  s.mean_all = double(b.num_segments()) / double(b.num_pixels());
  s.mean_covered = covered ? double(b.num_segments()) / double(covered) : 0.0;
  s.bytes_per_pixel = double(b.bytes()) / double(b.num_pixels());
  return s;
}

// Best-of-n wall time of a full re-composite, seconds.
double CompositeTime(Compositor& c, const SuperZBuffer& b, std::span<const MaterialLook> looks,
                     const RenderSettings& st, Image& im) {
  c.Composite(b, looks, st, im);  // warm up (scratch, caches)
  double best = 1e300;
  for (int i = 0; i < (g_smoke ? 1 : 5); ++i) {
    const auto t0 = Clock::now();
    c.Composite(b, looks, st, im);
    best = std::min(best, Seconds(t0));
  }
  return best;
}

// Best-of-n wall time of a full re-composite with `looks` right after one with `before` (exact
// mode composes the opacities again where a transparency changed), seconds.
double CompositeTimeAfter(Compositor& c, const SuperZBuffer& b,
                          std::span<const MaterialLook> before, std::span<const MaterialLook> looks,
                          const RenderSettings& st, Image& im) {
  double best = 1e300;
  for (int i = 0; i < (g_smoke ? 1 : 5); ++i) {
    c.Composite(b, before, st, im);
    const auto t0 = Clock::now();
    c.Composite(b, looks, st, im);
    best = std::min(best, Seconds(t0));
  }
  return best;
}

// Exact mode's composing of its opacities alone (SetTransparencies, one thread), right after every
// material went from t = 0.45 to 0.5, and the least work it does, one exp a piece with no group
// weights (SinglePieceOpacities): best-of-n wall times in seconds.
struct ComposeTimes {
  double compose = 1e300, one_exp = 1e300;
};
ComposeTimes ComposeTime(const SuperZBuffer& b, int materials) {
  const std::vector<float> before(std::size_t(materials), 0.45f),
      after(std::size_t(materials), 0.5f);
  LaneLists lanes;
  LayOutLanes(b, CompositeMode::kExact, lanes, after);
  std::vector<float> out(lanes.value.size());
  ComposeTimes best;
  for (int i = 0; i < (g_smoke ? 1 : 5); ++i) {
    SetTransparencies(lanes, before);
    auto t0 = Clock::now();
    SetTransparencies(lanes, after);
    best.compose = std::min(best.compose, Seconds(t0));
    t0 = Clock::now();
    SinglePieceOpacities(lanes, out);
    best.one_exp = std::min(best.one_exp, Seconds(t0));
  }
  return best;
}

// Best-of-n wall time of a full re-composite on two threads, seconds.
double CompositeTime2(std::span<Compositor> lanes, const SuperZBuffer& b,
                      std::span<const MaterialLook> looks, const RenderSettings& st, Image& im) {
  CompositeParallel(b, looks, st, PixelRect::Full(b.width, b.height), im, lanes);
  double best = 1e300;
  for (int i = 0; i < (g_smoke ? 1 : 5); ++i) {
    const auto t0 = Clock::now();
    CompositeParallel(b, looks, st, PixelRect::Full(b.width, b.height), im, lanes);
    best = std::min(best, Seconds(t0));
  }
  return best;
}

// Exact mode's one-off layout of a buffer (its tidy into lanes, LaneLists): wall time in seconds,
// pieces, and bytes.
struct Layout {
  double seconds = 0;
  std::size_t pieces = 0, bytes = 0;
};
Layout LayoutTime(const SuperZBuffer& b) {
  LaneLists lanes;
  LayOutLanes(b, CompositeMode::kExact, lanes);  // first touch of the memory
  const auto t0 = Clock::now();
  LayOutLanes(b, CompositeMode::kExact, lanes);
  return {Seconds(t0), lanes.pixel_offset.back(), lanes.bytes()};
}

double MeanOpacityError(const Image& a, const Image& ref) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 3; i < a.rgba.size(); i += 4) {
    if (a.rgba[i] == 0 && ref.rgba[i] == 0) continue;  // pixels the volume covers
    sum += std::abs(double(a.rgba[i]) - double(ref.rgba[i]));
    ++n;
  }
  return n ? sum / double(n) : 0.0;
}

std::vector<double> Range(double lo, double hi, double step) {
  std::vector<double> v;
  for (int i = 0; lo + i * step <= hi + 1e-9; ++i) v.push_back(lo + i * step);
  return v;
}

// 0 to 1 by 0.1, plus 0.01, 0.02 and 0.05: on phantoms of homogeneous solids the partial-volume
// ramps are the only opacity changes, so list length changes mostly below 0.1.
std::vector<double> ListDeltas() {
  std::vector<double> d = Range(0.0, 1.0, 0.1);
  d.insert(d.begin() + 1, {0.01, 0.02, 0.05});
  return d;
}

void ListReport(const Scene& scene, double bandwidth, double bandwidth2) {
  std::printf("\n== %s: lists against delta (step 0.5 mm, alpha_min 0.005) ==\n",
              scene.name.c_str());
  std::printf(
      "%-8s %5s %7s %7s %4s %7s %6s %7s %7s %7s %8s %8s %8s %8s %7s %7s %8s %8s %8s %6s %6s %6s "
      "%6s %6s %6s %6s %7s\n",
      "crit", "delta", "seg/px", "seg/cov", "max", "B/px", "pc/seg", "lay/buf", "build_s", "lay_ms",
      "exact_ms", "ex.5_ms", "ex.5c1ms", "ex.5cAms", "cmpA_ms", "1exp_ms", "paper_ms", "exact2ms",
      "paper2ms", "GB/s", "GB/s.5", "GBs5c1", "GBs5cA", "GB/s_p", "GB/s_2", "GBs_p2", "ratio");
  const std::vector<double> deltas =
      g_smoke ? std::vector<double>{0.0, 1.0}
              : (g_quick ? std::vector<double>{0.0, 0.02, 0.5, 1.0} : ListDeltas());
  const std::vector<MaterialLook> looks = LooksOf(scene.materials);
  // Every material half transparent, and from there one or all changed to t = 0.45 (exact mode
  // composes the opacities of their blocks again).
  std::vector<MaterialLook> half_looks = looks, one_changed, all_changed;
  for (MaterialLook& l : half_looks) l.transparency = 0.5;
  one_changed = all_changed = half_looks;
  one_changed[0].transparency = 0.45;
  for (MaterialLook& l : all_changed) l.transparency = 0.45;
  Compositor c;
  std::vector<Compositor> lanes(2);
  Image im;
  // Rows whose re-composite reaches half the read bandwidth, per mode and thread count.
  int rows = 0, met_exact1 = 0, met_half1 = 0, met_one1 = 0, met_all1 = 0, met_paper1 = 0,
      met_exact2 = 0, met_paper2 = 0, met_floor1 = 0;
  for (SegmentCriterion crit : {SegmentCriterion::kLinear, SegmentCriterion::kOptical}) {
    for (double delta : deltas) {
      RenderSettings st;
      st.delta = delta;
      st.criterion = crit;
      BuildOptions opt;
      opt.progress = CastProgress();
      SuperZBuilder builder(scene.camera, st, opt);
      const SuperZBuffer b = builder.Build(scene.materials);
      const double build = builder.last_stats().seconds;
      const ListStats ls = Lists(b);
      const Layout lay = LayoutTime(b);
      st.mode = CompositeMode::kExact;
      const double te = CompositeTime(c, b, looks, st, im);
      const double th = CompositeTime(c, b, half_looks, st, im);
      const double t_one = CompositeTimeAfter(c, b, one_changed, half_looks, st, im);
      const double t_all = CompositeTimeAfter(c, b, all_changed, half_looks, st, im);
      const ComposeTimes tc = ComposeTime(b, int(looks.size()));
      const double te2 = CompositeTime2(lanes, b, looks, st, im);
      st.mode = CompositeMode::kPaper;
      const double tp = CompositeTime(c, b, looks, st, im);
      const double tp2 = CompositeTime2(lanes, b, looks, st, im);
      const double gb = double(b.bytes()) / 1e9;
      const double half1 = 0.5 * bandwidth / 1e9, half2 = 0.5 * bandwidth2 / 1e9;
      ++rows;
      met_exact1 += gb / te >= half1;
      met_half1 += gb / th >= half1;
      met_one1 += gb / t_one >= half1;
      met_all1 += gb / t_all >= half1;
      met_floor1 += gb / (th + tc.one_exp) >= half1;
      met_paper1 += gb / tp >= half1;
      met_exact2 += gb / te2 >= half2;
      met_paper2 += gb / tp2 >= half2;
      std::printf(
          "%-8s %5.2f %7.2f %7.2f %4u %7.1f %6.2f %7.2f %7.3f %7.2f %8.3f %8.3f %8.3f %8.3f %7.3f "
          "%7.3f %8.3f %8.3f %8.3f %6.2f %6.2f %6.2f %6.2f %6.2f %6.2f %6.2f %7.1f\n",
          ToString(crit).c_str(), delta, ls.mean_all, ls.mean_covered, ls.max, ls.bytes_per_pixel,
          b.num_segments() ? double(lay.pieces) / double(b.num_segments()) : 0.0,
          double(lay.bytes) / double(b.bytes()), build, lay.seconds * 1e3, te * 1e3, th * 1e3,
          t_one * 1e3, t_all * 1e3, tc.compose * 1e3, tc.one_exp * 1e3, tp * 1e3, te2 * 1e3,
          tp2 * 1e3, gb / te, gb / th, gb / t_one, gb / t_all, gb / tp, gb / te2, gb / tp2,
          build / te);
    }
  }
  std::printf(
      "sequential read bandwidth: %.2f GB/s (1 thread), %.2f GB/s (2 threads). GB/s = buffer bytes "
      "/ full re-composite time (exact with the scene's looks; .5 exact with every material at "
      "t = 0.5, kept from the last call; .5c1 and .5cA the same right after one material or all "
      "were at t = 0.45, which composes their opacities again; cmpA that composing alone and 1exp "
      "the least it does, one exp a piece with no group weights; _p paper; _2 CompositeParallel "
      "with 2 workers, the second from 2^16 lane items); "
      "pc/seg = exact mode's tidied pieces per segment; "
      "lay/buf = bytes of its lane layout over the buffer's, lay_ms its one-off cost per buffer; "
      "ratio = build / exact re-composite.\ntarget re-composite >= half of the read bandwidth, "
      "rows that reach it of %d: exact %d, exact at t = 0.5 %d (after a change of one material %d, "
      "of all %d; %d with ex.5 + 1exp in place of the latter), paper %d (1 thread); exact %d, "
      "paper "
      "%d (2 threads)\n",
      bandwidth / 1e9, bandwidth2 / 1e9, rows, met_exact1, met_half1, met_one1, met_all1,
      met_floor1, met_paper1, met_exact2, met_paper2);
}

void ErrorReport(const Scene& scene) {
  std::printf("\n== %s: mean opacity error against the per-sample reference ==\n",
              scene.name.c_str());
  const std::vector<double> deltas =
      g_smoke ? std::vector<double>{0.0, 1.0}
              : (g_quick ? std::vector<double>{0.0, 0.5, 1.0} : Range(0.0, 1.0, 0.2));
  const std::vector<double> ts =
      g_smoke ? std::vector<double>{0.5, 1.0}
              : (g_quick ? std::vector<double>{0.1, 0.5, 1.0} : Range(0.1, 1.0, 0.1));
  std::vector<SuperZBuffer> buffers;
  RenderSettings st;
  for (double delta : deltas) {
    st.delta = delta;
    buffers.push_back(SuperZBuilder(scene.camera, st).Build(scene.materials));
  }
  std::vector<Compositor> compositors(buffers.size());  // one per buffer: each tidies once
  Image im;
  double worst_exact_delta1 = 0;
  for (CompositeMode mode : {CompositeMode::kExact, CompositeMode::kPaper}) {
    std::printf("%s mode; rows delta, columns t\n%5s", ToString(mode).c_str(), "");
    for (double t : ts) std::printf(" %8.1f", t);
    std::printf("\n");
    std::vector<std::vector<double>> err(deltas.size(), std::vector<double>(ts.size()));
    for (std::size_t j = 0; j < ts.size(); ++j) {
      std::vector<MaterialLook> looks = LooksOf(scene.materials);
      for (MaterialLook& l : looks) l.transparency = ts[j];
      RenderSettings rs;
      rs.mode = mode;
      const Image ref = ReferenceRenderer(scene.camera, rs).Render(scene.materials, looks, mode);
      for (std::size_t i = 0; i < deltas.size(); ++i) {
        compositors[i].Composite(buffers[i], looks, rs, im);
        err[i][j] = MeanOpacityError(im, ref);
        if (mode == CompositeMode::kExact && deltas[i] == 1.0)
          worst_exact_delta1 = std::max(worst_exact_delta1, err[i][j]);
      }
    }
    for (std::size_t i = 0; i < deltas.size(); ++i) {
      std::printf("%5.1f", deltas[i]);
      for (double e : err[i]) std::printf(" %8.5f", e);
      std::printf("\n");
    }
  }
  std::printf("exact mode, delta = 1: worst mean opacity error over t = %.6f (target <= 0.01)\n",
              worst_exact_delta1);
}

struct Config {
  PhantomKind kind;
  int voxels;
  int pixels;
};

std::vector<Config> Configs() {
  if (g_smoke) return {{PhantomKind::kSpheres, 32, 32}};
  return {{PhantomKind::kSpheres, 128, 256},
          {PhantomKind::kSpheres, 128, 512},
          {PhantomKind::kSolids, 256, 256},
          {PhantomKind::kSolids, 256, 512}};
}

void BM_Build(benchmark::State& state) {
  const Scene scene = MakeScene(PhantomKind::kSpheres, 128, int(state.range(0)));
  RenderSettings st;
  for (auto _ : state) {
    SuperZBuilder builder(scene.camera, st);
    benchmark::DoNotOptimize(builder.Build(scene.materials));
  }
}
BENCHMARK(BM_Build)->Arg(256)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_Composite(benchmark::State& state) {
  const Scene scene = MakeScene(PhantomKind::kSpheres, 128, int(state.range(0)));
  RenderSettings st;
  st.mode = state.range(1) ? CompositeMode::kExact : CompositeMode::kPaper;
  const SuperZBuffer b = SuperZBuilder(scene.camera, st).Build(scene.materials);
  const std::vector<MaterialLook> looks = LooksOf(scene.materials);
  Compositor c;
  Image im;
  for (auto _ : state) c.Composite(b, looks, st, im);
  state.counters["segments/px"] = double(b.num_segments()) / double(b.num_pixels());
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(b.bytes()));
}
BENCHMARK(BM_Composite)
    ->Args({256, 1})
    ->Args({256, 0})
    ->Args({512, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace superz

int main(int argc, char** argv) {
  std::vector<char*> args = superz::TakeSuperzFlags(argc, argv,
                                                    {{"--superz_smoke", &superz::g_smoke},
                                                     {"--superz_quick", &superz::g_quick},
                                                     {"--superz_no_report", &superz::g_no_report}});
  int n = int(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  const double bandwidth = superz::ReadBandwidth(1, superz::g_smoke),
               bandwidth2 = superz::ReadBandwidth(2, superz::g_smoke);
  for (const superz::Config& cfg : superz::Configs()) {
    if (superz::g_no_report) break;
    const superz::Scene scene = superz::MakeScene(cfg.kind, cfg.voxels, cfg.pixels);
    superz::ListReport(scene, bandwidth, bandwidth2);
    if (superz::g_smoke || !superz::g_quick || cfg.pixels == 256) superz::ErrorReport(scene);
    std::fflush(stdout);
  }
  if (superz::g_smoke) return 0;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
