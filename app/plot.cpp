#include "app/plot.h"

#include <plplot.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "app/plplot_stream.h"
#include "superz/base/check.h"

namespace superz {
namespace {

// Colour (Okabe-Ito, distinct for colour-blind readers), marker and PLplot line style of each
// series: every pair differs in all three, and filled markers alternate with hollow ones so that
// points drawn over each other stay visible.
struct SeriesStyle {
  std::array<int, 3> rgb;
  const char* marker;  // a UTF-8 glyph of the sans font
  int line_style;      // pllsty: 1 solid, 2-8 dashes
};
constexpr SeriesStyle kStyles[] = {{{0, 114, 178}, "●", 1}, {{213, 94, 0}, "□", 2},
                                   {{0, 158, 115}, "▲", 3}, {{204, 121, 167}, "◇", 4},
                                   {{230, 159, 0}, "■", 5}, {{86, 180, 233}, "○", 6},
                                   {{0, 0, 0}, "◆", 7},     {{120, 94, 240}, "△", 8}};
constexpr int kStyleCount = int(std::size(kStyles));
constexpr std::array<int, 3> kHighlight = {190, 190, 190};

// The heat colour map (viridis, sampled): dark blue for 0 through green to yellow for the top.
constexpr double kHeatStops[][4] = {{0.00, 68, 1, 84},
                                    {0.25, 59, 82, 139},
                                    {0.50, 33, 145, 140},
                                    {0.75, 94, 201, 98},
                                    {1.00, 253, 231, 37}};

const SeriesStyle& StyleOf(int k) {
  return kStyles[((k % kStyleCount) + kStyleCount) % kStyleCount];
}

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

void CheckSize(const std::string& what, const std::string& title, int width, int height) {
  if (width < 200 || height < 150)
    throw InputError(what + " '" + title + "': size " + std::to_string(width) + "x" +
                     std::to_string(height) + ", expected at least 200x150 pixels");
}

struct Range {
  double lo = 0, hi = 1;
};

// Widens an empty or flat range so that PLplot has an axis to draw, and pads it so that markers at
// the ends are not cut by the frame.
Range Padded(double lo, double hi, double pad_fraction) {
  if (!(lo <= hi)) return {0, 1};
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
    const double pad = hi == 0 ? 1.0 : 0.1 * std::abs(hi);
    return {lo - pad, hi + pad};
  }
  const double pad = (hi - lo) * pad_fraction;
  return {lo - pad, hi + pad};
}

// Where a point goes in PLplot's world coordinates (log10 on a log axis); false for a point that
// cannot be drawn: not finite, or not positive on a log axis.
bool Place(const PlotSpec& spec, double x, double y, PLFLT& wx, PLFLT& wy) {
  if (!std::isfinite(x) || !std::isfinite(y)) return false;
  if ((spec.log_x && x <= 0) || (spec.log_y && y <= 0)) return false;
  wx = spec.log_x ? std::log10(x) : x;
  wy = spec.log_y ? std::log10(y) : y;
  return true;
}

// Sets colour map 1 to the heat colour map.
void UseHeatColorMap() {
  constexpr int n = int(std::size(kHeatStops));
  std::array<PLFLT, n> at{}, r{}, g{}, b{};
  for (int i = 0; i < n; ++i) {
    at[i] = kHeatStops[i][0];
    r[i] = kHeatStops[i][1] / 255;
    g[i] = kHeatStops[i][2] / 255;
    b[i] = kHeatStops[i][3] / 255;
  }
  plscmap1n(256);
  plscmap1l(1, n, at.data(), r.data(), g.data(), b.data(), nullptr);
}

// A series' points split at points that cannot be drawn, each run joined by a line; a point
// alone between two such is drawn as a circle, so that it does not vanish.
void DrawSeries(const PlotSpec& spec, const PlotSeries& s) {
  std::vector<PLFLT> xs, ys;
  auto flush = [&] {
    if (xs.size() > 1) plline(PLINT(xs.size()), xs.data(), ys.data());
    if (xs.size() == 1) {
      plssym(0.0, 2.0);
      plpoin(1, xs.data(), ys.data(), 4);
      plssym(0.0, 1.0);
    }
    xs.clear();
    ys.clear();
  };
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    PLFLT wx = 0, wy = 0;
    if (!Place(spec, s.x[i], s.y[i], wx, wy)) {
      flush();
      continue;
    }
    xs.push_back(wx);
    ys.push_back(wy);
  }
  flush();
}

