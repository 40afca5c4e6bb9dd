// Feeds a scene file (TOML, scenes/README.md) to ParseSceneFile: syntax, keys, types and values
// (paths in it resolve beside it, in the scratch folder). The scene is parsed, not loaded.
#include "fuzz/fuzz_input.h"
#include "superz/sim/scene.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  superz::fuzz::LowerInputCaps();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace superz;
  const auto path = fuzz::WriteScratchFile("scene.toml", fuzz::AsText(data, size));
  fuzz::ReadExpectingInputErrors([&] { ParseSceneFile(path); });
  return 0;
}
