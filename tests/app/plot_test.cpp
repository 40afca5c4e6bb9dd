#include "app/plot.h"

#include <gmock/gmock.h>

#include <gtest/gtest.h>

#include <cmath>

#include "superz/base/check.h"
#include "superz/render/srgb.h"

namespace superz {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

Eigen::Vector3f SrgbAt(const Image& image, int x, int y) {
  const float* p = image.pixel(x, y);
  return {float(LinearToSrgb(p[0])), float(LinearToSrgb(p[1])), float(LinearToSrgb(p[2]))};
}

// Pixels in columns [x0, x1) within `tolerance` (per sRGB channel) of the colour.
int CountNear(const Image& image, const Eigen::Vector3f& srgb, float tolerance, int x0 = 0,
              int x1 = -1) {
  if (x1 < 0) x1 = image.width;
  int n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = x0; x < x1; ++x)
      n += (SrgbAt(image, x, y) - srgb).cwiseAbs().maxCoeff() <= tolerance;
  return n;
}

PlotSpec TwoSeries(std::vector<double> y0, std::vector<double> y1) {
  PlotSpec spec;
  spec.title = "Two series";
  spec.x_label = "x";
  spec.y_label = "y";
  spec.series.push_back({"first", {0, 1, 2, 3}, std::move(y0)});
  spec.series.push_back({"second", {0, 1, 2, 3}, std::move(y1)});
  return spec;
}

TEST(RenderPlot, HasTheSizeAskedForOnWhite) {
  PlotSpec spec = TwoSeries({0, 1, 2, 3}, {3, 2, 1, 0});
  spec.width = 500;
  spec.height = 300;
  const Image image = RenderPlot(spec);
  ASSERT_EQ(image.width, 500);
  ASSERT_EQ(image.height, 300);
  EXPECT_EQ(SrgbAt(image, 0, 0), Eigen::Vector3f(1, 1, 1));
  EXPECT_EQ(SrgbAt(image, 499, 299), Eigen::Vector3f(1, 1, 1));
}

TEST(RenderPlot, EverySeriesShowsInItsOwnColour) {
  const Image image = RenderPlot(TwoSeries({0, 1, 2, 3}, {3, 2, 1, 0}));
  EXPECT_GT(CountNear(image, PlotSeriesColor(0), 0.02f), 50);
  EXPECT_GT(CountNear(image, PlotSeriesColor(1), 0.02f), 50);
}

TEST(RenderPlot, ASeriesDrawnOverAnIdenticalOneStillShows) {
  // The second series covers the first point for point; its hollow markers and dashed line
  // leave the first one's filled markers and line visible, inside the axes (left of the legend).
  const PlotSpec spec = TwoSeries({1, 3, 2, 4}, {1, 3, 2, 4});
  const Image image = RenderPlot(spec);
  const int axes_right = spec.width * 7 / 10;
  EXPECT_GT(CountNear(image, PlotSeriesColor(0), 0.02f, 0, axes_right), 50);
  EXPECT_GT(CountNear(image, PlotSeriesColor(1), 0.02f, 0, axes_right), 50);
}

TEST(RenderPlot, LabelsAreAntialiasedText) {
  // A font renderer leaves grey edge pixels around black glyphs; the x label sits in the bottom
  // band, below the axes.
  PlotSpec spec = TwoSeries({0, 1, 2, 3}, {3, 2, 1, 0});
  spec.x_label = "composite time, ms";
  const Image image = RenderPlot(spec);
  int grey = 0;
  for (int y = image.height * 92 / 100; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const Eigen::Vector3f c = SrgbAt(image, x, y);
      grey += c.x() > 0.15f && c.x() < 0.85f && std::abs(c.x() - c.y()) < 0.02f;
    }
  EXPECT_GT(grey, 20);
}

// The second series keeps two points, each alone between points a log axis cannot show: drawn as
// circles, not lost.
TEST(RenderPlot, LogAxesSkipPointsTheyCannotShow) {
  PlotSpec spec = TwoSeries({0, 10, 100, NAN}, {1, 0.1, -1, 0.001});
  spec.log_x = spec.log_y = true;  // x = 0 cannot be shown either
  const Image image = RenderPlot(spec);
  EXPECT_GT(CountNear(image, PlotSeriesColor(0), 0.02f), 20);
  // Against the same plot without those two points (the legend's swatch is in both).
  PlotSpec without = spec;
  without.series[1].y = {1, -1, -1, -1};
  const int alone = CountNear(image, PlotSeriesColor(1), 0.1f),
            none = CountNear(RenderPlot(without), PlotSeriesColor(1), 0.1f);
  EXPECT_GT(alone, none + 20) << alone << " against " << none;
}

TEST(RenderPlot, RejectsSeriesOfUnequalLengthAndTinySizes) {
  PlotSpec spec = TwoSeries({0, 1, 2, 3}, {0, 1});
  EXPECT_THAT([&] { RenderPlot(spec); },
              ThrowsMessage<InputError>(
                  HasSubstr("plot 'Two series': series 'second' has 4 x values and 2 y values")));
  spec = TwoSeries({0, 1, 2, 3}, {0, 1, 2, 3});
  spec.width = 100;
  EXPECT_THAT([&] { RenderPlot(spec); },
              ThrowsMessage<InputError>(HasSubstr("size 100x460, expected at least 200x150")));
}

