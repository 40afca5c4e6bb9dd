#include "app/plplot_stream.h"

#include <plplot.h>

#include <array>
#include <cstring>

#include "superz/base/check.h"
#include "superz/render/srgb.h"

namespace superz {
namespace {

std::mutex plplot_mutex;
std::string plplot_problem;  // the first message PLplot aborted a call with, under the mutex

void RecordProblem(PLCHAR_VECTOR message) {
  if (plplot_problem.empty()) plplot_problem = message ? message : "unknown problem";
}

bool HasMemcairo() {
  // plgDevs fills arrays the caller provides, count in: their capacity, out: the devices found.
  std::array<const char*, 128> menus{}, names{};
  int count = int(names.size());
  const char** menu_data = menus.data();
  const char** name_data = names.data();
  plgDevs(&menu_data, &name_data, &count);
  for (int i = 0; i < count && i < int(names.size()); ++i)
    if (names[std::size_t(i)] && std::strcmp(names[std::size_t(i)], "memcairo") == 0) return true;
  return false;
}

}  // namespace

PlplotStream::PlplotStream(int width, int height)
    : lock_(plplot_mutex),
      width_(width),
      height_(height),
      rgba_(std::size_t(width) * std::size_t(height) * 4, 255) {
  if (!HasMemcairo())
    throw InputError(
        "plots: PLplot's cairo driver (memcairo) is not installed; expected the Debian package "
        "plplot-driver-cairo");
  plplot_problem.clear();
  plsabort(RecordProblem);
  PLINT stream = 0;
  plmkstrm(&stream);
  plsdev("memcairo");
  plsmema(width_, height_, rgba_.data());
  plscolbg(255, 255, 255);
  plinit();
  open_ = true;
  plscol0(kPlotBackground, 255, 255, 255);
  plscol0(kPlotInk, 0, 0, 0);
  plscol0(kPlotGrid, 200, 200, 200);
  plcol0(kPlotInk);
}

PlplotStream::~PlplotStream() {
  if (open_) plend1();
}

Image PlplotStream::Finish() {
  SUPERZ_CHECK(open_);
  plend1();
  open_ = false;
  if (!plplot_problem.empty()) throw InputError("plots: PLplot: " + plplot_problem);
  Image image(width_, height_);
  for (std::size_t p = 0; p < std::size_t(width_) * std::size_t(height_); ++p) {
    for (int c = 0; c < 3; ++c) image.rgba[p * 4 + c] = float(Srgb8ToLinear(rgba_[p * 4 + c]));
    image.rgba[p * 4 + 3] = 1.0f;
  }
  return image;
}

}  // namespace superz
