#pragma once
// A picture with text on it: an 8-bit sRGB cairo image surface that draws superz images, filled
// rectangles, lines and text in a real font (DejaVu Sans through fontconfig), and comes back as an
// Image for the project's writers. The legends, colour bars and overlays of `render` and `run`.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "superz/render/image.h"

typedef struct _cairo_surface cairo_surface_t;
typedef struct _cairo cairo_t;

namespace superz {

enum class TextAlign { kLeft, kCentre, kRight };

class PictureCanvas {
 public:
  /** width × height pixels filled with `background` (linear RGB). Throws InputError for a size
   * that is not positive or that cairo refuses. */
  PictureCanvas(int width, int height, const Eigen::Vector3f& background);
  ~PictureCanvas();
  PictureCanvas(const PictureCanvas&) = delete;
  PictureCanvas& operator=(const PictureCanvas&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

  /** `image` opaque (its rgb as the PNG writer encodes it, alpha dropped) with its top-left at
   * (x, y), scaled by `scale` (bilinear; 1: pixel for pixel). Clipped to the canvas. */
  void DrawImage(const Image& image, int x, int y, double scale = 1.0);
  /** A rectangle in `colour` (linear RGB) with opacity `alpha`. */
  void FillRect(double x, double y, double w, double h, const Eigen::Vector3f& colour,
                double alpha = 1.0);
  /** A line `line_width` pixels wide; with `arrow_head` > 0, a head that long at (x1, y1). */
  void Line(double x0, double y0, double x1, double y1, const Eigen::Vector3f& colour,
            double line_width, double arrow_head = 0.0);
  /** Until the matching PopClip, drawing lands only inside this rectangle (nested: inside both). */
  void PushClip(double x, double y, double w, double h);
  void PopClip();
  /** `text` (UTF-8) in DejaVu Sans `size` pixels high, its baseline at y, aligned to x. */
  void Text(double x, double y, std::string_view text, double size, const Eigen::Vector3f& colour,
            TextAlign align = TextAlign::kLeft);
  /** How wide Text would draw `text`, pixels. */
  double TextWidth(std::string_view text, double size) const;

  /** The 8-bit sRGB code of pixel (x, y): red, green, blue. */
  std::array<std::uint8_t, 3> Srgb8(int x, int y) const;
  /** Every pixel's 8-bit sRGB codes, (height × width × 3) red, green, blue. */
  std::vector<std::uint8_t> Rgb8() const;
  /** The canvas as an opaque linear Image (each code's linear value: the PNG writer gives back
   * the same codes). */
  Image ToImage() const;

 private:
  int width_, height_;
  std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)> surface_;
  std::unique_ptr<cairo_t, void (*)(cairo_t*)> cr_;
};

/** The linear RGB of an sRGB-encoded colour given as 8-bit codes (a colour map's table entry). */
Eigen::Vector3f LinearFromSrgb8(int red, int green, int blue);

}  // namespace superz
