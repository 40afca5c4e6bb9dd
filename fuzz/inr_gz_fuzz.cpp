// Feeds an INRIMAGE-4 file through the gzip path (.inr.gz): the fuzz input is the file's content,
// compressed here so that the fuzzer shapes the header; then the input itself under the same name
// (a corrupt or truncated stream, or plain bytes, which zlib passes through).
#include "fuzz/fuzz_input.h"
#include "superz/geometry/volume_io.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  superz::fuzz::LowerInputCaps();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace superz;
  const auto text = fuzz::AsText(data, size);
  for (const std::string& bytes : {fuzz::Gzip(text), std::string(text)}) {
    const auto path = fuzz::WriteScratchFile("input.inr.gz", bytes);
    fuzz::ReadExpectingInputErrors([&] { ReadVolumeInfo(path); });
    fuzz::ReadExpectingInputErrors([&] { LoadScalarVolume(path); });
    fuzz::ReadExpectingInputErrors([&] { LoadLabelVolume(path); });
  }
  return 0;
}
