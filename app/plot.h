#pragma once
// The report's plots, drawn by PLplot through its cairo memory driver (antialiased text in the
// system's sans font, UTF-8, PLplot escapes such as "A#dref#u" for a subscript) into an Image
// (opaque, linear RGB) that WriteImage writes as PNG. Series are told apart by colour, marker and
// line style together, so that one drawn over another still shows.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "superz/render/image.h"

namespace superz {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;  // same length; points drawn in the given order, joined by lines
  /** Drawn first, as a wide pale line without markers (a Pareto front, a guide): not a style of
   * its own among the series. */
  bool highlight = false;
};

struct PlotSpec {
  std::string title, x_label, y_label;
  int width = 760, height = 460;      // pixels
  bool log_x = false, log_y = false;  // logarithmic axes; points <= 0 on one are skipped
  std::vector<PlotSeries> series;
};

/** Draws the plot: axes covering every finite point (non-finite points are skipped), a grid and
 * a legend to the right of the axes. Throws InputError for a series whose x and y differ in length
 * or a size below 200 x 150 pixels. */
Image RenderPlot(const PlotSpec& spec);

/** A surface z(x, y) over a grid, shaded by height, seen from above at an angle. */
struct PlotSurfaceSpec {
  std::string title, x_label, y_label, z_label;
  std::vector<double> x, y;  // grid lines, increasing
  std::vector<double> z;     // (x.size() × y.size()): z[i * y.size() + j] at (x[i], y[j])
  int width = 560, height = 460;
};

/** Throws InputError for fewer than 2 grid lines on an axis, a z of the wrong size, a non-finite
 * z or a size below 200 x 150 pixels. */
Image RenderSurface(const PlotSurfaceSpec& spec);

/** A scalar per pixel of a picture through the heat colour map, with a colour bar. */
struct HeatMapSpec {
  std::string title, bar_label;
  int columns = 0, rows = 0;  // of the picture
  std::vector<float> values;  // (rows × columns), row 0 at the top
  double max = 1;             // the top of the colour bar; values above it show its colour
  int width = 560, height = 460;
};

/** Throws InputError for values of the wrong size, an empty picture, max <= 0 or a size below
 * 200 x 150 pixels. */
Image RenderHeatMap(const HeatMapSpec& spec);

/** sRGB of the heat colour map at fraction f of the colour bar (clamped to [0, 1]). */
Eigen::Vector3f HeatMapColor(double f);

/** sRGB of the k-th series (wraps around after PlotStyles()). */
Eigen::Vector3f PlotSeriesColor(int k);
/** How many series are told apart before colour, marker and line style repeat. */
int PlotStyles();

}  // namespace superz
