#include "app/report_figures.h"

#include <gmock/gmock.h>

#include <gtest/gtest.h>

#include <functional>

namespace superz {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

using SegmentsOf = std::function<std::size_t(SegmentCriterion, double)>;
using ErrorOf = std::function<double(SegmentCriterion, double, CompositeMode, double)>;

// A sweep over δ {0, 0.5, 1}, t `ts`, both modes and criteria, with the lists and errors the
// functions give; the composite time is 1 µs per segment, the reference 10 ms.
std::vector<ReportRow> Sweep(const SegmentsOf& segments, const ErrorOf& error,
                             std::vector<double> ts = {0.5, 1}) {
  std::vector<ReportRow> rows;
  for (SegmentCriterion c : {SegmentCriterion::kLinear, SegmentCriterion::kOptical})
    for (double d : {0.0, 0.5, 1.0})
      for (CompositeMode mode : {CompositeMode::kPaper, CompositeMode::kExact})
        for (double t : ts) {
          ReportRow r;
          r.criterion = c;
          r.delta = d;
          r.mode = mode;
          r.transparency = t;
          r.lists.segments = segments(c, d);
          r.lists.max_segments = r.lists.segments / 10;
          r.lists.covered_pixels = 100;
          r.lists.mean_segments = double(r.lists.segments) / 100;
          r.composite_seconds = 1e-6 * double(r.lists.segments);
          r.reference_seconds = 0.01;
          r.render_composite_ratio = r.reference_seconds / r.composite_seconds;
          r.errors.mean_opacity = error(c, d, mode, t);
          rows.push_back(r);
        }
  return rows;
}

// Linear lists stop changing after δ = 0.5; optical ones change at every δ.
std::size_t PlateauAfterHalf(SegmentCriterion c, double d) {
  if (c == SegmentCriterion::kLinear) return d == 0 ? 1000 : 200;
  return d == 0 ? 1000 : d == 0.5 ? 500 : 200;
}

// The error a composite of those lists would have: a function of the lists and (mode, t).
double ErrorOfLists(SegmentCriterion c, double d, CompositeMode mode, double t) {
  const double coarse = 1.0 - double(PlateauAfterHalf(c, d)) / 1000;
  return mode == CompositeMode::kPaper ? coarse * (1.5 - t) : 0.01 * coarse * t;
}

TEST(FindDeltaPlateaus, FindsTheDeltasThatGiveTheSameLists) {
  const std::vector<DeltaPlateau> plateaus =
      FindDeltaPlateaus(Sweep(PlateauAfterHalf, ErrorOfLists));
  ASSERT_EQ(plateaus.size(), 1u);
  EXPECT_EQ(plateaus[0].criterion, SegmentCriterion::kLinear);
  EXPECT_EQ(plateaus[0].from, 0.5);
  EXPECT_EQ(plateaus[0].to, 1.0);
  EXPECT_EQ(plateaus[0].count, 2);
  EXPECT_EQ(plateaus[0].segments, 200u);
  EXPECT_TRUE(plateaus[0].same_errors);
}

TEST(FindDeltaPlateaus, SaysWhenTheErrorsDifferDespiteTheLists) {
  const std::vector<DeltaPlateau> plateaus = FindDeltaPlateaus(Sweep(
      PlateauAfterHalf, [](SegmentCriterion, double d, CompositeMode, double) { return 0.1 * d; }));
  ASSERT_EQ(plateaus.size(), 1u);
  EXPECT_FALSE(plateaus[0].same_errors);
}

TEST(FindDeltaPlateaus, NoneWhenEveryDeltaChangesTheLists) {
  EXPECT_TRUE(FindDeltaPlateaus(
                  Sweep([](SegmentCriterion, double d) { return std::size_t(1000 - 500 * d); },
                        ErrorOfLists))
                  .empty());
}

TEST(AverageOverTransparency, MeansTimeErrorAndRatioOverT) {
  const std::vector<ReportSetting> settings =
      AverageOverTransparency(Sweep(PlateauAfterHalf, ErrorOfLists));
  ASSERT_EQ(settings.size(), 2u * 2u * 3u);
  for (const ReportSetting& s : settings) {
    if (s.mode != CompositeMode::kPaper || s.criterion != SegmentCriterion::kOptical ||
        s.delta != 0.5)
      continue;
    EXPECT_DOUBLE_EQ(s.composite_ms, 0.5);               // 500 segments at 1 µs
    EXPECT_DOUBLE_EQ(s.mean_opacity_error, 0.5 * 0.75);  // coarse 0.5 × mean of (1.5 − t)
    EXPECT_DOUBLE_EQ(s.render_composite_ratio, 20);
  }
}

TEST(ParetoFront, KeepsTheSettingsNothingBeats) {
  auto at = [](double ms, double error) {
    ReportSetting s;
    s.composite_ms = ms;
    s.mean_opacity_error = error;
    return s;
  };
  // (3 ms, 0.2) is slower and worse than (2 ms, 0.1); (2 ms, 0.3) is as fast and worse.
  const std::vector<ReportSetting> front =
      ParetoFront({at(1, 0.5), at(3, 0.2), at(2, 0.1), at(0.5, 0.9), at(2, 0.3)});
  ASSERT_EQ(front.size(), 3u);
  EXPECT_EQ(front[0].composite_ms, 0.5);
  EXPECT_EQ(front[1].composite_ms, 1);
  EXPECT_EQ(front[2].composite_ms, 2);
  EXPECT_EQ(front[2].mean_opacity_error, 0.1);
}

const ReportFigure& Figure(const std::vector<ReportFigure>& figures, const std::string& id) {
  for (const ReportFigure& f : figures)
    if (f.id == id) return f;
  ADD_FAILURE() << "no figure " << id;
  return figures.front();
}

TEST(MakeReportFigures, CaptionsSayWhichDeltasGiveTheSameListsAndWhy) {
  const std::vector<ReportFigure> figures =
      MakeReportFigures({Sweep(PlateauAfterHalf, ErrorOfLists), {}});
  const std::string& pareto = Figure(figures, "pareto").caption;
  EXPECT_THAT(pareto, HasSubstr("With the linear criterion every δ from 0.5 to 1 gives the same "
                                "lists (200 segments)"));
  EXPECT_THAT(pareto, HasSubstr("Those 2 settings composite the same image"));
  EXPECT_THAT(pareto, HasSubstr("The 3 δ give only 2 distinct lists with the linear criterion "
                                "and 3 distinct lists with the optical criterion."));
  EXPECT_THAT(pareto, Not(HasSubstr("optical criterion every δ")));
  EXPECT_THAT(Figure(figures, "list_size").caption,
              HasSubstr("linear: 10 → 2 (5× fewer)"));  // 1000 and 200 segments over 100 pixels
  // Paper mode's error (coarse × (1.5 − t)) grows with δ and as t falls.
  EXPECT_THAT(Figure(figures, "error_surface_paper_linear").caption,
              HasSubstr("so the error grows as segments lengthen"));
  for (const ReportFigure& f : figures) EXPECT_GT(f.image.width, 0) << f.id;
}

TEST(MakeReportFigures, NoPlateauNoClaimAndNoSurfaceFromOneT) {
  const std::vector<ReportFigure> figures = MakeReportFigures(
      {Sweep([](SegmentCriterion, double d) { return std::size_t(1000 - 500 * d); },
             [](SegmentCriterion, double, CompositeMode, double) { return 0.01; }, {1.0}),
       {}});
  EXPECT_THAT(Figure(figures, "pareto").caption, Not(HasSubstr("gives the same lists")));
  const ReportFigure& surface = Figure(figures, "error_surface");
  EXPECT_EQ(surface.image.width, 0);
  EXPECT_THAT(surface.caption, HasSubstr("Not drawn: the sweep has 3 δ and 1 t"));
}

TEST(MakeReportFigures, ErrorMapCountsThePixelsThatDiffer) {
  // A 4x4 reference, opaque; the composite is 0.1 less opaque in 4 of its 16 pixels.
  ReportSample sample;
  sample.delta = 1;
  sample.mode = CompositeMode::kExact;
  sample.transparency = 0.5;
  sample.reference = Image(4, 4);
  for (int p = 0; p < 16; ++p) sample.reference.rgba[std::size_t(p) * 4 + 3] = 1;
  sample.composite = sample.reference;
  for (int x = 0; x < 4; ++x) sample.composite.pixel(x, 2)[3] = 0.9f;
  const std::vector<ReportFigure> figures =
      MakeReportFigures({Sweep(PlateauAfterHalf, ErrorOfLists), {sample}});
  const ReportFigure& map = Figure(figures, "error_map_exact");
  EXPECT_THAT(map.caption, HasSubstr("from 0 to 0.1"));
  EXPECT_THAT(map.caption, HasSubstr("Mean 0.025, max 0.1; 4 pixels (25.0% of those the "
                                     "reference covers) differ by more than 1/255"));
  EXPECT_EQ(Figure(figures, "composite_exact").image.rgba, sample.composite.rgba);
  EXPECT_EQ(Figure(figures, "reference_exact").image.rgba, sample.reference.rgba);
}

}  // namespace
}  // namespace superz
