#include "app/report.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "app/plot.h"
#include "superz/base/check.h"
#include "superz/base/output_file.h"
#include "superz/render/camera.h"
#include "superz/render/compositor.h"
#include "superz/render/reference_renderer.h"
#include "superz/sim/percentiles.h"
#include "superz/sim/scene_runtime.h"

namespace superz {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::vector<double> Steps(double first, double step, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(std::round((first + step * i) * 1e9) / 1e9);
  return v;
}

// Looks with every shown material at transparency t.
std::vector<MaterialLook> LooksAt(const std::vector<RenderMaterial>& materials, double t) {
  std::vector<MaterialLook> looks = LooksOf(materials);
  for (std::size_t m = 0; m < looks.size(); ++m)
    looks[m].transparency = materials[m].shown() ? t : 0;
  return looks;
}

const char* Name(SegmentCriterion c) {
  return c == SegmentCriterion::kLinear ? "linear" : "optical";
}
const char* Name(CompositeMode m) { return m == CompositeMode::kExact ? "exact" : "paper"; }

std::string Fixed(double v, int decimals) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

std::string General(double v) {
  char text[48];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

constexpr SegmentCriterion kCriteria[] = {SegmentCriterion::kLinear, SegmentCriterion::kOptical};
constexpr CompositeMode kModes[] = {CompositeMode::kPaper, CompositeMode::kExact};

void WritePlots(const std::filesystem::path& dir, const std::vector<ReportRow>& rows) {
  std::set<double> ts;
  for (const ReportRow& r : rows) ts.insert(r.transparency);

  // Mean opacity error against δ, one series per t, one plot per mode and criterion.
  for (CompositeMode mode : kModes)
    for (SegmentCriterion c : kCriteria) {
      PlotSpec spec;
      spec.title = std::string("Mean opacity error, ") + Name(mode) + " mode, " + Name(c);
      spec.x_label = "delta";
      spec.y_label = "mean |A - A_ref|";
      int k = 0;
      for (double t : ts) {
        PlotSeries s;
        s.label = "t=" + General(t);
        s.color = PlotColor(k++);
        for (const ReportRow& r : rows)
          if (r.mode == mode && r.criterion == c && r.transparency == t) {
            s.x.push_back(r.delta);
            s.y.push_back(r.errors.mean_opacity);
          }
        spec.series.push_back(std::move(s));
      }
      WritePlot(dir / (std::string("opacity_error_") + Name(mode) + "_" + Name(c) + ".png"), spec);
    }

  // Per (criterion, δ): list statistics and build time (the same for every mode and t).
  PlotSpec segments{
      "Segments per covered pixel", "delta", "mean segments (log)", 640, 440, true, {}};
  PlotSpec build{"Build (ray cast) time", "delta", "seconds", 640, 440, false, {}};
  int k = 0;
  for (SegmentCriterion c : kCriteria) {
    PlotSeries s{Name(c), {}, {}, PlotColor(k)}, b{Name(c), {}, {}, PlotColor(k)};
    ++k;
    std::set<double> seen;
    for (const ReportRow& r : rows)
      if (r.criterion == c && seen.insert(r.delta).second) {
        s.x.push_back(r.delta);
        s.y.push_back(r.lists.mean_segments);
        b.x.push_back(r.delta);
        b.y.push_back(r.build_seconds);
      }
    segments.series.push_back(std::move(s));
    build.series.push_back(std::move(b));
  }
  WritePlot(dir / "segments_per_pixel.png", segments);
  WritePlot(dir / "build_time.png", build);

  // Composite time against δ and error against composite time, per mode and criterion, both
  // averaged over t.
  PlotSpec composite{
      "Composite time (mean over t)", "delta", "ms, one thread (log)", 640, 440, true, {}};
  PlotSpec tradeoff{"Error against composite time (mean over t)",
                    "composite ms, one thread",
                    "mean |A - A_ref|",
                    640,
                    440,
                    false,
                    {}};
  k = 0;
  for (CompositeMode mode : kModes)
    for (SegmentCriterion c : kCriteria) {
      const std::string label = std::string(Name(mode)) + "/" + Name(c);
      PlotSeries ct{label, {}, {}, PlotColor(k)}, et{label, {}, {}, PlotColor(k)};
      ++k;
      std::map<double, std::pair<double, double>> sum;  // δ → (ms, error) sums
      std::map<double, int> count;
      for (const ReportRow& r : rows)
        if (r.mode == mode && r.criterion == c) {
          sum[r.delta].first += r.composite_seconds * 1e3;
          sum[r.delta].second += r.errors.mean_opacity;
          ++count[r.delta];
        }
      for (const auto& [delta, s] : sum) {
        const double n = count[delta];
        ct.x.push_back(delta);
        ct.y.push_back(s.first / n);
        et.x.push_back(s.first / n);
        et.y.push_back(s.second / n);
      }
      composite.series.push_back(std::move(ct));
      tradeoff.series.push_back(std::move(et));
    }
  WritePlot(dir / "composite_time.png", composite);
  WritePlot(dir / "error_vs_time.png", tradeoff);
}

void WriteSummary(const std::filesystem::path& file, const SceneModel& scene,
                  const std::vector<ReportRow>& rows, const std::string& machine) {
  std::ostringstream out;  // written whole at the end (base/output_file.h)
  const CameraSpec& cam = scene.description.camera;
  std::set<double> deltas, ts;
  for (const ReportRow& r : rows) deltas.insert(r.delta), ts.insert(r.transparency);
  const double last_delta = deltas.empty() ? 1.0 : *deltas.rbegin();

  out << "# superz report: " << scene.description.file.filename().string() << "\n\n";
  out << "Scene `" << scene.description.file.string() << "`, image " << cam.width << "x"
      << cam.height << ", step " << scene.description.render.step << " mm, alpha_min "
      << scene.description.render.alpha_min << ". Measured on: " << machine << ".\n\n";
  out << "Sweep: delta in {";
  for (double d : deltas) out << (d == *deltas.begin() ? "" : ", ") << General(d);
  out << "}, t in {";
  for (double t : ts) out << (t == *ts.begin() ? "" : ", ") << General(t);
  out << "} given to every material, criteria linear and optical, modes paper and exact ("
      << rows.size() << " combinations). Every error is against the per-sample reference of the "
      << "same mode (paper: alpha -> t*alpha; exact: alpha -> 1-(1-alpha)^t). Composite times are "
      << "one thread; build and reference times use the report's threads (all hardware threads "
      << "by default), so reference/composite is not a per-thread ratio.\n\n";

  bool all_pass = true;
  out << "## Target: exact mode, delta = " << General(last_delta)
      << ", mean opacity error <= " << kExactDeltaOneTarget << " for every t\n\n";
  if (last_delta != 1.0)
    out << "(The sweep does not reach delta = 1; the largest delta is shown.)\n\n";
  out << "| criterion | t | mode | mean opacity error | max opacity error | result |\n"
      << "|---|---|---|---|---|---|\n";
  for (const ReportRow& r : rows) {
    if (r.mode != CompositeMode::kExact || r.delta != last_delta) continue;
    const bool pass = r.errors.mean_opacity <= kExactDeltaOneTarget;
    all_pass = all_pass && pass;
    out << "| " << Name(r.criterion) << " | " << General(r.transparency) << " | exact | "
        << Fixed(r.errors.mean_opacity, 5) << " | " << Fixed(r.errors.max_opacity, 4) << " | "
        << (pass ? "PASS" : "FAIL") << " |\n";
  }
  out << "\nOverall: **" << (all_pass ? "PASS" : "FAIL") << "**\n\n";

  out << "## Every mode at delta = " << General(last_delta) << "\n\n"
      << "| criterion | mode | t | mean opacity err | max opacity err | mean colour err | PSNR dB "
         "| segments/covered px | composite ms | reference s | reference/composite |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ReportRow& r : rows) {
    if (r.delta != last_delta) continue;
    out << "| " << Name(r.criterion) << " | " << Name(r.mode) << " | " << General(r.transparency)
        << " | " << Fixed(r.errors.mean_opacity, 5) << " | " << Fixed(r.errors.max_opacity, 4)
        << " | " << Fixed(r.errors.mean_color, 5) << " | " << Fixed(r.errors.psnr_db, 1) << " | "
        << Fixed(r.lists.mean_segments, 2) << " | " << Fixed(r.composite_seconds * 1e3, 2) << " | "
        << Fixed(r.reference_seconds, 3) << " | " << Fixed(r.render_composite_ratio, 1) << " |\n";
  }

  out << "\n## Lists and build time per delta (the same for every mode and t)\n\n"
      << "| criterion | delta | segments/covered px | max segments | bytes/px | build s |\n"
      << "|---|---|---|---|---|---|\n";
  std::set<std::pair<int, double>> seen;
  for (const ReportRow& r : rows)
    if (seen.insert({int(r.criterion), r.delta}).second)
      out << "| " << Name(r.criterion) << " | " << General(r.delta) << " | "
          << Fixed(r.lists.mean_segments, 2) << " | " << r.lists.max_segments << " | "
          << Fixed(r.lists.bytes_per_pixel, 1) << " | " << Fixed(r.build_seconds, 3) << " |\n";

  out << "\n## Files\n\n"
      << "- `report.csv`: one row per combination; columns: criterion (linear|optical), delta, "
         "mode (paper|exact: of the composite and its reference), transparency (t of every "
         "material), build_s (lists for this criterion and delta), composite_s (median, one "
         "thread), reference_s (reference of this mode and t), render_composite_ratio "
         "(reference_s / composite_s), mean_opacity_error, max_opacity_error (|A - A_ref| over "
         "all pixels), mean_color_error (mean |c - c_ref| over pixels and RGB), psnr_db (RGB, "
         "peak 1), segments, covered_pixels, mean_segments_per_covered_pixel, max_segments, "
         "bytes_per_pixel.\n"
      << "- `opacity_error_{paper,exact}_{linear,optical}.png`: mean opacity error against delta, "
         "one line per t.\n"
      << "- `segments_per_pixel.png`, `build_time.png`: lists and cast time against delta.\n"
      << "- `composite_time.png`, `error_vs_time.png`: composite time against delta and error "
         "against composite time, per mode and criterion, averaged over t.\n";
  WriteFileAtomically(file, out.str());
}

}  // namespace

