#pragma once
// Where the fast path differs from the reference, as a picture: the signed luminance error per
// pixel (fast − reference, Rec. 709 luminance of the linear colour the PNGs show) on a diverging
// colour map, symmetric about zero (white: no error, red: the fast image brighter, blue: darker),
// on a square-root scale (small errors, the common ones, stay visible beside the largest), with a
// colour bar whose end labels give ±max |error| and whose inner ticks ±max/4.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "superz/render/image.h"

namespace superz {

/** Per pixel (height × width, row-major): luminance of `fast` minus luminance of `reference`,
 * Y = 0.2126 R + 0.7152 G + 0.0722 B of the linear rgb. Throws InputError when the sizes differ. */
std::vector<double> LuminanceError(const Image& fast, const Image& reference);

/** ColorBrewer's RdBu (linear RGB) at s ∈ [−1, 1] (clamped): −1 dark blue, 0 near white
 * (sRGB #f7f7f7), +1 dark red; piecewise linear between its eleven classes in sRGB. */
Eigen::Vector3f DivergingColour(double s);

/** Where an error e/max |e| ∈ [−1, 1] sits on the colour map: sign(e)·sqrt(|e|/max). */
double ScalePosition(double relative_error);

/** A colour bar's label for a signed error: "+0.0123", "−0.0123" (U+2212), "0". */
std::string ErrorLabel(double value);

struct ErrorHeatMap {
  Image image;               // opaque: the map at the top-left, the colour bar on a strip right
  double max_abs_error = 0;  // the scale: ±max_abs_error at the bar's ends
  std::string top_label;     // the bar's top end, ErrorLabel(+max_abs_error)
  std::string bottom_label;  // its bottom end, ErrorLabel(−max_abs_error)
  int bar_x = 0;             // a column of the bar
  int bar_top = 0;           // its top row (+max) and bottom row (−max)
  int bar_bottom = 0;
};

/** Pixel width of the colour bar's strip. */
constexpr int kErrorBarStripWidth = 150;

/** The map of LuminanceError(fast, reference), each pixel DivergingColour(ScalePosition(e / max
 * |e|)) (all white when the images agree), and its colour bar. */
ErrorHeatMap DrawErrorHeatMap(const Image& fast, const Image& reference);

}  // namespace superz
