// Feeds a raw volume and its JSON sidecar: the fuzz input holds the sidecar (input.raw.json),
// then kNextFileMarker, then the voxels (input.raw).
#include "fuzz/fuzz_input.h"
#include "superz/geometry/volume_io.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  superz::fuzz::LowerInputCaps();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace superz;
  const auto [sidecar, voxels] = fuzz::SplitAtNextFile(fuzz::AsText(data, size));
  fuzz::WriteScratchFile("input.raw.json", sidecar);
  const auto path = fuzz::WriteScratchFile("input.raw", voxels);
  fuzz::ReadExpectingInputErrors([&] { ReadVolumeInfo(path); });
  fuzz::ReadExpectingInputErrors([&] { LoadScalarVolume(path); });
  fuzz::ReadExpectingInputErrors([&] { LoadLabelVolume(path); });
  return 0;
}