void DrawMarkers(const PlotSpec& spec, const PlotSeries& s, const char* marker) {
  std::vector<PLFLT> xs, ys;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    PLFLT wx = 0, wy = 0;
    if (Place(spec, s.x[i], s.y[i], wx, wy)) {
      xs.push_back(wx);
      ys.push_back(wy);
    }
  }
  if (!xs.empty()) plstring(PLINT(xs.size()), xs.data(), ys.data(), marker);
}

void DrawLegend(const std::vector<PlotSeries>& series) {
  const int n = int(series.size());
  std::vector<PLINT> opts(n), text_colors(n, kPlotInk), line_colors(n), line_styles(n),
      symbol_colors(n), symbol_numbers(n, 1), unused_int(n, 0);
  std::vector<PLFLT> line_widths(n), symbol_scales(n, 1.0), unused_flt(n, 0.0);
  std::vector<const char*> text(n), symbols(n);
  int style = 0;
  for (int i = 0; i < n; ++i) {
    const PlotSeries& s = series[std::size_t(i)];
    text[i] = s.label.c_str();
    if (s.highlight) {
      opts[i] = PL_LEGEND_LINE;
      line_colors[i] = kPlotFirstSeriesColor + kStyleCount;
      line_styles[i] = 1;
      line_widths[i] = 6;
      symbols[i] = "";
      continue;
    }
    opts[i] = PL_LEGEND_LINE | PL_LEGEND_SYMBOL;
    line_colors[i] = symbol_colors[i] = kPlotFirstSeriesColor + style % kStyleCount;
    line_styles[i] = StyleOf(style).line_style;
    line_widths[i] = 1.5;
    symbols[i] = StyleOf(style).marker;
    ++style;
  }
  PLFLT width = 0, height = 0;
  pllegend(&width, &height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
           PL_POSITION_OUTSIDE | PL_POSITION_RIGHT | PL_POSITION_VIEWPORT, 0.02, 0.0, 0.08,
           kPlotBackground, kPlotInk, 1, 0, 0, n, opts.data(), 1.0, 0.9, 2.0, 0.0,
           text_colors.data(), text.data(), unused_int.data(), unused_int.data(), unused_flt.data(),
           unused_flt.data(), line_colors.data(), line_styles.data(), line_widths.data(),
           symbol_colors.data(), symbol_scales.data(), symbol_numbers.data(), symbols.data());
}

// The azimuth, degrees, that puts the surface's highest corner at the back, where it hides nothing
// behind it: PLplot at azimuth 35 looks from the (x min, y min) corner toward (x max, y max), and
// each 90 degrees more turns the view one corner on.
double AzimuthHidingNothing(const PlotSurfaceSpec& spec) {
  const std::size_t nx = spec.x.size(), ny = spec.y.size();
  const std::array<std::pair<double, double>, 4> corners = {{{spec.z[nx * ny - 1], 35},
                                                             {spec.z[(nx - 1) * ny], 125},
                                                             {spec.z[0], 215},
                                                             {spec.z[ny - 1], 305}}};
  return std::max_element(corners.begin(), corners.end())->second;
}

}  // namespace

Eigen::Vector3f PlotSeriesColor(int k) {
  const std::array<int, 3>& c = StyleOf(k).rgb;
  return {float(c[0]) / 255, float(c[1]) / 255, float(c[2]) / 255};
}

int PlotStyles() { return kStyleCount; }

Eigen::Vector3f HeatMapColor(double f) {
  f = std::clamp(std::isfinite(f) ? f : 0.0, 0.0, 1.0);
  std::size_t i = 1;
  while (i + 1 < std::size(kHeatStops) && kHeatStops[i][0] < f) ++i;
  const double* a = kHeatStops[i - 1];
  const double* b = kHeatStops[i];
  const double w = (f - a[0]) / (b[0] - a[0]);
  Eigen::Vector3f c;
  for (int k = 0; k < 3; ++k) c[k] = float(((1 - w) * a[k + 1] + w * b[k + 1]) / 255);
  return c;
}

