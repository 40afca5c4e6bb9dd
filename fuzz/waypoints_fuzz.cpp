// Feeds a waypoint script (devices/waypoint_script.h) to ReadWaypointScript, then samples the
// minimum-jerk path it describes at its ends and middle.
#include <string>
#include <vector>

#include "fuzz/fuzz_input.h"
#include "superz/devices/waypoint_script.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  superz::fuzz::LowerInputCaps();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace superz;
  const auto path = fuzz::WriteScratchFile("input.waypoints", fuzz::AsText(data, size));
  std::vector<std::string> warnings;
  fuzz::ReadExpectingInputErrors([&] {
    const WaypointScript script = ReadWaypointScript(path.string(), &warnings);
    const double middle = 0.5 * (script.start_time() + script.end_time());
    for (double t : {script.start_time(), middle, script.end_time()}) script.PoseAt(t);
    script.WorkspaceCentre();
  });
  return 0;
}
