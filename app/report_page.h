#pragma once
// The documents `superz report` writes beside report.csv and the figures' PNGs: index.html, a page
// that needs nothing else (every picture and the CSV inside it as data: URIs), and summary.md,
// the same tables in Markdown with the figures as image links.

#include <filesystem>
#include <string>
#include <vector>

#include "app/report.h"
#include "app/report_figures.h"
#include "superz/sim/scene.h"

namespace superz {

struct ReportDocument {
  const SceneModel& scene;
  const std::vector<ReportRow>& rows;
  const std::vector<ReportFigure>& figures;  // their PNGs already written as ID.png beside
  std::string machine;                       // where the times were measured
};

/** Throws InputError when the file cannot be written. */
void WriteReportSummary(const std::filesystem::path& file, const ReportDocument& document);

/** Reads the figures' PNGs and report.csv from dir. Throws InputError when one cannot be read or
 * the page cannot be written. */
void WriteReportPage(const std::filesystem::path& file, const std::filesystem::path& dir,
                     const ReportDocument& document);

}  // namespace superz