Image RenderPlot(const PlotSpec& spec) {
  CheckSize("plot", spec.title, spec.width, spec.height);
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (const PlotSeries& s : spec.series) {
    if (s.x.size() != s.y.size())
      throw InputError("plot '" + spec.title + "': series '" + s.label + "' has " +
                       std::to_string(s.x.size()) + " x values and " + std::to_string(s.y.size()) +
                       " y values, expected the same number");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      PLFLT x = 0, y = 0;
      if (!Place(spec, s.x[i], s.y[i], x, y)) continue;
      x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
      y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
    }
  }
  const Range rx = Padded(x_lo, x_hi, 0.04), ry = Padded(y_lo, y_hi, 0.06);

  PlplotStream stream(spec.width, spec.height);
  for (int k = 0; k < kStyleCount; ++k) {
    const std::array<int, 3>& c = kStyles[k].rgb;
    plscol0(kPlotFirstSeriesColor + k, c[0], c[1], c[2]);
  }
  plscol0(kPlotFirstSeriesColor + kStyleCount, kHighlight[0], kHighlight[1], kHighlight[2]);
  pladv(0);
  plschr(0, 0.85);
  plvpor(80.0 / spec.width, 1.0 - 260.0 / spec.width, 0.13, 0.90);  // legend room on the right
  plsyax(6, 0);  // decimal tick labels down to 1e-5 instead of a "(x10^k)" factor
  plsxax(6, 0);
  plwind(rx.lo, rx.hi, ry.lo, ry.hi);
  plcol0(kPlotGrid);
  plwidth(0.5);
  plbox(spec.log_x ? "gl" : "g", 0, 0, spec.log_y ? "gl" : "g", 0, 0);
  plcol0(kPlotInk);
  plwidth(1);
  plbox(spec.log_x ? "bcnstl" : "bcnst", 0, 0, spec.log_y ? "bcnstvl" : "bcnstv", 0, 0);
  pllab(spec.x_label.c_str(), spec.y_label.c_str(), spec.title.c_str());

  for (const PlotSeries& s : spec.series)
    if (s.highlight) {
      plcol0(kPlotFirstSeriesColor + kStyleCount);
      pllsty(1);
      plwidth(6);
      DrawSeries(spec, s);
    }
  int style = 0;
  for (const PlotSeries& s : spec.series) {
    if (s.highlight) continue;
    plcol0(kPlotFirstSeriesColor + style % kStyleCount);
    pllsty(StyleOf(style).line_style);
    plwidth(1.5);
    DrawSeries(spec, s);
    DrawMarkers(spec, s, StyleOf(style).marker);
    ++style;
  }
  pllsty(1);
  plwidth(1);
  if (!spec.series.empty()) DrawLegend(spec.series);
  return stream.Finish();
}

Image RenderSurface(const PlotSurfaceSpec& spec) {
  CheckSize("surface", spec.title, spec.width, spec.height);
  const std::size_t nx = spec.x.size(), ny = spec.y.size();
  if (nx < 2 || ny < 2)
    throw InputError("surface '" + spec.title + "': a grid of " + std::to_string(nx) + " x " +
                     std::to_string(ny) + " lines, expected at least 2 on each axis");
  if (spec.z.size() != nx * ny)
    throw InputError("surface '" + spec.title + "': " + std::to_string(spec.z.size()) +
                     " z values, expected " + std::to_string(nx * ny) + " (x by y)");
  for (double z : spec.z)
    if (!std::isfinite(z))
      throw InputError("surface '" + spec.title + "': a z value is " + Number(z) +
                       ", expected a finite number");
  const auto [z_min, z_max] = std::minmax_element(spec.z.begin(), spec.z.end());
  const Range rz = Padded(*z_min, *z_max, 0.0);
  std::vector<const PLFLT*> rows(nx);
  for (std::size_t i = 0; i < nx; ++i) rows[i] = &spec.z[i * ny];

  PlplotStream stream(spec.width, spec.height);
  UseHeatColorMap();
  pladv(0);
  plschr(0, 0.8);
  plvpor(0.0, 1.0, 0.0, 0.92);
  plwind(-1.05, 1.05, -0.7, 1.25);
  plschr(0, 1.0);
  plmtex("t", 1.0, 0.5, 0.5, spec.title.c_str());
  plschr(0, 0.8);
  plszax(6, 0);
  plw3d(1.0, 1.0, 0.9, spec.x.front(), spec.x.back(), spec.y.front(), spec.y.back(), rz.lo, rz.hi,
        28, AzimuthHidingNothing(spec));
  plbox3("bnstu", spec.x_label.c_str(), 0, 0, "bnstu", spec.y_label.c_str(), 0, 0, "bdnstu",
         spec.z_label.c_str(), 0, 0);
  plsurf3d(spec.x.data(), spec.y.data(), rows.data(), PLINT(nx), PLINT(ny), MAG_COLOR | FACETED,
           nullptr, 0);
  return stream.Finish();
}

