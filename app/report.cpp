#include "app/report.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "app/report_figures.h"
#include "app/report_page.h"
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

constexpr SegmentCriterion kCriteria[] = {SegmentCriterion::kLinear, SegmentCriterion::kOptical};
constexpr CompositeMode kModes[] = {CompositeMode::kPaper, CompositeMode::kExact};

// The t of the samples kept for the page: the one nearest 0.5, where the modes differ.
double SampleTransparency(const std::vector<double>& ts) {
  return *std::min_element(ts.begin(), ts.end(), [](double a, double b) {
    return std::abs(a - 0.5) < std::abs(b - 0.5);
  });
}

}  // namespace

std::string ReportNumber(double v) {
  char text[48];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

std::string ReportFixed(double v, int decimals) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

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

ReportResult RunReport(const SceneModel& scene, const ReportOptions& options) {
  const Camera camera(scene.description.camera);
  RenderSettings settings = scene.description.render;
  std::vector<RenderMaterial> materials = RenderMaterials(scene);
  const std::vector<double> deltas = ReportDeltas(options), ts = ReportTransparencies(options);
  for (double d : deltas)
    if (!(d >= 0 && d <= 1))
      throw InputError("report: delta " + ReportNumber(d) + ", expected [0, 1]");
  for (double t : ts)
    if (!(t > 0 && t <= 1)) throw InputError("report: t " + ReportNumber(t) + ", expected (0, 1]");

  // References once per (mode, t): they do not depend on the lists.
  std::map<std::pair<int, double>, std::pair<Image, double>> references;
  ReferenceRenderer reference(camera, settings,
                              {.apply_alpha_min = true, .threads = options.threads});
  const int total = int(std::size(kModes) * ts.size() +
                        std::size(kCriteria) * deltas.size() * std::size(kModes) * ts.size());
  int done = 0;
  const auto advance = [&](const std::string& next) {
    if (options.progress) options.progress(done, total, next);
  };
  for (CompositeMode mode : kModes)
    for (double t : ts) {
      advance("reference, " + ToString(mode) + " mode, t " + ReportNumber(t));
      Image image = reference.Render(materials, LooksAt(materials, t), mode);
      ++done;
      references[{int(mode), t}] = {std::move(image), reference.last_stats().seconds};
    }

  ReportResult result;
  std::vector<ReportRow>& rows = result.rows;
  const double sample_delta = *std::max_element(deltas.begin(), deltas.end());
  const double sample_t = SampleTransparency(ts);
  Compositor compositor;
  Image image;
  for (SegmentCriterion c : kCriteria)
    for (double delta : deltas) {
      settings.criterion = c;
      settings.delta = delta;
      advance("casting, " + ToString(c) + " delta " + ReportNumber(delta));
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
          if (c == SegmentCriterion::kLinear && delta == sample_delta && t == sample_t)
            result.samples.push_back({c, delta, mode, t, image, ref_image});
          ++done;
          advance(ToString(c) + " delta " + ReportNumber(delta) + ", " + ToString(mode) +
                  " mode, t " + ReportNumber(t));
        }
    }
  return result;
}

std::string ReportCsvHeader() {
  return "criterion,delta,mode,transparency,build_s,composite_s,reference_s,"
         "render_composite_ratio,mean_opacity_error,max_opacity_error,mean_color_error,psnr_db,"
         "segments,covered_pixels,mean_segments_per_covered_pixel,max_segments,bytes_per_pixel";
}

void WriteReport(const std::filesystem::path& dir, const SceneModel& scene,
                 const ReportResult& result, const std::string& machine) {
  const std::vector<ReportRow>& rows = result.rows;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  std::ostringstream csv;
  csv << ReportCsvHeader() << "\n";
  for (const ReportRow& r : rows) {
    csv << ToString(r.criterion) << "," << ReportNumber(r.delta) << "," << ToString(r.mode) << ","
        << ReportNumber(r.transparency) << "," << ReportNumber(r.build_seconds) << ","
        << ReportNumber(r.composite_seconds) << "," << ReportNumber(r.reference_seconds) << ","
        << ReportNumber(r.render_composite_ratio) << "," << ReportNumber(r.errors.mean_opacity)
        << "," << ReportNumber(r.errors.max_opacity) << "," << ReportNumber(r.errors.mean_color)
        << "," << ReportNumber(r.errors.psnr_db) << "," << r.lists.segments << ","
        << r.lists.covered_pixels << "," << ReportNumber(r.lists.mean_segments) << ","
        << r.lists.max_segments << "," << ReportNumber(r.lists.bytes_per_pixel) << "\n";
  }
  WriteFileAtomically(dir / "report.csv", csv.str());
  const std::vector<ReportFigure> figures = MakeReportFigures(result);
  for (const ReportFigure& f : figures)
    if (f.image.width > 0) WriteImage(dir / (f.id + ".png"), f.image);
  const ReportDocument document{scene, rows, figures, machine};
  WriteReportSummary(dir / "summary.md", document);
  WriteReportPage(dir / "index.html", dir, document);
}

}  // namespace superz