TEST(PlotSeriesColor, EveryStyleHasItsOwnColourThenTheyRepeat) {
  for (int i = 0; i < PlotStyles(); ++i)
    for (int j = i + 1; j < PlotStyles(); ++j) EXPECT_NE(PlotSeriesColor(i), PlotSeriesColor(j));
  EXPECT_EQ(PlotSeriesColor(0), PlotSeriesColor(PlotStyles()));
}

TEST(HeatMapColor, RunsFromDarkToBrightWithoutTurningBack) {
  EXPECT_TRUE(HeatMapColor(0).isApprox(Eigen::Vector3f(68, 1, 84) / 255));
  EXPECT_TRUE(HeatMapColor(1).isApprox(Eigen::Vector3f(253, 231, 37) / 255));
  EXPECT_EQ(HeatMapColor(-1), HeatMapColor(0));
  EXPECT_EQ(HeatMapColor(2), HeatMapColor(1));
  // Luma rises along the map, so that a larger value always reads brighter.
  auto luma = [](const Eigen::Vector3f& c) {
    return 0.2126f * c.x() + 0.7152f * c.y() + 0.0722f * c.z();
  };
  for (int i = 0; i < 20; ++i)
    EXPECT_LT(luma(HeatMapColor(i / 20.0)), luma(HeatMapColor((i + 1) / 20.0))) << i;
}

// A picture with the left `bright_columns` of 40 columns at `bright` and the rest at 0.
HeatMapSpec Field(int bright_columns, float bright) {
  HeatMapSpec spec;
  spec.title = "field";
  spec.bar_label = "value";
  spec.columns = 40;
  spec.rows = 40;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) spec.values.push_back(x < bright_columns ? bright : 0.0f);
  spec.max = 1;
  return spec;
}

TEST(RenderHeatMap, AreasShowTheirValuesColour) {
  // A quarter of the picture at the top of the bar: about a third as many pixels of the top
  // colour as of the bottom one (the colour bar's own ends are a few pixels each).
  const Image image = RenderHeatMap(Field(10, 1.0f));
  const int top = CountNear(image, HeatMapColor(1), 0.03f);
  const int bottom = CountNear(image, HeatMapColor(0), 0.03f);
  ASSERT_GT(bottom, 1000);
  EXPECT_NEAR(double(top) / bottom, 1.0 / 3, 0.08);
  // Values above the bar's top show its colour.
  const Image over = RenderHeatMap(Field(10, 5.0f));
  EXPECT_NEAR(double(CountNear(over, HeatMapColor(1), 0.03f)) / bottom, 1.0 / 3, 0.08);
}

TEST(RenderHeatMap, RejectsValuesOfTheWrongCountAndABarWithoutRange) {
  HeatMapSpec spec = Field(10, 1.0f);
  spec.values.pop_back();
  EXPECT_THAT(
      [&] { RenderHeatMap(spec); },
      ThrowsMessage<InputError>(HasSubstr("heat map 'field': 1599 values, expected 40x40")));
  spec = Field(10, 1.0f);
  spec.max = 0;
  EXPECT_THAT([&] { RenderHeatMap(spec); },
              ThrowsMessage<InputError>(HasSubstr("colour bar top 0, expected > 0")));
}

PlotSurfaceSpec Ramp() {
  PlotSurfaceSpec spec;
  spec.title = "ramp";
  spec.x = {0, 0.5, 1};
  spec.y = {0, 1};
  for (double x : spec.x)
    for (double y : spec.y) spec.z.push_back(x + y);
  return spec;
}

TEST(RenderSurface, ShadesTheSurfaceThroughTheHeatMap) {
  const Image image = RenderSurface(Ramp());
  int shaded = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const Eigen::Vector3f c = SrgbAt(image, x, y);
      for (int k = 0; k <= 32; ++k)
        if ((c - HeatMapColor(k / 32.0)).cwiseAbs().maxCoeff() < 0.03f) {
          ++shaded;
          break;
        }
    }
  EXPECT_GT(shaded, 2000);
}

TEST(RenderSurface, RejectsAGridItCannotDraw) {
  PlotSurfaceSpec spec = Ramp();
  spec.y = {0};
  EXPECT_THAT([&] { RenderSurface(spec); },
              ThrowsMessage<InputError>(HasSubstr("a grid of 3 x 1 lines, expected at least 2")));
  spec = Ramp();
  spec.z.pop_back();
  EXPECT_THAT([&] { RenderSurface(spec); },
              ThrowsMessage<InputError>(HasSubstr("5 z values, expected 6 (x by y)")));
  spec = Ramp();
  spec.z[2] = NAN;
  EXPECT_THAT([&] { RenderSurface(spec); },
              ThrowsMessage<InputError>(HasSubstr("a z value is nan, expected a finite number")));
}

}  // namespace
}  // namespace superz