std::vector<double> ReportDeltas(const ReportOptions& o) {
  if (!o.deltas.empty()) return o.deltas;
  return o.quick ? std::vector<double>{0.0, 0.5, 1.0} : Steps(0.0, 0.1, 11);
}

std::vector<double> ReportTransparencies(const ReportOptions& o) {
  if (!o.transparencies.empty()) return o.transparencies;
  return o.quick ? std::vector<double>{0.5, 1.0} : Steps(0.1, 0.1, 10);
}

ImageErrors CompareImages(const Image& image, const Image& reference) {
  if (image.width != reference.width || image.height != reference.height)
    throw InputError("CompareImages: image " + std::to_string(image.width) + "x" +
                     std::to_string(image.height) + " against a reference of " +
                     std::to_string(reference.width) + "x" + std::to_string(reference.height) +
                     ", expected the same size");
  ImageErrors e;
  const std::size_t n = std::size_t(image.width) * std::size_t(image.height);
  double sum_a = 0, sum_c = 0, sum_sq = 0;
  for (std::size_t p = 0; p < n; ++p) {
    const float* a = &image.rgba[p * 4];
    const float* b = &reference.rgba[p * 4];
    const double da = std::abs(double(a[3]) - b[3]);
    sum_a += da;
    e.max_opacity = std::max(e.max_opacity, da);
    for (int c = 0; c < 3; ++c) {
      const double d = double(a[c]) - b[c];
      sum_c += std::abs(d);
      sum_sq += d * d;
    }
  }
  if (n == 0) return e;
  e.mean_opacity = sum_a / double(n);
  e.mean_color = sum_c / double(3 * n);
  const double mse = sum_sq / double(3 * n);
  e.psnr_db = mse > 0 ? -10.0 * std::log10(mse) : INFINITY;
  return e;
}

