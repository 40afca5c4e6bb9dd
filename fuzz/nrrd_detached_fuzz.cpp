// Feeds an NRRD header with detached data: the fuzz input holds the header (input.nhdr), then
// kNextFileMarker, then the data file it may name as `data file: data.raw` beside it (or
// data.raw.gz, written as given). Paths outside the folder must be refused.
#include "fuzz/fuzz_input.h"
#include "superz/geometry/volume_io.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  superz::fuzz::LowerInputCaps();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace superz;
  const auto [header, payload] = fuzz::SplitAtNextFile(fuzz::AsText(data, size));
  fuzz::WriteScratchFile("data.raw", payload);
  fuzz::WriteScratchFile("data.raw.gz", payload);
  const auto path = fuzz::WriteScratchFile("input.nhdr", header);
  fuzz::ReadExpectingInputErrors([&] { ReadVolumeInfo(path); });
  fuzz::ReadExpectingInputErrors([&] { LoadScalarVolume(path); });
  fuzz::ReadExpectingInputErrors([&] { LoadLabelVolume(path); });
  return 0;
}
