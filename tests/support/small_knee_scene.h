#pragma once
// The knee phantom at 48³ seen from the front: a whole scene for sim tests that must run in a
// fraction of a second.

#include <string>

namespace superz::testing {

/** [volume], [camera] and [render] of a 48³ knee seen from −y at side × side pixels, 1 mm steps;
 * append materials, a probe or a device as a test needs. */
inline std::string SmallKneeScene(int side) {
  const std::string s = std::to_string(side);
  return R"(
[volume]
phantom = "knee"
size = [48, 48, 48]

[camera]
from = [23.5, -100.0, 23.5]
at = [23.5, 23.5, 23.5]
view_width = 60.0

[render]
width = )" +
         s + "\nheight = " + s + "\nstep = 1.0\n";
}

}  // namespace superz::testing