std::vector<ReportRow> RunReport(const SceneModel& scene, const ReportOptions& options) {
  const Camera camera(scene.description.camera);
  RenderSettings settings = scene.description.render;
  std::vector<RenderMaterial> materials = RenderMaterials(scene);
  const std::vector<double> deltas = ReportDeltas(options), ts = ReportTransparencies(options);
  for (double d : deltas)
    if (!(d >= 0 && d <= 1)) throw InputError("report: delta " + General(d) + ", expected [0, 1]");
  for (double t : ts)
    if (!(t > 0 && t <= 1)) throw InputError("report: t " + General(t) + ", expected (0, 1]");

  // References once per (mode, t): they do not depend on the lists.
  std::map<std::pair<int, double>, std::pair<Image, double>> references;
  ReferenceRenderer reference(camera, settings,
                              {.apply_alpha_min = true, .threads = options.threads});
  for (CompositeMode mode : kModes)
    for (double t : ts) {
      Image image = reference.Render(materials, LooksAt(materials, t), mode);
      references[{int(mode), t}] = {std::move(image), reference.last_stats().seconds};
    }

  std::vector<ReportRow> rows;
  const int total = int(std::size(kCriteria) * deltas.size() * std::size(kModes) * ts.size());
  Compositor compositor;
  Image image;
  for (SegmentCriterion c : kCriteria)
    for (double delta : deltas) {
      settings.criterion = c;
      settings.delta = delta;
      const SceneRuntime runtime(scene, {.build = {.threads = options.threads},
                                         .settings = settings,
                                         .haptics = RuntimeHaptics::kNone});
      const SuperZBuffer& buffer = runtime.buffer();
      const double build_seconds = runtime.build_stats().seconds;
      const ListStatistics lists = MeasureLists(buffer);
      for (CompositeMode mode : kModes) compositor.Reserve(buffer, mode);
      for (CompositeMode mode : kModes)
        for (double t : ts) {
          RenderSettings s = settings;
          s.mode = mode;
          const std::vector<MaterialLook> looks = LooksAt(materials, t);
          std::vector<double> seconds;
          for (int i = 0; i < std::max(1, options.composite_repeats); ++i) {
            const auto start = Clock::now();
            compositor.Composite(buffer, looks, s, image);
            seconds.push_back(Since(start));
          }
          const auto& [ref_image, ref_seconds] = references.at({int(mode), t});
          ReportRow r;
          r.criterion = c;
          r.delta = delta;
          r.mode = mode;
          r.transparency = t;
          r.build_seconds = build_seconds;
          r.composite_seconds = Summarize(seconds).median;
          r.reference_seconds = ref_seconds;
          r.errors = CompareImages(image, ref_image);
          r.lists = lists;
          r.render_composite_ratio =
              r.composite_seconds > 0 ? ref_seconds / r.composite_seconds : 0;
          rows.push_back(r);
          if (options.progress) options.progress(int(rows.size()), total);
        }
    }
  return rows;
}

