#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include "app/base64.h"
#include "app/report_page.h"
#include "superz/base/check.h"
#include "superz/base/output_file.h"
#include "superz/render/camera.h"

namespace superz {
namespace {

constexpr const char* kStyle = R"(
body { font-family: "DejaVu Sans", sans-serif; margin: 24px auto; max-width: 1240px;
       padding: 0 16px; color: #111; background: #fff; line-height: 1.45; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { font-size: 1.25em; border-bottom: 1px solid #ccc; padding-bottom: 4px; margin-top: 1.8em; }
.grid { display: grid; grid-template-columns: repeat(auto-fit, minmax(520px, 1fr)); gap: 20px; }
.pictures { grid-template-columns: repeat(auto-fit, minmax(300px, 1fr)); }
figure { margin: 0; }
figure img { max-width: 100%; height: auto; display: block; border: 1px solid #ddd; }
.pictures figure img.picture { width: 100%; image-rendering: pixelated; background: #000; }
figcaption { font-size: 0.9em; margin-top: 6px; }
figcaption b { display: block; }
table { border-collapse: collapse; font-size: 0.9em; margin: 8px 0; }
td, th { border: 1px solid #ccc; padding: 2px 8px; text-align: right; }
th { background: #f2f2f2; }
.pass { color: #070; font-weight: bold; } .fail { color: #b00; font-weight: bold; }
)";

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

std::string ReadBytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot read it back for the report page");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

bool IsPicture(const ReportFigure& f) { return f.section.rfind("Samples", 0) == 0; }

// The target's verdict and, per t, each criterion's errors at the largest δ in exact mode.
void WriteTarget(std::ostream& out, const std::vector<ReportRow>& rows) {
  double last_delta = 0;
  for (const ReportRow& r : rows) last_delta = std::max(last_delta, r.delta);
  std::set<double> ts;
  for (const ReportRow& r : rows) ts.insert(r.transparency);
  const SegmentCriterion criteria[] = {SegmentCriterion::kLinear, SegmentCriterion::kOptical};
  bool all_pass = true;
  std::ostringstream table;
  table << "<table><tr><th>t</th>";
  for (SegmentCriterion c : criteria)
    table << "<th>" << ToString(c) << ": mean |A − A<sub>ref</sub>|</th><th>" << ToString(c)
          << ": max</th><th>" << ToString(c) << ": mean colour error</th>";
  table << "<th>result</th></tr>\n";
  for (double t : ts) {
    bool pass = true;
    table << "<tr><td>" << ReportNumber(t) << "</td>";
    for (SegmentCriterion c : criteria) {
      const ReportRow* row = nullptr;
      for (const ReportRow& r : rows)
        if (r.mode == CompositeMode::kExact && r.delta == last_delta && r.transparency == t &&
            r.criterion == c)
          row = &r;
      if (!row) {
        table << "<td></td><td></td><td></td>";
        continue;
      }
      pass = pass && MeetsExactTargets(*row);
      table << "<td>" << ReportFixed(row->errors.mean_opacity, 5) << "</td><td>"
            << ReportFixed(row->errors.max_opacity, 4) << "</td><td>"
            << ReportFixed(row->errors.mean_color, 5) << "</td>";
    }
    all_pass = all_pass && pass;
    table << "<td class=\"" << (pass ? "pass\">PASS" : "fail\">FAIL") << "</td></tr>\n";
  }
  table << "</table>\n";
  out << "<h2 id=\"target\">Target: exact mode, δ = " << ReportNumber(last_delta)
      << ", mean |A − A<sub>ref</sub>| ≤ " << kExactDeltaOneTarget << " and mean colour error ≤ "
      << kExactColourTarget << " for every t: <span class=\""
      << (all_pass ? "pass\">PASS" : "fail\">FAIL") << "</span></h2>\n"
      << table.str();
}

void WriteFigure(std::ostream& out, const std::filesystem::path& dir, const ReportFigure& f) {
  out << "<figure id=\"" << f.id << "\">";
  if (f.image.width > 0)
    out << "<img" << (IsPicture(f) && f.id.rfind("error_map", 0) != 0 ? " class=\"picture\"" : "")
        << " alt=\"" << Escape(f.title) << "\" width=\"" << f.image.width << "\" height=\""
        << f.image.height << "\" src=\"data:image/png;base64,"
        << Base64(ReadBytes(dir / (f.id + ".png"))) << "\">";
  // The caption's lines are its paragraphs.
  std::string caption = Escape(f.caption);
  for (std::size_t at = caption.find('\n'); at != std::string::npos; at = caption.find('\n', at))
    caption.replace(at, 1, "<br>");
  out << "<figcaption><b>" << Escape(f.title) << "</b>" << caption << "</figcaption></figure>\n";
}

}  // namespace

void WriteReportPage(const std::filesystem::path& file, const std::filesystem::path& dir,
                     const ReportDocument& document) {
  const SceneModel& scene = document.scene;
  const std::vector<ReportRow>& rows = document.rows;
  const CameraSpec& cam = scene.description.camera;
  std::set<double> deltas, ts;
  for (const ReportRow& r : rows) deltas.insert(r.delta), ts.insert(r.transparency);
  auto list = [](const std::set<double>& values) {
    std::string text;
    for (double v : values) text += (text.empty() ? "" : ", ") + ReportNumber(v);
    return text;
  };

  std::ostringstream out;
  const std::string name = Escape(scene.description.file.filename().string());
  out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>superz report: "
      << name << "</title>\n<style>" << kStyle << "</style></head><body>\n"
      << "<h1>superz report: " << name << "</h1>\n<p>Scene <code>"
      << Escape(scene.description.file.string()) << "</code>, image " << cam.width << "×"
      << cam.height << ", step " << scene.description.render.step << " mm, alpha_min "
      << scene.description.render.alpha_min << ". Measured on: " << Escape(document.machine)
      << ".</p>\n<p>Sweep: δ in {" << list(deltas) << "}, t in {" << list(ts)
      << "} given to every material, criteria linear and optical, modes paper and exact ("
      << rows.size()
      << " combinations). Every error is against the per-sample reference of the same mode "
         "(paper: α → tα; exact: α → 1 − (1 − α)<sup>t</sup>). Composite times are one thread; "
         "build and reference times use the report's threads. The numbers behind every figure: "
         "<a download=\"report.csv\" href=\"data:text/csv;base64,"
      << Base64(ReadBytes(dir / "report.csv"))
      << "\">report.csv</a> (also beside this page, its columns described in summary.md).</p>\n";
  WriteTarget(out, rows);

  std::string section;
  bool open = false;
  for (const ReportFigure& f : document.figures) {
    if (f.section != section) {
      if (open) out << "</div>\n";
      section = f.section;
      out << "<h2>" << Escape(section) << "</h2>\n<div class=\"grid"
          << (IsPicture(f) ? " pictures" : "") << "\">\n";
      open = true;
    }
    WriteFigure(out, dir, f);
  }
  if (open) out << "</div>\n";
  out << "</body></html>\n";

  WriteFileAtomically(file, out.str());
}

}  // namespace superz
