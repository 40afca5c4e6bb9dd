#include "app/plot.h"

#include <gmock/gmock.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "superz/base/check.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

using ::testing::HasSubstr;

// Pixels whose RGB is within tolerance of the sRGB colour as RenderPlot stores it (linear).
int CountColor(const Image& image, const Eigen::Vector3f& srgb, int x0 = 0, int y0 = 0, int x1 = -1,
               int y1 = -1) {
  if (x1 < 0) x1 = image.width;
  if (y1 < 0) y1 = image.height;
  auto lin = [](float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
  };
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const float* p = image.pixel(x, y);
      n += std::abs(p[0] - lin(srgb.x())) < 1e-4f && std::abs(p[1] - lin(srgb.y())) < 1e-4f &&
           std::abs(p[2] - lin(srgb.z())) < 1e-4f;
    }
  return n;
}

TEST(NiceTicks, RoundStepsCoverTheRange) {
  const std::vector<double> t = NiceTicks(0.0, 1.0, 5);
  ASSERT_EQ(t.size(), 6u);
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(t[i], 0.2 * double(i), 1e-12);
  const std::vector<double> u = NiceTicks(0.013, 0.087, 6);
  EXPECT_LE(u.front(), 0.013);
  EXPECT_GE(u.back(), 0.087 - 1e-12);
  EXPECT_NEAR(u[1] - u[0], 0.02, 1e-12);  // 0.074 / 6 rounded up to 2 x 10^k
}

TEST(TickLabel, DecimalsFollowTheStep) {
  EXPECT_EQ(TickLabel(0.25, 0.05), "0.25");
  EXPECT_EQ(TickLabel(120, 20), "120");
  EXPECT_EQ(TickLabel(0, 0.1), "0");
  EXPECT_EQ(TickLabel(2e-5, 1e-5), "2e-05");
}

TEST(DrawText, GlyphsDifferAndLowerCaseMatchesUpper) {
  Image a(40, 10), b(40, 10), c(40, 10);
  const Eigen::Vector3f white(1, 1, 1);
  EXPECT_EQ(DrawText(a, 0, 0, "10", white), TextWidth("10"));
  DrawText(b, 0, 0, "01", white);
  DrawText(c, 0, 0, "ab", white);
  EXPECT_NE(a.rgba, b.rgba);
  Image d(40, 10);
  DrawText(d, 0, 0, "AB", white);
  EXPECT_EQ(c.rgba, d.rgba);
  EXPECT_GT(CountColor(a, white), 10);
  EXPECT_EQ(TextWidth("10"), 11);
  EXPECT_EQ(TextWidth("10", 2), 22);
}

TEST(DrawText, ClipsAtTheImageEdge) {
  Image a(8, 8);
  DrawText(a, 6, 6, "8888", Eigen::Vector3f(1, 1, 1));  // runs far outside
  EXPECT_GT(CountColor(a, Eigen::Vector3f(1, 1, 1)), 0);
}

TEST(RenderPlot, SeriesAppearWhereTheirValuesAre) {
  PlotSpec spec;
  spec.title = "test";
  // A low flat red series and a high flat blue one: red pixels must lie below blue ones.
  const Eigen::Vector3f red(0.9f, 0.1f, 0.1f), blue(0.1f, 0.1f, 0.9f);
  spec.series.push_back({"low", {0, 1, 2}, {0, 0, 0}, red});
  spec.series.push_back({"high", {0, 1, 2}, {10, 10, 10}, blue});
  const Image image = RenderPlot(spec);
  ASSERT_EQ(image.width, 640);
  ASSERT_EQ(image.height, 440);
  int red_row = -1, blue_row = -1;
  for (int y = 0; y < image.height; ++y) {
    if (red_row < 0 && CountColor(image, red, 0, y, 500, y + 1) > 100) red_row = y;
    if (blue_row < 0 && CountColor(image, blue, 0, y, 500, y + 1) > 100) blue_row = y;
  }
  ASSERT_GE(red_row, 0) << "the red series' line is drawn";
  ASSERT_GE(blue_row, 0) << "the blue series' line is drawn";
  EXPECT_GT(red_row, blue_row + 200) << "higher values are drawn higher up";
  // Legends: a colour swatch of each series right of the plot area.
  EXPECT_GT(CountColor(image, red, 540, 0, 640, 100), 10);
  EXPECT_GT(CountColor(image, blue, 540, 0, 640, 100), 10);
  EXPECT_EQ(image.pixel(0, image.height - 1)[3], 1.0f) << "opaque background";
}