std::string ReportCsvHeader() {
  return "criterion,delta,mode,transparency,build_s,composite_s,reference_s,"
         "render_composite_ratio,mean_opacity_error,max_opacity_error,mean_color_error,psnr_db,"
         "segments,covered_pixels,mean_segments_per_covered_pixel,max_segments,bytes_per_pixel";
}

void WriteReport(const std::filesystem::path& dir, const SceneModel& scene,
                 const std::vector<ReportRow>& rows, const std::string& machine) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  std::ostringstream csv;
  csv << ReportCsvHeader() << "\n";
  for (const ReportRow& r : rows) {
    csv << Name(r.criterion) << "," << General(r.delta) << "," << Name(r.mode) << ","
        << General(r.transparency) << "," << General(r.build_seconds) << ","
        << General(r.composite_seconds) << "," << General(r.reference_seconds) << ","
        << General(r.render_composite_ratio) << "," << General(r.errors.mean_opacity) << ","
        << General(r.errors.max_opacity) << "," << General(r.errors.mean_color) << ","
        << General(r.errors.psnr_db) << "," << r.lists.segments << "," << r.lists.covered_pixels
        << "," << General(r.lists.mean_segments) << "," << r.lists.max_segments << ","
        << General(r.lists.bytes_per_pixel) << "\n";
  }
  WriteFileAtomically(dir / "report.csv", csv.str());
  WritePlots(dir, rows);
  WriteSummary(dir / "summary.md", scene, rows, machine);
}

}  // namespace superz
