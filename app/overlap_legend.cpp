#include "app/overlap_legend.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "app/picture_canvas.h"

namespace superz {
namespace {

const Eigen::Vector3f kStrip{0.008f, 0.008f, 0.008f};  // linear: sRGB code 23, near black
const Eigen::Vector3f kInk{0.9f, 0.9f, 0.9f};
constexpr double kTitleSize = 13, kTextSize = 11;
constexpr int kRowHeight = 17, kSwatchWidth = 16, kSwatchHeight = 12;
constexpr int kRampHeight = 96;

std::string Segments(int overlaps) {
  return std::to_string(overlaps + 1) + (overlaps == 0 ? " segment" : " segments");
}

}  // namespace

OverlapPicture OverlapViewWithLegend(const OverlapImage& view) {
  const int rows_top = 48;
  const int rows_bottom = rows_top + (kOverlapCodes + 1) * kRowHeight;
  const bool has_ramp = view.max_overlaps > kOverlapCodes;
  const int ramp_top = rows_bottom + 22;
  const int x0 = view.image.width;
  const int needed = has_ramp ? ramp_top + kRampHeight + 16 : rows_bottom + 38;
  const int height = std::max(view.image.height, needed);
  PictureCanvas canvas(view.image.width + kOverlapLegendWidth, height, {0, 0, 0});
  canvas.DrawImage(view.image, 0, 0);
  canvas.FillRect(x0, 0, kOverlapLegendWidth, height, kStrip);
  OverlapPicture picture;

  canvas.Text(x0 + 10, 18, "segments per ray", kTitleSize, kInk);
  canvas.Text(x0 + 10, 34, "light: near, dark: far", kTextSize, kInk);
  const int swatch_x = x0 + 10, label_x = swatch_x + kSwatchWidth + 8;
  for (int overlaps = 0; overlaps <= kOverlapCodes; ++overlaps) {
    const int y = rows_top + overlaps * kRowHeight;
    if (overlaps == 0) {
      // A lone segment keeps its material's colour: an outline, not a colour of its own.
      canvas.FillRect(swatch_x, y, kSwatchWidth, kSwatchHeight, kInk);
      canvas.FillRect(swatch_x + 1, y + 1, kSwatchWidth - 2, kSwatchHeight - 2, kStrip);
      canvas.Text(label_x, y + 10, "1: its material's colour", kTextSize, kInk);
      continue;
    }
    canvas.FillRect(swatch_x, y, kSwatchWidth, kSwatchHeight,
                    OverlapColour(overlaps, {}, view.max_overlaps));
    canvas.Text(label_x, y + 10, Segments(overlaps), kTextSize, kInk);
    picture.swatches.push_back({overlaps, swatch_x + kSwatchWidth / 2, y + kSwatchHeight / 2});
  }

  if (has_ramp) {
    const int first = kOverlapCodes + 1, last = view.max_overlaps;
    canvas.Text(x0 + 10, ramp_top - 8, "more: a continuous scale", kTextSize, kInk);
    // One row per pixel, bottom = `first`, top = `last`, each row an integer count's colour.
    const auto overlaps_at = [&](int row) {
      const double s = double(kRampHeight - 1 - row) / double(kRampHeight - 1);
      return first + int(std::lround(s * double(last - first)));
    };
    for (int row = 0; row < kRampHeight; ++row)
      canvas.FillRect(swatch_x, ramp_top + row, kSwatchWidth, 1,
                      OverlapColour(overlaps_at(row), {}, last));
    const int middle_row = kRampHeight / 2;
    for (int row : {kRampHeight - 1, middle_row, 0}) {
      const int overlaps = overlaps_at(row);
      if (row == middle_row && (overlaps == first || overlaps == last)) continue;
      canvas.Text(label_x, ramp_top + row + 4, Segments(overlaps), kTextSize, kInk);
      picture.swatches.push_back({overlaps, swatch_x + kSwatchWidth / 2, ramp_top + row});
    }
  } else {
    // Two lines: one is wider than the strip.
    canvas.Text(x0 + 10, rows_bottom + 12, "no ray has more than", kTextSize, kInk);
    canvas.Text(x0 + 10, rows_bottom + 26, Segments(view.max_overlaps), kTextSize, kInk);
  }
  picture.image = canvas.ToImage();
  return picture;
}

}  // namespace superz
