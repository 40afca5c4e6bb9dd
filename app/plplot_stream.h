#pragma once
// One PLplot drawing at a time into memory: the cairo memory driver (memcairo) on an RGBA
// buffer, white background, the plot palette in colour map 0. PLplot keeps global state and is
// not thread-safe, so a stream holds a process-wide lock for its lifetime.

#include <mutex>
#include <string>
#include <vector>

#include "superz/render/image.h"

namespace superz {

/** Colour map 0 entries a PlplotStream sets: background, ink (axes, text), grid, then the series'
 * colours from kPlotFirstSeriesColor on. */
inline constexpr int kPlotBackground = 0, kPlotInk = 1, kPlotGrid = 2, kPlotFirstSeriesColor = 3;

class PlplotStream {
 public:
  /** Starts a stream of width × height pixels. Throws InputError when PLplot's cairo driver is
   * not installed (it would otherwise ask on stdin for a device). */
  PlplotStream(int width, int height);
  /** Ends the stream if Finish was not called. */
  ~PlplotStream();
  PlplotStream(const PlplotStream&) = delete;
  PlplotStream& operator=(const PlplotStream&) = delete;

  /** Ends the stream and returns its picture (opaque, linear RGB). Throws InputError with
   * PLplot's message when PLplot reported a problem while drawing. */
  Image Finish();

 private:
  std::unique_lock<std::mutex> lock_;
  int width_, height_;
  std::vector<unsigned char> rgba_;  // (height × width × 4) sRGB bytes that the driver draws
  bool open_ = false;
};

}  // namespace superz
