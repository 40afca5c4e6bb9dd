// Feeds a STL mesh (ASCII or binary) to LoadMesh: superz's own header checks, then OpenMesh.
#include "fuzz/fuzz_input.h"
#include "superz/geometry/mesh.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  superz::fuzz::LowerInputCaps();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace superz;
  const auto path = fuzz::WriteScratchFile("input.stl", fuzz::AsText(data, size));
  fuzz::ReadExpectingInputErrors([&] { LoadMesh(path); });
  return 0;
}
