#pragma once
// A small line-plot writer for `superz report` (no plotting dependency): axes, numbered ticks in a
// built-in 5x7 pixel font, several coloured series with markers and a legend, drawn into an
// Image (opaque, linear RGB) and written as PNG with WriteImage.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "superz/render/image.h"

namespace superz {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;  // same length; points drawn in the given order, joined by lines
  Eigen::Vector3f color{0.0f, 0.0f, 0.0f};  // sRGB in [0, 1]
};

struct PlotSpec {
  std::string title, x_label, y_label;
  int width = 640, height = 440;  // pixels
  bool log_y = false;             // logarithmic y axis (decade ticks); points with y <= 0 skipped
  std::vector<PlotSeries> series;
};

/** Draws the plot. Axis ranges cover every finite point (non-finite points are skipped) and are
 * rounded out to tick steps. Throws InputError for a series whose x and y differ in length or a
 * size below 200 x 150 pixels. */
Image RenderPlot(const PlotSpec& spec);
/** RenderPlot then WriteImage (PNG by the path's extension). */
void WritePlot(const std::filesystem::path& path, const PlotSpec& spec);

/** The i-th colour of a fixed palette of distinct sRGB colours (wraps around). */
Eigen::Vector3f PlotColor(int i);

/** About `count` round tick values (steps 1, 2 or 5 × 10^k) covering [lo, hi]. */
std::vector<double> NiceTicks(double lo, double hi, int count);
/** A tick label: short decimal ("0.25", "120") or exponent form ("1e-05") for tiny or huge. */
std::string TickLabel(double value, double step);

/** Draws text in the 5x7 font (lower case shown as upper case; unknown characters as '?') with its
 * top-left corner at pixel (x, y), each font pixel `scale` x `scale`; color is sRGB. Pixels outside
 * the image are clipped. Returns the width drawn, pixels. */
int DrawText(Image& image, int x, int y, const std::string& text, const Eigen::Vector3f& color,
             int scale = 1);
/** Width of `text` as DrawText draws it, pixels. */
int TextWidth(const std::string& text, int scale = 1);

}  // namespace superz
