#include "app/error_heat_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>

#include "app/picture_canvas.h"
#include "superz/base/check.h"

namespace superz {
namespace {

const Eigen::Vector3f kStrip{0.008f, 0.008f, 0.008f};  // near black, as the overlap key
const Eigen::Vector3f kInk{0.9f, 0.9f, 0.9f};
constexpr double kTitleSize = 13, kTextSize = 11;

double Luminance(const float* rgb) {
  return 0.2126 * double(rgb[0]) + 0.7152 * double(rgb[1]) + 0.0722 * double(rgb[2]);
}

}  // namespace

double ScalePosition(double relative_error) {
  return std::copysign(std::sqrt(std::min(1.0, std::abs(relative_error))), relative_error);
}

std::vector<double> LuminanceError(const Image& fast, const Image& reference) {
  if (fast.width != reference.width || fast.height != reference.height)
    throw InputError("error map: image " + std::to_string(fast.width) + "x" +
                     std::to_string(fast.height) + " against a reference of " +
                     std::to_string(reference.width) + "x" + std::to_string(reference.height) +
                     ", expected the same size");
  const std::size_t n = std::size_t(fast.width) * std::size_t(fast.height);
  std::vector<double> error(n);
  for (std::size_t p = 0; p < n; ++p)
    error[p] = Luminance(&fast.rgba[p * 4]) - Luminance(&reference.rgba[p * 4]);
  return error;
}

Eigen::Vector3f DivergingColour(double s) {
  // RdBu's eleven classes from blue (−1) to red (+1), sRGB codes.
  static const int kRdBu[11][3] = {{5, 48, 97},     {33, 102, 172},  {67, 147, 195},
                                   {146, 197, 222}, {209, 229, 240}, {247, 247, 247},
                                   {253, 219, 199}, {244, 165, 130}, {214, 96, 77},
                                   {178, 24, 43},   {103, 0, 31}};
  constexpr int kSteps = int(std::size(kRdBu)) - 1;
  const double x = (std::clamp(std::isfinite(s) ? s : 0.0, -1.0, 1.0) + 1.0) * 0.5 * kSteps;
  const int i = std::min(int(x), kSteps - 1);
  const double f = x - i;
  double srgb[3];
  for (int c = 0; c < 3; ++c) srgb[c] = (kRdBu[i][c] + f * (kRdBu[i + 1][c] - kRdBu[i][c]));
  return LinearFromSrgb8(int(std::lround(srgb[0])), int(std::lround(srgb[1])),
                         int(std::lround(srgb[2])));
}

std::string ErrorLabel(double value) {
  if (value == 0) return "0";
  char digits[32];
  std::snprintf(digits, sizeof digits, "%.3g", std::abs(value));
  return (value > 0 ? "+" : "\u2212") + std::string(digits);
}

ErrorHeatMap DrawErrorHeatMap(const Image& fast, const Image& reference) {
  const std::vector<double> error = LuminanceError(fast, reference);
  ErrorHeatMap map;
  for (double e : error) map.max_abs_error = std::max(map.max_abs_error, std::abs(e));
  const double scale = map.max_abs_error > 0 ? 1.0 / map.max_abs_error : 0.0;
  Image colours(fast.width, fast.height);
  for (std::size_t p = 0; p < error.size(); ++p) {
    const Eigen::Vector3f c = DivergingColour(ScalePosition(error[p] * scale));
    std::copy(c.data(), c.data() + 3, &colours.rgba[p * 4]);
    colours.rgba[p * 4 + 3] = 1.0f;
  }

  map.bar_top = 72;
  const int bar_height = std::max(101, fast.height - map.bar_top - 16);
  map.bar_bottom = map.bar_top + bar_height - 1;
  PictureCanvas canvas(fast.width + kErrorBarStripWidth, std::max(fast.height, map.bar_bottom + 16),
                       kStrip);
  canvas.DrawImage(colours, 0, 0);
  const int x0 = fast.width, bar_left = x0 + 12, bar_width = 18;
  map.bar_x = bar_left + bar_width / 2;
  canvas.Text(x0 + 10, 18, "luminance error", kTitleSize, kInk);
  canvas.Text(x0 + 10, 34, "fast \u2212 reference", kTextSize, kInk);
  canvas.Text(x0 + 10, 48, "red: fast brighter", kTextSize, kInk);
  canvas.Text(x0 + 10, 62, "square-root scale", kTextSize, kInk);
  // Row by row from +max (top) to −max (bottom).
  for (int row = 0; row < bar_height; ++row) {
    const double s = 1.0 - 2.0 * double(row) / double(bar_height - 1);
    canvas.FillRect(bar_left, map.bar_top + row, bar_width, 1, DivergingColour(s));
  }
  map.top_label = ErrorLabel(map.max_abs_error);
  map.bottom_label = ErrorLabel(-map.max_abs_error);
  const int label_x = bar_left + bar_width + 8;
  canvas.Text(label_x, map.bar_top + 8, map.top_label, kTextSize, kInk);
  canvas.Text(label_x, map.bar_bottom + 1, map.bottom_label, kTextSize, kInk);
  // Ticks where the square root puts a quarter of the range: halfway to each end.
  const double quarter = 0.25 * map.max_abs_error;
  for (const auto& [row, label] :
       {std::pair{bar_height / 4, ErrorLabel(quarter)}, std::pair{bar_height / 2, ErrorLabel(0)},
        std::pair{3 * bar_height / 4, ErrorLabel(-quarter)}}) {
    canvas.FillRect(bar_left + bar_width, map.bar_top + row, 4, 1, kInk);
    canvas.Text(label_x, map.bar_top + row + 4, label, kTextSize, kInk);
  }
  map.image = canvas.ToImage();
  return map;
}

}  // namespace superz
