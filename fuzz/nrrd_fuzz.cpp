// Feeds an NRRD file with attached data (.nrrd) to the volume readers: the header alone (superz
// info), then the voxels as scalars and as labels.
#include "fuzz/fuzz_input.h"
#include "superz/geometry/volume_io.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  superz::fuzz::LowerInputCaps();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace superz;
  const auto path = fuzz::WriteScratchFile("input.nrrd", fuzz::AsText(data, size));
  fuzz::ReadExpectingInputErrors([&] { ReadVolumeInfo(path); });
  fuzz::ReadExpectingInputErrors([&] { LoadScalarVolume(path); });
  fuzz::ReadExpectingInputErrors([&] { LoadLabelVolume(path); });
  return 0;
}
