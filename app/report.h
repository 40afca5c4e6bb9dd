#pragma once
// `superz report` (DESIGN.md §10, the paper's Figs. 29-32): error against run time over δ, the
// segmentation criterion, the transparency mode and a global transparency t applied to every
// material. Lists depend on (criterion, δ) only and references on (mode, t) only, so each is made
// once; every (criterion, δ, mode, t) is then a composite compared with the reference of its mode.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "superz/render/image.h"
#include "superz/render/list_statistics.h"
#include "superz/render/render_settings.h"
#include "superz/sim/scene.h"

namespace superz {

struct ReportOptions {
  std::vector<double> deltas;          // empty: 0, 0.1, ..., 1 ({0, 0.5, 1} when quick)
  std::vector<double> transparencies;  // empty: 0.1, 0.2, ..., 1 ({0.5, 1} when quick)
  bool quick = false;
  int composite_repeats = 3;  // composite time = median of this many runs
  int threads = 0;            // build and reference threads; 0: all hardware threads
  /** Called as the work advances: (steps done, steps in all, what comes next), a step a
   * reference image or a composite with its comparison; may be empty. */
  std::function<void(int, int, const std::string&)> progress;
};

/** Errors of an image against its reference, over all pixels. */
struct ImageErrors {
  double mean_opacity = 0;  // mean |A − A_ref|
  double max_opacity = 0;   // max |A − A_ref|
  double mean_color = 0;    // mean over pixels and RGB channels of |c − c_ref|
  double psnr_db = 0;       // of RGB with peak 1; +inf for identical images
};

/** Throws InputError when the sizes differ. */
ImageErrors CompareImages(const Image& image, const Image& reference);

/** One combination of the sweep (a row of report.csv). */
struct ReportRow {
  SegmentCriterion criterion = SegmentCriterion::kLinear;
  double delta = 0;
  CompositeMode mode = CompositeMode::kExact;  // of the composite and of its reference
  double transparency = 1;                     // t given to every material
  double build_seconds = 0;                    // lists for (criterion, δ)
  double composite_seconds = 0;                // median of composite_repeats, one thread
  double reference_seconds = 0;                // reference for (mode, t)
  ImageErrors errors;
  ListStatistics lists;
  double render_composite_ratio = 0;  // reference_seconds / composite_seconds
};

/** One combination's pictures, kept for the page: its composite and the reference it was
 * compared with. */
struct ReportSample {
  SegmentCriterion criterion = SegmentCriterion::kLinear;
  double delta = 0;
  CompositeMode mode = CompositeMode::kExact;
  double transparency = 1;
  Image composite, reference;
};

struct ReportResult {
  std::vector<ReportRow> rows;
  /** Both modes at the linear criterion, the largest δ and the t nearest 0.5. */
  std::vector<ReportSample> samples;
};

/** Runs the sweep on the scene's camera and render settings (δ and criterion replaced). */
ReportResult RunReport(const SceneModel& scene, const ReportOptions& options);

/** The δ and t lists the options stand for. */
std::vector<double> ReportDeltas(const ReportOptions& options);
std::vector<double> ReportTransparencies(const ReportOptions& options);

/** Targets of exact mode at δ = 1, for every t: mean opacity error at most kExactDeltaOneTarget
 * (DESIGN.md) and mean colour error at most kExactColourTarget (issue 15: the colour follows a
 * transparency change, through the segments' colour moments). */
inline constexpr double kExactDeltaOneTarget = 0.01;
inline constexpr double kExactColourTarget = 0.003;
inline bool MeetsExactTargets(const ReportRow& r) {
  return r.errors.mean_opacity <= kExactDeltaOneTarget && r.errors.mean_color <= kExactColourTarget;
}

/** Writes dir/report.csv, the PNG figures, dir/index.html (the self-contained page) and
 * dir/summary.md (dir is created). `machine` describes where the times were measured. Throws
 * InputError when dir cannot be written. */
void WriteReport(const std::filesystem::path& dir, const SceneModel& scene,
                 const ReportResult& result, const std::string& machine);

/** The header line of report.csv (column names, comma separated). */
std::string ReportCsvHeader();

/** Numbers as the report's files print them: "%.6g" and fixed decimals. */
std::string ReportNumber(double v);
std::string ReportFixed(double v, int decimals);

}  // namespace superz
