#pragma once
// The overlap view as a picture that explains itself: the view, and to its right a key of what
// each colour means (segments along a pixel's ray: the six codes, then the continuous ramp up to
// the image's largest count) and how the shading reads (light near, dark far).

#include <vector>

#include "superz/render/image.h"
#include "superz/render/overlap_view.h"

namespace superz {

/** A pixel of the key that shows the colour of `overlaps` (segments − 1) at full shade. */
struct LegendSwatch {
  int overlaps = 0;
  int x = 0, y = 0;
};

struct OverlapPicture {
  Image image;  // opaque: the view at the top-left, the key on a strip to its right
  std::vector<LegendSwatch> swatches;  // the codes 1..6, then the ramp's bottom, middle and top
};

/** Pixel width of the key's strip. */
constexpr int kOverlapLegendWidth = 180;

/** The view with its key; the picture is as tall as the view or the key, whichever is taller. */
OverlapPicture OverlapViewWithLegend(const OverlapImage& view);

}  // namespace superz
