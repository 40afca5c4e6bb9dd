#include "app/report_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>

#include "app/plot.h"

namespace superz {
namespace {

constexpr CompositeMode kModes[] = {CompositeMode::kExact, CompositeMode::kPaper};
constexpr SegmentCriterion kCriteria[] = {SegmentCriterion::kLinear, SegmentCriterion::kOptical};
constexpr const char* kErrorLabel = "mean |A − A#dref#u|";
constexpr const char* kErrorText = "mean |A − A_ref|";

// Three significant digits, for captions.
std::string Short(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

std::string Percent(double fraction) { return ReportFixed(100 * fraction, 1) + "%"; }

std::string SettingName(CompositeMode mode, SegmentCriterion c) {
  return ToString(mode) + "/" + ToString(c);
}

std::string Verb(double from, double to) {
  if (to > from * 1.02 && to - from > 1e-9) return "rises";
  if (to < from * 0.98 && from - to > 1e-9) return "falls";
  return "stays level";
}

std::vector<double> SortedDeltas(const std::vector<ReportRow>& rows) {
  std::set<double> s;
  for (const ReportRow& r : rows) s.insert(r.delta);
  return {s.begin(), s.end()};
}

std::vector<double> SortedTransparencies(const std::vector<ReportRow>& rows) {
  std::set<double> s;
  for (const ReportRow& r : rows) s.insert(r.transparency);
  return {s.begin(), s.end()};
}

const ReportSetting* Find(const std::vector<ReportSetting>& settings, CompositeMode mode,
                          SegmentCriterion c, double delta) {
  for (const ReportSetting& s : settings)
    if (s.mode == mode && s.criterion == c && s.delta == delta) return &s;
  return nullptr;
}

const ReportRow* FindRow(const std::vector<ReportRow>& rows, SegmentCriterion c, double delta,
                         CompositeMode mode, double t) {
  for (const ReportRow& r : rows)
    if (r.criterion == c && r.delta == delta && r.mode == mode && r.transparency == t) return &r;
  return nullptr;
}

// "With the linear criterion every δ from 0.1 to 1 gives the same lists ..." for each plateau,
// one sentence for both criteria when theirs are alike.
std::string PlateauSentences(const std::vector<DeltaPlateau>& plateaus, bool about_errors) {
  std::string text;
  for (std::size_t i = 0; i < plateaus.size(); ++i) {
    const DeltaPlateau& p = plateaus[i];
    const bool alike = i + 1 < plateaus.size() && plateaus[i + 1].from == p.from &&
                       plateaus[i + 1].to == p.to && plateaus[i + 1].segments == p.segments &&
                       plateaus[i + 1].same_errors == p.same_errors;
    const std::string who =
        alike ? "either criterion" : "the " + ToString(p.criterion) + " criterion";
    text += " With " + who + " every δ from " + Short(p.from) + " to " + Short(p.to) +
            " gives the same lists (" + std::to_string(p.segments) +
            " segments): δ no longer splits any segment there, the boundaries left are ones δ does "
            "not control.";
    if (about_errors && p.same_errors)
      text += std::string(alike ? " Each criterion's " : " Those ") + std::to_string(p.count) +
              " settings composite the same image, so their points lie on top of each other and "
              "differ in time only by timer noise.";
    if (alike) ++i;
  }
  return text;
}

// "The 11 δ give only 3 distinct lists with the linear criterion and 3 with the optical one."
std::string DistinctListsSentence(const std::vector<ReportRow>& rows) {
  std::string text = "The " + std::to_string(SortedDeltas(rows).size()) + " δ give only";
  for (SegmentCriterion c : kCriteria) {
    std::set<std::tuple<std::size_t, std::size_t, std::size_t>> lists;
    for (const ReportRow& r : rows)
      if (r.criterion == c) lists.insert({r.lists.segments, r.lists.max_segments, r.lists.bytes});
    text += std::string(c == kCriteria[0] ? " " : " and ") + std::to_string(lists.size()) +
            " distinct lists with the " + ToString(c) + " criterion";
  }
  return text + ".";
}

ReportFigure ParetoFigure(const std::vector<ReportRow>& rows,
                          const std::vector<ReportSetting>& settings,
                          const std::vector<DeltaPlateau>& plateaus) {
  const std::vector<double> deltas = SortedDeltas(rows);
  PlotSpec spec;
  spec.title = "Error against composite time";
  spec.width = 980;
  spec.height = 560;
  spec.x_label = "composite time, ms (log, one thread, mean over t)";
  spec.y_label = std::string(kErrorLabel) + " (log, mean over t)";
  spec.log_x = spec.log_y = true;
  const std::vector<ReportSetting> front = ParetoFront(settings);
  PlotSeries front_series{"Pareto front", {}, {}, true};
  for (const ReportSetting& s : front) {
    front_series.x.push_back(s.composite_ms);
    front_series.y.push_back(s.mean_opacity_error);
  }
  spec.series.push_back(std::move(front_series));
  std::string trend;
  for (CompositeMode mode : kModes)
    for (SegmentCriterion c : kCriteria) {
      PlotSeries series{SettingName(mode, c), {}, {}, false};
      for (double d : deltas)
        if (const ReportSetting* s = Find(settings, mode, c, d)) {
          series.x.push_back(s->composite_ms);
          series.y.push_back(s->mean_opacity_error);
        }
      spec.series.push_back(std::move(series));
      const ReportSetting* first = Find(settings, mode, c, deltas.front());
      const ReportSetting* last = Find(settings, mode, c, deltas.back());
      if (first && last && deltas.size() > 1)
        trend += " " + SettingName(mode, c) + ": time " + Short(first->composite_ms) + " → " +
                 Short(last->composite_ms) + " ms, error " + Short(first->mean_opacity_error) +
                 " → " + Short(last->mean_opacity_error) + ".";
    }

  std::string caption =
      "Each point is one setting (mode, criterion, δ) at its composite time (median of the "
      "repeats, one thread) and its " +
      std::string(kErrorText) + " against the reference of its mode, both averaged over the " +
      std::to_string(SortedTransparencies(rows).size()) +
      " values of t; each line joins one mode and criterion in order of δ. The grey line is the "
      "Pareto front: no other setting is both faster and closer to the reference.";
  if (deltas.size() > 1)
    caption +=
        " A larger δ merges more samples into each segment: shorter lists composite "
        "faster and approximate more. From δ = " +
        Short(deltas.front()) + " to " + Short(deltas.back()) + ":" + trend;
  caption += "\nOn the front (fastest first):";
  for (std::size_t i = 0; i < front.size() && i < 6; ++i)
    caption += std::string(i ? "," : "") + " " + SettingName(front[i].mode, front[i].criterion) +
               " δ = " + Short(front[i].delta) + " (" + Short(front[i].composite_ms) + " ms, " +
               Short(front[i].mean_opacity_error) + ")";
  if (front.size() > 6) caption += " and " + std::to_string(front.size() - 6) + " more";
  caption += ".";
  const auto exact = std::count_if(settings.begin(), settings.end(), [](const ReportSetting& s) {
    return !(s.mean_opacity_error > 0);
  });
  if (exact > 0)
    caption += " " + std::to_string(exact) +
               " settings reproduce their reference exactly (error 0) and have no place on the "
               "log axis.";
  if (!plateaus.empty())
    caption += "\n" + DistinctListsSentence(rows) + PlateauSentences(plateaus, true);
  return {"pareto", "Error against run time", spec.title, caption, RenderPlot(spec)};
}

ReportFigure ListSizeFigure(const std::vector<ReportRow>& rows,
                            const std::vector<DeltaPlateau>& plateaus) {
  const std::vector<double> deltas = SortedDeltas(rows);
  PlotSpec spec;
  spec.title = "List size against δ";
  spec.x_label = "δ (segmentation tolerance)";
  spec.y_label = "segments per covered pixel (log)";
  spec.log_y = true;
  std::string trend;
  for (SegmentCriterion c : kCriteria) {
    PlotSeries series{ToString(c), {}, {}, false};
    for (double d : deltas)
      if (const ReportRow* r = FindRow(rows, c, d, rows.front().mode, rows.front().transparency)) {
        series.x.push_back(d);
        series.y.push_back(r->lists.mean_segments);
      }
    if (series.y.size() > 1)
      trend += " " + ToString(c) + ": " + Short(series.y.front()) + " → " + Short(series.y.back()) +
               " (" + Short(series.y.front() / std::max(series.y.back(), 1e-12)) + "× fewer).";
    spec.series.push_back(std::move(series));
  }
  std::string caption =
      "Mean segments per covered pixel in the lists of each criterion, on a log scale. The lists "
      "depend on the criterion and δ only, not on the mode or t. δ = 0 keeps a segment boundary "
      "wherever the classified samples change; a larger δ lets a segment absorb more change.";
  if (deltas.size() > 1)
    caption += " From δ = " + Short(deltas.front()) + " to " + Short(deltas.back()) + ":" + trend;
  if (!plateaus.empty())
    caption += "\n" + DistinctListsSentence(rows) + PlateauSentences(plateaus, false);
  return {"list_size", "Lists and speed against δ", spec.title, caption, RenderPlot(spec)};
}

ReportFigure RatioFigure(const std::vector<ReportRow>& rows,
                         const std::vector<ReportSetting>& settings) {
  const std::vector<double> deltas = SortedDeltas(rows);
  PlotSpec spec;
  spec.title = "Reference time / composite time against δ";
  spec.x_label = "δ (segmentation tolerance)";
  spec.y_label = "reference / composite (log, mean over t)";
  spec.log_y = true;
  const ReportSetting *lowest = nullptr, *highest = nullptr;
  for (CompositeMode mode : kModes)
    for (SegmentCriterion c : kCriteria) {
      PlotSeries series{SettingName(mode, c), {}, {}, false};
      for (double d : deltas)
        if (const ReportSetting* s = Find(settings, mode, c, d)) {
          series.x.push_back(d);
          series.y.push_back(s->render_composite_ratio);
          if (!lowest || s->render_composite_ratio < lowest->render_composite_ratio) lowest = s;
          if (!highest || s->render_composite_ratio > highest->render_composite_ratio) highest = s;
        }
      spec.series.push_back(std::move(series));
    }
  std::string caption =
      "How many times longer the per-sample reference of a mode and t took than one composite "
      "from the lists (the reference on the report's threads, the composite on one), averaged "
      "over t. The reference does not depend on δ, so the ratio follows the composite time: it "
      "grows where the lists shrink.";
  if (lowest && highest)
    caption += " It ranges from " + Short(lowest->render_composite_ratio) + " (" +
               SettingName(lowest->mode, lowest->criterion) + ", δ = " + Short(lowest->delta) +
               ") to " + Short(highest->render_composite_ratio) + " (" +
               SettingName(highest->mode, highest->criterion) + ", δ = " + Short(highest->delta) +
               ").";
  return {"render_composite_ratio", "Lists and speed against δ", spec.title, caption,
          RenderPlot(spec)};
}

std::string SurfaceCaption(const std::vector<ReportRow>& rows, CompositeMode mode,
                           SegmentCriterion c, const std::vector<double>& deltas,
                           const std::vector<double>& ts) {
  auto error = [&](double d, double t) {
    const ReportRow* r = FindRow(rows, c, d, mode, t);
    return r ? r->errors.mean_opacity : 0.0;
  };
  const double d_lo = deltas.front(), d_hi = deltas.back(), t_lo = ts.front(), t_hi = ts.back();
  double worst = -1, worst_d = 0, worst_t = 0;
  for (double d : deltas)
    for (double t : ts)
      if (error(d, t) > worst) worst = error(d, t), worst_d = d, worst_t = t;
  std::string caption =
      std::string(kErrorText) + " of the " + SettingName(mode, c) +
      " composite over δ and t (its z axis fits its own data). At δ = " + Short(d_hi) + " it " +
      Verb(error(d_hi, t_hi), error(d_hi, t_lo)) + " from " + Short(error(d_hi, t_hi)) +
      " at t = " + Short(t_hi) + " to " + Short(error(d_hi, t_lo)) + " at t = " + Short(t_lo) +
      "; at t = " + Short(t_lo) + " it " + Verb(error(d_lo, t_lo), error(d_hi, t_lo)) + " from " +
      Short(error(d_lo, t_lo)) + " at δ = " + Short(d_lo) + " to " + Short(error(d_hi, t_lo)) +
      " at δ = " + Short(d_hi) + ". Largest " + Short(worst) + " at δ = " + Short(worst_d) +
      ", t = " + Short(worst_t) + ".";
  if (mode == CompositeMode::kPaper) {
    const bool grows =
        error(d_hi, t_lo) > error(d_lo, t_lo) && error(d_hi, t_lo) > error(d_hi, t_hi);
    caption +=
        " The paper's Eq. 11 scales a whole segment's opacity by t, which is right for one "
        "sample but not for a segment of many";
    caption += grows
                   ? ", so the error grows as segments lengthen (larger δ) and as t falls below 1."
                   : "; on this scene that does not show as an error growing with δ and 1 − t.";
  } else {
    caption +=
        " Exact mode scales each segment's optical depth by t, right for a segment of any "
        "length, so what is left is the segment approximation itself.";
  }
  return caption;
}

std::vector<ReportFigure> SurfaceFigures(const std::vector<ReportRow>& rows) {
  const std::vector<double> deltas = SortedDeltas(rows), ts = SortedTransparencies(rows);
  if (deltas.size() < 2 || ts.size() < 2)
    return {{"error_surface",
             "Error over δ and t",
             "Error surface",
             "Not drawn: the sweep has " + std::to_string(deltas.size()) + " δ and " +
                 std::to_string(ts.size()) + " t, a surface needs at least two of each.",
             {}}};
  std::vector<ReportFigure> figures;
  for (CompositeMode mode : kModes)
    for (SegmentCriterion c : kCriteria) {
      PlotSurfaceSpec spec;
      spec.title = ToString(mode) + " mode, " + ToString(c) + " criterion";
      spec.x_label = "δ";
      spec.y_label = "t";
      spec.z_label = kErrorLabel;
      spec.x = deltas;
      spec.y = ts;
      for (double d : deltas)
        for (double t : ts) {
          const ReportRow* r = FindRow(rows, c, d, mode, t);
          spec.z.push_back(r ? r->errors.mean_opacity : 0.0);
        }
      figures.push_back({"error_surface_" + ToString(mode) + "_" + ToString(c),
                         "Error over δ and t", spec.title,
                         SurfaceCaption(rows, mode, c, deltas, ts), RenderSurface(spec)});
    }
  return figures;
}

// A round number at least v (1, 2 or 5 × 10^k), for the top of a colour bar.
double RoundUp(double v) {
  const double decade = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * decade >= v * (1 - 1e-6)) return m * decade;  // float noise does not round up
  return 10 * decade;
}

std::vector<ReportFigure> SampleFigures(const std::vector<ReportSample>& samples,
                                        const std::vector<ReportRow>& rows) {
  std::vector<ReportFigure> figures;
  std::vector<const ReportSample*> ordered;
  for (CompositeMode mode : kModes)
    for (const ReportSample& s : samples)
      if (s.mode == mode) ordered.push_back(&s);
  for (const ReportSample* sample : ordered) {
    const ReportSample& s = *sample;
    const std::string what = ToString(s.criterion) + ", δ = " + Short(s.delta) + ", " +
                             ToString(s.mode) + " mode, t = " + Short(s.transparency);
    const std::string section = "Samples: " + ToString(s.mode) + " mode";
    const ReportRow* row = FindRow(rows, s.criterion, s.delta, s.mode, s.transparency);
    figures.push_back({"reference_" + ToString(s.mode), section, "Reference (" + what + ")",
                       "The per-sample reference of " + ToString(s.mode) +
                           " mode at t = " + Short(s.transparency) +
                           ": every ray resampled at the scene's step, what the lists must match.",
                       s.reference});
    std::string composite_caption = "The composite from the lists (" + what + ")";
    if (row)
      composite_caption += ": " + std::string(kErrorText) + " " + Short(row->errors.mean_opacity) +
                           ", PSNR " + ReportFixed(row->errors.psnr_db, 1) + " dB";
    figures.push_back({"composite_" + ToString(s.mode), section, "Composite (" + what + ")",
                       composite_caption + ".", s.composite});

    HeatMapSpec heat;
    heat.title = "|A − A#dref#u| per pixel";
    heat.bar_label = "|A − A#dref#u|";
    heat.columns = s.composite.width;
    heat.rows = s.composite.height;
    std::size_t covered = 0, visible = 0;
    double worst = 0, sum = 0;
    for (std::size_t p = 0; p * 4 < s.composite.rgba.size(); ++p) {
      const double e = std::abs(s.composite.rgba[p * 4 + 3] - s.reference.rgba[p * 4 + 3]);
      heat.values.push_back(float(e));
      sum += e;
      worst = std::max(worst, e);
      covered += s.reference.rgba[p * 4 + 3] > 0;
      visible += e > 1.0 / 255;
    }
    heat.max = RoundUp(std::max(worst, 1e-3));
    std::string caption =
        "|A − A_ref| per pixel of the composite above against its reference, through the colour "
        "map; the bar runs from 0 to " +
        Short(heat.max) + " (each map fits its own errors: compare the bars). Mean " +
        Short(heat.values.empty() ? 0 : sum / double(heat.values.size())) + ", max " +
        Short(worst) + "; " + std::to_string(visible) + " pixels (" +
        Percent(covered ? double(visible) / double(covered) : 0) +
        " of those the reference covers) differ by more than 1/255, one 8-bit step.";
    if (s.transparency == 1)
      caption += " At t = 1 both modes composite alike: what is left is the segment approximation.";
    else if (s.mode == CompositeMode::kPaper)
      caption +=
          " Paper mode scales each segment's opacity by t, so it errs wherever a segment "
          "spans many samples of partial opacity.";
    else
      caption += " Exact mode scales optical depth, so only the segment approximation is left.";
    figures.push_back({"error_map_" + ToString(s.mode), section, "Error map (" + what + ")",
                       caption, RenderHeatMap(heat)});
  }
  return figures;
}

}  // namespace

std::vector<DeltaPlateau> FindDeltaPlateaus(const std::vector<ReportRow>& rows) {
  const std::vector<double> deltas = SortedDeltas(rows);
  std::vector<DeltaPlateau> plateaus;
  for (SegmentCriterion c : kCriteria) {
    const ReportRow* start = nullptr;
    DeltaPlateau run;
    auto close = [&] {
      if (run.count >= 2) plateaus.push_back(run);
    };
    for (double d : deltas) {
      const ReportRow* any = nullptr;
      for (const ReportRow& r : rows)
        if (r.criterion == c && r.delta == d) {
          any = &r;
          break;
        }
      if (!any) continue;
      const bool same_lists = start && any->lists.segments == start->lists.segments &&
                              any->lists.max_segments == start->lists.max_segments &&
                              any->lists.bytes == start->lists.bytes &&
                              any->lists.covered_pixels == start->lists.covered_pixels;
      if (!same_lists) {
        close();
        start = any;
        run = {c, d, d, 1, any->lists.segments, true};
        continue;
      }
      run.to = d;
      ++run.count;
      for (const ReportRow& r : rows)
        if (r.criterion == c && r.delta == d) {
          const ReportRow* first = FindRow(rows, c, run.from, r.mode, r.transparency);
          run.same_errors = run.same_errors && first &&
                            first->errors.mean_opacity == r.errors.mean_opacity &&
                            first->errors.max_opacity == r.errors.max_opacity &&
                            first->errors.mean_color == r.errors.mean_color;
        }
    }
    close();
  }
  return plateaus;
}

std::vector<ReportSetting> AverageOverTransparency(const std::vector<ReportRow>& rows) {
  std::map<std::tuple<int, int, double>, std::pair<ReportSetting, int>> sums;
  for (const ReportRow& r : rows) {
    auto& [s, n] = sums[{int(r.mode), int(r.criterion), r.delta}];
    s.criterion = r.criterion;
    s.delta = r.delta;
    s.mode = r.mode;
    s.composite_ms += r.composite_seconds * 1e3;
    s.mean_opacity_error += r.errors.mean_opacity;
    s.render_composite_ratio += r.render_composite_ratio;
    ++n;
  }
  std::vector<ReportSetting> settings;
  for (auto& [key, sum] : sums) {
    ReportSetting s = sum.first;
    s.composite_ms /= sum.second;
    s.mean_opacity_error /= sum.second;
    s.render_composite_ratio /= sum.second;
    settings.push_back(s);
  }
  return settings;
}

std::vector<ReportSetting> ParetoFront(const std::vector<ReportSetting>& settings) {
  std::vector<ReportSetting> sorted = settings;
  std::sort(sorted.begin(), sorted.end(), [](const ReportSetting& a, const ReportSetting& b) {
    return std::tie(a.composite_ms, a.mean_opacity_error) <
           std::tie(b.composite_ms, b.mean_opacity_error);
  });
  // Fastest first: a setting is on the front when it errs less than every faster one.
  std::vector<ReportSetting> front;
  for (const ReportSetting& s : sorted)
    if (front.empty() || s.mean_opacity_error < front.back().mean_opacity_error) front.push_back(s);
  return front;
}

std::vector<ReportFigure> MakeReportFigures(const ReportResult& result) {
  if (result.rows.empty()) return {};
  const std::vector<ReportSetting> settings = AverageOverTransparency(result.rows);
  const std::vector<DeltaPlateau> plateaus = FindDeltaPlateaus(result.rows);
  std::vector<ReportFigure> figures;
  figures.push_back(ParetoFigure(result.rows, settings, plateaus));
  figures.push_back(ListSizeFigure(result.rows, plateaus));
  figures.push_back(RatioFigure(result.rows, settings));
  for (ReportFigure& f : SurfaceFigures(result.rows)) figures.push_back(std::move(f));
  for (ReportFigure& f : SampleFigures(result.samples, result.rows))
    figures.push_back(std::move(f));
  return figures;
}

}  // namespace superz
