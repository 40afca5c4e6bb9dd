#include "app/plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "superz/base/check.h"
#include "superz/render/srgb.h"

namespace superz {
namespace {

// 5x7 glyphs: seven rows, bit 4 the leftmost pixel.
struct Glyph {
  char c;
  std::array<std::uint8_t, 7> rows;
};

constexpr Glyph kFont[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'A', {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
    {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}},
    {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
    {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}},
    {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
    {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}},
    {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
    {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
    {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}},
    {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
    {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}},
    {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
    {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}},
    {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}},
    {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}},
    {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {',', {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
    {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
    {'/', {0x01, 0x01, 0x02, 0x04, 0x08, 0x10, 0x10}},
    {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
    {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
    {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}},
    {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}},
    {'*', {0x00, 0x04, 0x15, 0x0E, 0x15, 0x04, 0x00}},
    {'|', {0x04, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'<', {0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02}},
    {'>', {0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08}},
    {' ', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}},
    {'?', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04}},
};
constexpr int kCellWidth = 6;  // glyph + one column of space

const Glyph& GlyphOf(char c) {
  if (c >= 'a' && c <= 'z') c = char(c - 'a' + 'A');
  for (const Glyph& g : kFont)
    if (g.c == c) return g;
  for (const Glyph& g : kFont)
    if (g.c == '?') return g;
  return kFont[0];
}

void SetPixel(Image& image, int x, int y, const Eigen::Vector3f& srgb) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
  float* p = image.pixel(x, y);
  p[0] = float(SrgbToLinear(srgb.x()));
  p[1] = float(SrgbToLinear(srgb.y()));
  p[2] = float(SrgbToLinear(srgb.z()));
  p[3] = 1.0f;
}

void FillRect(Image& image, int x0, int y0, int x1, int y1, const Eigen::Vector3f& srgb) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) SetPixel(image, x, y, srgb);
}

// A line two pixels thick (Bresenham, each step a 2x2 dot).
void DrawLine(Image& image, int x0, int y0, int x1, int y1, const Eigen::Vector3f& c) {
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    FillRect(image, x0, y0, x0 + 2, y0 + 2, c);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) err += dy, x0 += sx;
    if (e2 <= dx) err += dx, y0 += sy;
  }
}

struct Range {
  double lo = 0, hi = 1;
};

bool Drawable(double x, double y, bool log_y) {
  return std::isfinite(x) && std::isfinite(y) && (!log_y || y > 0);
}

// Range of the drawable values (log10 of y on a log axis), widened when empty or flat so that
// ticks exist.
Range RangeOf(const std::vector<PlotSeries>& series, bool x_axis, bool log_y) {
  Range r{INFINITY, -INFINITY};
  for (const PlotSeries& s : series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!Drawable(s.x[i], s.y[i], log_y)) continue;
      const double v = x_axis ? s.x[i] : (log_y ? std::log10(s.y[i]) : s.y[i]);
      r.lo = std::min(r.lo, v);
      r.hi = std::max(r.hi, v);
    }
  if (!(r.lo <= r.hi)) return {0, 1};
  if (r.hi - r.lo < 1e-12 * std::max(1.0, std::abs(r.hi))) {
    const double pad = r.hi == 0 ? 1.0 : 0.1 * std::abs(r.hi);
    r.lo -= pad;
    r.hi += pad;
  }
  return r;
}

}  // namespace

Eigen::Vector3f PlotColor(int i) {
  static const Eigen::Vector3f kPalette[] = {
      {0.12f, 0.47f, 0.71f}, {1.00f, 0.50f, 0.05f}, {0.17f, 0.63f, 0.17f}, {0.84f, 0.15f, 0.16f},
      {0.58f, 0.40f, 0.74f}, {0.55f, 0.34f, 0.29f}, {0.89f, 0.47f, 0.76f}, {0.50f, 0.50f, 0.50f},
      {0.74f, 0.74f, 0.13f}, {0.09f, 0.75f, 0.81f}, {0.00f, 0.00f, 0.00f}, {0.40f, 0.00f, 0.60f}};
  constexpr int n = int(sizeof kPalette / sizeof kPalette[0]);
  return kPalette[((i % n) + n) % n];
}

