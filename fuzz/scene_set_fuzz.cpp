// Feeds `--set KEY=VALUE` overrides, one a line of the fuzz input, to ParseSceneText over a fixed
// scene that has every table (volume, materials, camera, light, render, probe, device, sim).
#include <algorithm>
#include <string>
#include <vector>

#include "fuzz/fuzz_input.h"
#include "superz/sim/scene.h"

namespace {

constexpr const char* kScene = R"(
[volume]
phantom = "solids"
size = [32, 32, 32]

[[material]]
name = "sphere"
label = 1
color = [0.9, 0.3, 0.3]
opacity = 0.9
shading = { ambient = 0.2, diffuse = 0.7, specular = 0.3, shininess = 20.0 }
haptics = { stiffness = 0.8, damping = 0.002, friction = 0.3, yield_force = 1e9 }

[[material]]
name = "cone"
label = 2
color = [0.3, 0.85, 0.35]
opacity = 0.9

[camera]
projection = "orthographic"
from = [16.0, -100.0, 16.0]
at = [16.0, 16.0, 16.0]
up = [0.0, 0.0, 1.0]
view_width = 40.0

[light]
direction = [-0.3, 1.0, -0.5]

[render]
width = 32
height = 32
delta = 1.0

[probe]
mesh = "probe"

[device]
kind = "virtual"
preset = "touch"

[sim]
duration = 1.0
)";

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  superz::fuzz::LowerInputCaps();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace superz;
  const auto text = fuzz::AsText(data, size);
  std::vector<std::string> overrides;
  for (std::size_t begin = 0; begin <= text.size();) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    overrides.emplace_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  fuzz::ReadExpectingInputErrors(
      [&] { ParseSceneText(kScene, "fuzz.toml", fuzz::ScratchFolder(), overrides); });
  return 0;
}
