#pragma once

#include <algorithm>
#include <string>

namespace superz {

/** A half-open rectangle of pixels [x0, x1) × [y0, y1); row 0 is the image's top. */
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;

  bool empty() const { return x1 <= x0 || y1 <= y0; }
  int width() const { return empty() ? 0 : x1 - x0; }
  int height() const { return empty() ? 0 : y1 - y0; }
  long area() const { return long(width()) * long(height()); }
  bool Contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }

  static PixelRect Full(int width, int height) { return {0, 0, width, height}; }
  PixelRect Union(const PixelRect& o) const {
    if (empty()) return o;
    if (o.empty()) return *this;
    return {std::min(x0, o.x0), std::min(y0, o.y0), std::max(x1, o.x1), std::max(y1, o.y1)};
  }
  PixelRect Intersect(const PixelRect& o) const {
    PixelRect r{std::max(x0, o.x0), std::max(y0, o.y0), std::min(x1, o.x1), std::min(y1, o.y1)};
    return r.empty() ? PixelRect{} : r;
  }
  bool operator==(const PixelRect&) const = default;
  std::string ToString() const {
    return "[" + std::to_string(x0) + "," + std::to_string(x1) + ")x[" + std::to_string(y0) + "," +
           std::to_string(y1) + ")";
  }
};

}  // namespace superz
