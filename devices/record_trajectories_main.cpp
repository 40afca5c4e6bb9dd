// superz_record_trajectories SCRIPT.waypoints...: records each script with the virtual device
// (devices/record_script.h) and writes SCRIPT.csv beside it. Regenerates
// scenes/trajectories/*.csv bit for bit (see scenes/trajectories/README.md).

#include <cstdio>
#include <exception>
#include <string>

#include "devices/record_script.h"
#include "devices/trajectory_io.h"
#include "devices/waypoint_script.h"

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fprintf(argc < 2 ? stderr : stdout,
                 "usage: superz_record_trajectories SCRIPT.waypoints...\n"
                 "Records each waypoint script with the virtual device and writes SCRIPT.csv\n"
                 "beside it (same name, extension .csv).\n");
    return argc < 2 ? 2 : 0;
  }
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string script_path = argv[i];
      const std::size_t dot = script_path.rfind(".waypoints");
      if (dot == std::string::npos || dot + 10 != script_path.size()) {
        std::fprintf(stderr, "superz_record_trajectories: %s: expected a .waypoints file\n",
                     script_path.c_str());
        return 1;
      }
      const std::string out = script_path.substr(0, dot) + ".csv";
      const superz::WaypointScript script = superz::ReadWaypointScript(script_path);
      const superz::Trajectory trajectory = superz::RecordScript(script);
      superz::WriteTrajectoryCsv(out, trajectory);
      std::printf("%s: %zu samples, %.3f s -> %s\n", script_path.c_str(), trajectory.size(),
                  trajectory.duration(), out.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "superz_record_trajectories: %s\n", e.what());
    return 1;
  }
  return 0;
}
