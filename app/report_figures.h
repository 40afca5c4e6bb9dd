#pragma once
// The figures of `superz report` (the page's and summary.md's), each with a caption that says what
// it shows and, read off the data, why it looks as it does: δ that give identical lists, the
// Pareto front, how error and time move with δ and t.

#include <string>
#include <vector>

#include "app/report.h"
#include "superz/render/image.h"

namespace superz {

struct ReportFigure {
  std::string id;       // the page's anchor and the PNG's name without ".png"
  std::string section;  // the page's heading it goes under
  std::string title;
  std::string caption;  // what it shows and why it looks as it does
  Image image;
};

/** Consecutive δ (at least two) of one criterion whose lists are identical: δ no longer splits
 * any segment there. */
struct DeltaPlateau {
  SegmentCriterion criterion = SegmentCriterion::kLinear;
  double from = 0, to = 0;  // the first and last δ of the run
  int count = 0;            // δ values in the run
  std::size_t segments = 0;
  bool same_errors = false;  // every (mode, t) has bit-identical errors across the run
};

std::vector<DeltaPlateau> FindDeltaPlateaus(const std::vector<ReportRow>& rows);

/** One (criterion, δ, mode) of the sweep with its times and errors averaged over t. */
struct ReportSetting {
  SegmentCriterion criterion = SegmentCriterion::kLinear;
  double delta = 0;
  CompositeMode mode = CompositeMode::kExact;
  double composite_ms = 0, mean_opacity_error = 0, render_composite_ratio = 0;
};

/** Settings in (mode, criterion, δ) order. */
std::vector<ReportSetting> AverageOverTransparency(const std::vector<ReportRow>& rows);

/** The settings no other beats in both time and error (neither slower nor worse, one better),
 * fastest first. */
std::vector<ReportSetting> ParetoFront(const std::vector<ReportSetting>& settings);

/** Every figure, drawn: the Pareto view, list size and reference/composite ratio against δ, the
 * error surfaces over (δ, t) and the samples' pictures and error heat maps. */
std::vector<ReportFigure> MakeReportFigures(const ReportResult& result);

}  // namespace superz