std::vector<double> NiceTicks(double lo, double hi, int count) {
  std::vector<double> ticks;
  if (!(hi > lo) || count < 1) return {lo};
  const double raw = (hi - lo) / count;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for (double m : {1.0, 2.0, 5.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  const double first = std::floor(lo / step + 1e-9) * step;
  for (int i = 0; i < 1000; ++i) {  // until a tick reaches hi
    const double v = first + step * i;
    ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
    if (v >= hi - step * 1e-9) break;
  }
  return ticks;
}

std::string TickLabel(double value, double step) {
  char text[32];
  if (value == 0) return "0";
  const double a = std::abs(value);
  if (std::abs(step) < 1e-3 || a >= 1e6) {  // exponent form for every tick of the axis
    std::snprintf(text, sizeof text, "%.3g", value);
    return text;
  }
  const int decimals = std::clamp(int(std::ceil(-std::log10(step) - 1e-9)), 0, 6);
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

int TextWidth(const std::string& text, int scale) {
  return text.empty() ? 0 : (int(text.size()) * kCellWidth - 1) * scale;
}

int DrawText(Image& image, int x, int y, const std::string& text, const Eigen::Vector3f& color,
             int scale) {
  int cx = x;
  for (char c : text) {
    const Glyph& g = GlyphOf(c);
    for (int row = 0; row < 7; ++row)
      for (int col = 0; col < 5; ++col)
        if (g.rows[std::size_t(row)] & (0x10 >> col))
          FillRect(image, cx + col * scale, y + row * scale, cx + (col + 1) * scale,
                   y + (row + 1) * scale, color);
    cx += kCellWidth * scale;
  }
  return TextWidth(text, scale);
}

Image RenderPlot(const PlotSpec& spec) {
  if (spec.width < 200 || spec.height < 150)
    throw InputError("plot '" + spec.title + "': size " + std::to_string(spec.width) + "x" +
                     std::to_string(spec.height) + ", expected at least 200x150 pixels");
  for (const PlotSeries& s : spec.series)
    if (s.x.size() != s.y.size())
      throw InputError("plot '" + spec.title + "': series '" + s.label + "' has " +
                       std::to_string(s.x.size()) + " x values and " + std::to_string(s.y.size()) +
                       " y values, expected the same number");
  Image image(spec.width, spec.height);
  const Eigen::Vector3f white(1, 1, 1), black(0, 0, 0), grid(0.88f, 0.88f, 0.88f);
  FillRect(image, 0, 0, spec.width, spec.height, white);

  // Ticks first: the y labels' width sets the left margin.
  Range rx = RangeOf(spec.series, true, spec.log_y), ry = RangeOf(spec.series, false, spec.log_y);
  const std::vector<double> xt = NiceTicks(rx.lo, rx.hi, 6);
  std::vector<double> yt;  // on a log axis: exponents of whole decades
  if (spec.log_y) {
    const double lo = std::floor(ry.lo + 1e-9), hi = std::max(lo + 1, std::ceil(ry.hi - 1e-9));
    const double every = std::ceil((hi - lo) / 8);
    for (double e = lo; e <= hi + 1e-9; e += every) yt.push_back(e);
  } else {
    yt = NiceTicks(ry.lo, ry.hi, 6);
  }
  rx = {std::min(rx.lo, xt.front()), std::max(rx.hi, xt.back())};
  ry = {std::min(ry.lo, yt.front()), std::max(ry.hi, yt.back())};
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1, ystep = yt.size() > 1 ? yt[1] - yt[0] : 1;
  auto ylabel = [&](double v) {
    if (!spec.log_y) return TickLabel(v, ystep);
    char text[32];
    std::snprintf(text, sizeof text, "%g", std::pow(10.0, v));
    return std::string(text);
  };
  int label_width = 0;
  for (double v : yt) label_width = std::max(label_width, TextWidth(ylabel(v)));
  int legend_width = 0;
  for (const PlotSeries& s : spec.series) legend_width = std::max(legend_width, TextWidth(s.label));

  const int left = label_width + 14, top = 34, bottom = spec.height - 40;
  const int right = spec.width - (spec.series.empty() ? 16 : legend_width + 40);
  auto px = [&](double v) {
    return left + int(std::lround((v - rx.lo) / (rx.hi - rx.lo) * (right - left)));
  };
  auto py = [&](double v) {
    return bottom - int(std::lround((v - ry.lo) / (ry.hi - ry.lo) * (bottom - top)));
  };

  DrawText(image, (spec.width - TextWidth(spec.title, 2)) / 2, 6, spec.title, black, 2);
  DrawText(image, 4, top - 12, spec.y_label, black);
  DrawText(image, (left + right - TextWidth(spec.x_label)) / 2, spec.height - 12, spec.x_label,
           black);
  for (double v : xt) {
    const int x = px(v);
    FillRect(image, x, top, x + 1, bottom, grid);
    FillRect(image, x, bottom, x + 1, bottom + 5, black);
    const std::string label = TickLabel(v, xstep);
    DrawText(image, x - TextWidth(label) / 2, bottom + 8, label, black);
  }
  for (double v : yt) {
    const int y = py(v);
    FillRect(image, left, y, right, y + 1, grid);
    FillRect(image, left - 5, y, left, y + 1, black);
    const std::string label = ylabel(v);
    DrawText(image, left - 8 - TextWidth(label), y - 3, label, black);
  }
  FillRect(image, left, top, left + 1, bottom + 1, black);
  FillRect(image, left, bottom, right + 1, bottom + 1, black);

  for (std::size_t k = 0; k < spec.series.size(); ++k) {
    const PlotSeries& s = spec.series[k];
    bool have_last = false;
    int lx = 0, ly = 0;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!Drawable(s.x[i], s.y[i], spec.log_y)) {
        have_last = false;
        continue;
      }
      const int x = px(s.x[i]), y = py(spec.log_y ? std::log10(s.y[i]) : s.y[i]);
      if (have_last) DrawLine(image, lx, ly, x, y, s.color);
      if (k % 2 == 0) {
        FillRect(image, x - 2, y - 2, x + 3, y + 3, s.color);  // filled marker
      } else {  // hollow and larger, so that a series drawn over another still shows
        FillRect(image, x - 4, y - 4, x + 5, y - 2, s.color);
        FillRect(image, x - 4, y + 3, x + 5, y + 5, s.color);
        FillRect(image, x - 4, y - 4, x - 2, y + 5, s.color);
        FillRect(image, x + 3, y - 4, x + 5, y + 5, s.color);
      }
      lx = x, ly = y, have_last = true;
    }
    // Legend to the right of the plot area.
    const int y = top + int(k) * 12;
    FillRect(image, right + 10, y + 2, right + 24, y + 5, s.color);
    DrawText(image, right + 28, y, s.label, black);
  }
  return image;
}

void WritePlot(const std::filesystem::path& path, const PlotSpec& spec) {
  WriteImage(path, RenderPlot(spec));
}

}  // namespace superz
