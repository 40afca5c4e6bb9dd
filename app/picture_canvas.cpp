#include "app/picture_canvas.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "superz/base/check.h"
#include "superz/render/srgb.h"

namespace superz {
namespace {

constexpr const char* kFontFamily = "DejaVu Sans";

void SetColour(cairo_t* cr, const Eigen::Vector3f& linear, double alpha = 1.0) {
  // Exact codes: cairo stores c/255 back as the code c.
  cairo_set_source_rgba(cr, LinearToSrgb8(linear.x()) / 255.0, LinearToSrgb8(linear.y()) / 255.0,
                        LinearToSrgb8(linear.z()) / 255.0, alpha);
}

std::uint32_t* Row(cairo_surface_t* surface, int y) {
  return reinterpret_cast<std::uint32_t*>(cairo_image_surface_get_data(surface) +
                                          std::ptrdiff_t(y) *
                                              cairo_image_surface_get_stride(surface));
}

}  // namespace

PictureCanvas::PictureCanvas(int width, int height, const Eigen::Vector3f& background)
    : width_(width),
      height_(height),
      surface_(nullptr, cairo_surface_destroy),
      cr_(nullptr, cairo_destroy) {
  if (width <= 0 || height <= 0)
    throw InputError("picture canvas: size " + std::to_string(width) + "x" +
                     std::to_string(height) + ", expected both positive");
  surface_.reset(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
  if (cairo_surface_status(surface_.get()) != CAIRO_STATUS_SUCCESS)
    throw InputError("picture canvas: cairo cannot make a " + std::to_string(width) + "x" +
                     std::to_string(height) + " image (" +
                     cairo_status_to_string(cairo_surface_status(surface_.get())) + ")");
  cr_.reset(cairo_create(surface_.get()));
  SetColour(cr_.get(), background);
  cairo_paint(cr_.get());
  cairo_select_font_face(cr_.get(), kFontFamily, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
}

PictureCanvas::~PictureCanvas() = default;

void PictureCanvas::DrawImage(const Image& image, int x, int y, double scale) {
  if (image.width <= 0 || image.height <= 0) return;
  std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)> source(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height),
      cairo_surface_destroy);
  cairo_surface_flush(source.get());
  for (int row = 0; row < image.height; ++row) {
    std::uint32_t* out = Row(source.get(), row);
    for (int col = 0; col < image.width; ++col) {
      const float* p = image.pixel(col, row);
      out[col] = std::uint32_t(EncodeSrgb8(p[0])) << 16 | std::uint32_t(EncodeSrgb8(p[1])) << 8 |
                 EncodeSrgb8(p[2]);
    }
  }
  cairo_surface_mark_dirty(source.get());
  cairo_t* cr = cr_.get();
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_scale(cr, scale, scale);
  cairo_set_source_surface(cr, source.get(), 0, 0);
  // Pixel for pixel stays exact; a thumbnail is filtered.
  cairo_pattern_set_filter(cairo_get_source(cr),
                           scale == 1.0 ? CAIRO_FILTER_NEAREST : CAIRO_FILTER_GOOD);
  cairo_rectangle(cr, 0, 0, image.width, image.height);
  cairo_fill(cr);
  cairo_restore(cr);
}

void PictureCanvas::FillRect(double x, double y, double w, double h, const Eigen::Vector3f& colour,
                             double alpha) {
  SetColour(cr_.get(), colour, alpha);
  cairo_rectangle(cr_.get(), x, y, w, h);
  cairo_fill(cr_.get());
}

void PictureCanvas::Line(double x0, double y0, double x1, double y1, const Eigen::Vector3f& colour,
                         double line_width, double arrow_head) {
  cairo_t* cr = cr_.get();
  SetColour(cr, colour);
  cairo_set_line_width(cr, line_width);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
  cairo_stroke(cr);
  const double length = std::hypot(x1 - x0, y1 - y0);
  if (arrow_head <= 0 || length <= 0) return;
  const double ux = (x1 - x0) / length, uy = (y1 - y0) / length;
  const double back_x = x1 - ux * arrow_head, back_y = y1 - uy * arrow_head;
  const double half = 0.5 * arrow_head;
  cairo_move_to(cr, x1, y1);
  cairo_line_to(cr, back_x - uy * half, back_y + ux * half);
  cairo_line_to(cr, back_x + uy * half, back_y - ux * half);
  cairo_close_path(cr);
  cairo_fill(cr);
}

void PictureCanvas::PushClip(double x, double y, double w, double h) {
  cairo_save(cr_.get());
  cairo_rectangle(cr_.get(), x, y, w, h);
  cairo_clip(cr_.get());
}

void PictureCanvas::PopClip() { cairo_restore(cr_.get()); }

void PictureCanvas::Text(double x, double y, std::string_view text, double size,
                         const Eigen::Vector3f& colour, TextAlign align) {
  const std::string s(text);
  cairo_t* cr = cr_.get();
  cairo_set_font_size(cr, size);
  double left = x;
  if (align != TextAlign::kLeft) {
    const double w = TextWidth(text, size);
    left -= align == TextAlign::kCentre ? 0.5 * w : w;
  }
  SetColour(cr, colour);
  cairo_move_to(cr, left, y);
  cairo_show_text(cr, s.c_str());
}

double PictureCanvas::TextWidth(std::string_view text, double size) const {
  const std::string s(text);
  cairo_set_font_size(cr_.get(), size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr_.get(), s.c_str(), &extents);
  return extents.x_advance;
}

std::array<std::uint8_t, 3> PictureCanvas::Srgb8(int x, int y) const {
  SUPERZ_CHECK(x >= 0 && x < width_ && y >= 0 && y < height_);
  cairo_surface_flush(surface_.get());
  const std::uint32_t p = Row(surface_.get(), y)[x];
  return {std::uint8_t(p >> 16), std::uint8_t(p >> 8), std::uint8_t(p)};
}

std::vector<std::uint8_t> PictureCanvas::Rgb8() const {
  cairo_surface_flush(surface_.get());
  std::vector<std::uint8_t> rgb(std::size_t(width_) * std::size_t(height_) * 3);
  std::uint8_t* out = rgb.data();
  for (int y = 0; y < height_; ++y) {
    const std::uint32_t* row = Row(surface_.get(), y);
    for (int x = 0; x < width_; ++x) {
      *out++ = std::uint8_t(row[x] >> 16);
      *out++ = std::uint8_t(row[x] >> 8);
      *out++ = std::uint8_t(row[x]);
    }
  }
  return rgb;
}

Image PictureCanvas::ToImage() const {
  cairo_surface_flush(surface_.get());
  Image image(width_, height_);
  for (int y = 0; y < height_; ++y) {
    const std::uint32_t* row = Row(surface_.get(), y);
    for (int x = 0; x < width_; ++x) {
      float* out = image.pixel(x, y);
      out[0] = float(Srgb8ToLinear(std::uint8_t(row[x] >> 16)));
      out[1] = float(Srgb8ToLinear(std::uint8_t(row[x] >> 8)));
      out[2] = float(Srgb8ToLinear(std::uint8_t(row[x])));
      out[3] = 1.0f;
    }
  }
  return image;
}

Eigen::Vector3f LinearFromSrgb8(int red, int green, int blue) {
  return {float(Srgb8ToLinear(std::uint8_t(red))), float(Srgb8ToLinear(std::uint8_t(green))),
          float(Srgb8ToLinear(std::uint8_t(blue)))};
}

}  // namespace superz