TEST(RenderPlot, SkipsNonFinitePointsAndEmptySeries) {
  PlotSpec spec;
  spec.series.push_back({"nan", {0, 1, 2}, {1, NAN, INFINITY}, {1, 0, 0}});
  spec.series.push_back({"empty", {}, {}, {0, 1, 0}});
  const Image image = RenderPlot(spec);
  EXPECT_EQ(image.width, 640);
}

TEST(RenderPlot, RejectsMismatchedSeriesAndTinySizes) {
  PlotSpec spec;
  spec.title = "t";
  spec.series.push_back({"bad", {0, 1}, {0}, {1, 0, 0}});
  EXPECT_THAT([&] { RenderPlot(spec); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("series 'bad' has 2 x values and 1")));
  PlotSpec tiny;
  tiny.width = 50;
  EXPECT_THAT([&] { RenderPlot(tiny); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("size 50x440")));
}

TEST(RenderPlot, LogAxisSpacesDecadesEquallyAndSkipsNonPositive) {
  const Eigen::Vector3f red(0.9f, 0.1f, 0.1f);
  PlotSpec spec;
  spec.log_y = true;
  // y = 1, 10, 100 at x = 0, 1, 2: on a log axis a straight line, so the middle point's marker
  // lies halfway between the others' rows; y = 0 is skipped.
  spec.series.push_back({"log", {0, 1, 2, 3}, {1, 10, 100, 0}, red});
  // Mean row of the red pixels in each column left of the legend.
  auto mean_rows = [&](const Image& image) {
    std::vector<double> mean(std::size_t(image.width), -1);
    for (int x = 0; x < 580; ++x) {
      int sum = 0, n = 0;
      for (int y = 0; y < image.height; ++y)
        if (CountColor(image, red, x, y, x + 1, y + 1)) sum += y, ++n;
      if (n) mean[std::size_t(x)] = double(sum) / n;
    }
    return mean;
  };
  // True when the red curve is straight: its mean row halfway across is the mean of the rows
  // near its ends.
  auto straight = [&](const Image& image) {
    const std::vector<double> m = mean_rows(image);
    int lo = 0, hi = int(m.size()) - 1;
    while (lo < hi && m[std::size_t(lo)] < 0) ++lo;
    while (hi > lo && m[std::size_t(hi)] < 0) --hi;
    EXPECT_GT(hi - lo, 400);
    const double a = m[std::size_t(lo + 10)], b = m[std::size_t(hi - 10)];
    const double c = m[std::size_t((lo + hi) / 2)];
    EXPECT_GT(std::abs(a - b), 200);
    return std::abs(c - (a + b) / 2) < 4;
  };
  EXPECT_TRUE(straight(RenderPlot(spec))) << "log10 of 1, 10, 100 is linear in x";
  spec.log_y = false;
  spec.series[0].x.resize(3);  // y = 0 would be drawn on a linear axis
  spec.series[0].y.resize(3);
  EXPECT_FALSE(straight(RenderPlot(spec))) << "on a linear axis the curve bends";
}

TEST(WritePlot, WritesAReadablePng) {
  const testing::TempDir dir;
  const auto file = dir / "plot.png";
  PlotSpec spec;
  spec.width = 300;
  spec.height = 200;
  spec.series.push_back({"s", {0, 1}, {0, 1}, PlotColor(0)});
  WritePlot(file, spec);
  const Image back = ReadImage(file);
  EXPECT_EQ(back.width, 300);
  EXPECT_EQ(back.height, 200);
}

TEST(PlotColor, NeighboursDiffer) {
  for (int i = 0; i < 11; ++i) EXPECT_NE(PlotColor(i), PlotColor(i + 1));
  EXPECT_EQ(PlotColor(0), PlotColor(12));
}

}  // namespace
}  // namespace superz
