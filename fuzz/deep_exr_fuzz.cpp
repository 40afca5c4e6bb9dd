// Feeds a deep scanline OpenEXR file to ReadDeepExr (superz's own channels or a foreign file's
// Z, ZBack and RGBA).
#include "fuzz/fuzz_input.h"
#include "superz/render/deep_exr.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  superz::fuzz::LowerInputCaps();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace superz;
  const auto path = fuzz::WriteScratchFile("input.exr", fuzz::AsText(data, size));
  fuzz::ReadExpectingInputErrors([&] { ReadDeepExr(path); });
  return 0;
}
