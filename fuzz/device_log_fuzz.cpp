// Feeds an H3D/HAPI DeviceLog trajectory (TIME POSITION ORIENTATION ...) to ReadTrajectory, which
// tells the formats apart by the header line.
#include <string>
#include <vector>

#include "fuzz/fuzz_input.h"
#include "superz/devices/trajectory_io.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  superz::fuzz::LowerInputCaps();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace superz;
  const auto path = fuzz::WriteScratchFile("input.csv", fuzz::AsText(data, size));
  std::vector<std::string> warnings;
  fuzz::ReadExpectingInputErrors([&] { ReadTrajectory(path.string(), &warnings); });
  return 0;
}