Image RenderHeatMap(const HeatMapSpec& spec) {
  CheckSize("heat map", spec.title, spec.width, spec.height);
  if (spec.columns < 1 || spec.rows < 1)
    throw InputError("heat map '" + spec.title + "': a picture of " + std::to_string(spec.columns) +
                     "x" + std::to_string(spec.rows) + " pixels, expected at least 1x1");
  if (spec.values.size() != std::size_t(spec.columns) * std::size_t(spec.rows))
    throw InputError("heat map '" + spec.title + "': " + std::to_string(spec.values.size()) +
                     " values, expected " + std::to_string(spec.columns) + "x" +
                     std::to_string(spec.rows));
  if (!(spec.max > 0))
    throw InputError("heat map '" + spec.title + "': colour bar top " + Number(spec.max) +
                     ", expected > 0");
  // PLplot indexes [x][y] with y up; values above the bar's top take its colour (plimagefr drops
  // values outside its range).
  std::vector<PLFLT> grid(spec.values.size());
  std::vector<const PLFLT*> columns(std::size_t(spec.columns));
  for (int x = 0; x < spec.columns; ++x) {
    for (int y = 0; y < spec.rows; ++y) {
      const double v = spec.values[std::size_t(spec.rows - 1 - y) * spec.columns + x];
      grid[std::size_t(x) * spec.rows + y] = std::clamp(std::isfinite(v) ? v : 0.0, 0.0, spec.max);
    }
    columns[std::size_t(x)] = &grid[std::size_t(x) * spec.rows];
  }

  PlplotStream stream(spec.width, spec.height);
  UseHeatColorMap();
  pladv(0);
  plschr(0, 1.2);  // shown small beside the pictures
  plvpas(0.04, 0.74, 0.04, 0.90, double(spec.rows) / spec.columns);
  plwind(0, spec.columns, 0, spec.rows);
  plimagefr(columns.data(), spec.columns, spec.rows, 0, spec.columns, 0, spec.rows, 0, spec.max, 0,
            spec.max, nullptr, nullptr);
  plcol0(kPlotInk);
  plbox("bc", 0, 0, "bc", 0, 0);
  plmtex("t", 1.2, 0.5, 0.5, spec.title.c_str());

  const char* labels[] = {spec.bar_label.c_str()};
  const PLINT label_opts[] = {PL_COLORBAR_LABEL_RIGHT};
  const char* axis_opts[] = {"bcvtm"};
  const PLFLT ticks[] = {0};
  const PLINT sub_ticks[] = {0};
  const PLINT n_values[] = {2};
  const PLFLT range[] = {0, spec.max};
  const PLFLT* values[] = {range};
  PLFLT width = 0, height = 0;
  plcolorbar(&width, &height, PL_COLORBAR_GRADIENT,
             PL_POSITION_OUTSIDE | PL_POSITION_RIGHT | PL_POSITION_VIEWPORT, 0.04, 0.0, 0.05, 1.0,
             kPlotBackground, kPlotInk, 1, 0, 0, 0, 0, 1, label_opts, labels, 1, axis_opts, ticks,
             sub_ticks, n_values, values);
  return stream.Finish();
}

}  // namespace superz
