#include <set>
#include <sstream>

#include "app/report_page.h"
#include "superz/base/check.h"
#include "superz/base/output_file.h"
#include "superz/render/camera.h"

namespace superz {

void WriteReportSummary(const std::filesystem::path& file, const ReportDocument& document) {
  const SceneModel& scene = document.scene;
  const std::vector<ReportRow>& rows = document.rows;
  const std::string& machine = document.machine;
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
  for (double d : deltas) out << (d == *deltas.begin() ? "" : ", ") << ReportNumber(d);
  out << "}, t in {";
  for (double t : ts) out << (t == *ts.begin() ? "" : ", ") << ReportNumber(t);
  out << "} given to every material, criteria linear and optical, modes paper and exact ("
      << rows.size() << " combinations). Every error is against the per-sample reference of the "
      << "same mode (paper: alpha -> t*alpha; exact: alpha -> 1-(1-alpha)^t). Composite times are "
      << "one thread; build and reference times use the report's threads (all hardware threads "
      << "by default), so reference/composite is not a per-thread ratio.\n\n";

  bool all_pass = true;
  out << "## Target: exact mode, delta = " << ReportNumber(last_delta)
      << ", mean opacity error <= " << kExactDeltaOneTarget
      << " and mean colour error <= " << kExactColourTarget << " for every t\n\n";
  if (last_delta != 1.0)
    out << "(The sweep does not reach delta = 1; the largest delta is shown.)\n\n";
  out << "| criterion | t | mode | mean opacity error | max opacity error | mean colour error | "
         "result |\n"
      << "|---|---|---|---|---|---|---|\n";
  for (const ReportRow& r : rows) {
    if (r.mode != CompositeMode::kExact || r.delta != last_delta) continue;
    const bool pass = MeetsExactTargets(r);
    all_pass = all_pass && pass;
    out << "| " << ToString(r.criterion) << " | " << ReportNumber(r.transparency) << " | exact | "
        << ReportFixed(r.errors.mean_opacity, 5) << " | " << ReportFixed(r.errors.max_opacity, 4)
        << " | " << ReportFixed(r.errors.mean_color, 5) << " | " << (pass ? "PASS" : "FAIL")
        << " |\n";
  }
  out << "\nOverall: **" << (all_pass ? "PASS" : "FAIL") << "**\n\n";

  out << "## Every mode at delta = " << ReportNumber(last_delta) << "\n\n"
      << "| criterion | mode | t | mean opacity err | max opacity err | mean colour err | PSNR dB "
         "| segments/covered px | composite ms | reference s | reference/composite |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ReportRow& r : rows) {
    if (r.delta != last_delta) continue;
    out << "| " << ToString(r.criterion) << " | " << ToString(r.mode) << " | "
        << ReportNumber(r.transparency) << " | " << ReportFixed(r.errors.mean_opacity, 5) << " | "
        << ReportFixed(r.errors.max_opacity, 4) << " | " << ReportFixed(r.errors.mean_color, 5)
        << " | " << ReportFixed(r.errors.psnr_db, 1) << " | "
        << ReportFixed(r.lists.mean_segments, 2) << " | "
        << ReportFixed(r.composite_seconds * 1e3, 2) << " | " << ReportFixed(r.reference_seconds, 3)
        << " | " << ReportFixed(r.render_composite_ratio, 1) << " |\n";
  }

  out << "\n## Lists and build time per delta (the same for every mode and t)\n\n"
      << "| criterion | delta | segments/covered px | max segments | bytes/px | build s |\n"
      << "|---|---|---|---|---|---|\n";
  std::set<std::pair<int, double>> seen;
  for (const ReportRow& r : rows)
    if (seen.insert({int(r.criterion), r.delta}).second)
      out << "| " << ToString(r.criterion) << " | " << ReportNumber(r.delta) << " | "
          << ReportFixed(r.lists.mean_segments, 2) << " | " << r.lists.max_segments << " | "
          << ReportFixed(r.lists.bytes_per_pixel, 1) << " | " << ReportFixed(r.build_seconds, 3)
          << " |\n";

  out << "\n## Figures\n\nThe same figures, with these captions, are on `index.html`, a page "
         "that holds everything it shows.\n";
  std::string section;
  for (const ReportFigure& f : document.figures) {
    if (f.section != section) out << "\n### " << (section = f.section) << "\n";
    if (f.image.width > 0) out << "\n![" << f.title << "](" << f.id << ".png)\n";
    std::string caption = f.caption;  // its lines are paragraphs
    for (std::size_t at = caption.find('\n'); at != std::string::npos;
         at = caption.find('\n', at + 2))
      caption.replace(at, 1, "\n\n");
    out << "\n" << caption << "\n";
  }

  out << "\n## Files\n\n"
      << "- `index.html`: this report as a page (figures and the CSV inside it).\n"
      << "- `report.csv`: one row per combination; columns: criterion (linear|optical), delta, "
         "mode (paper|exact: of the composite and its reference), transparency (t of every "
         "material), build_s (lists for this criterion and delta), composite_s (median, one "
         "thread), reference_s (reference of this mode and t), render_composite_ratio "
         "(reference_s / composite_s), mean_opacity_error, max_opacity_error (|A - A_ref| over "
         "all pixels), mean_color_error (mean |c - c_ref| over pixels and RGB), psnr_db (RGB, "
         "peak 1), segments, covered_pixels, mean_segments_per_covered_pixel, max_segments, "
         "bytes_per_pixel.\n"
      << "- `ID.png`: the figures above.\n";
  WriteFileAtomically(file, out.str());
}

}  // namespace superz
