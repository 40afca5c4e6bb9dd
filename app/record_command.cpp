#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "app/command_options.h"
#include "app/commands.h"
#include "app/output_paths.h"
#include "superz/base/check.h"
#include "superz/devices/record_script.h"
#include "superz/devices/trajectory_io.h"
#include "superz/devices/waypoint_script.h"
#include "superz/sim/scene.h"

namespace superz {
namespace {

constexpr const char* kDescription =
    R"(Records a trajectory from the virtual device: a scripted hand (minimum-jerk moves between the
script's timed waypoints, plus seeded tremor) drives the simulated device of the script's preset,
and the sensed device pose is written as CSV (t,x,y,z,qw,qx,qy,qz). The script is --script or the
scene's [device] script. Timing-free and seeded: the same script and seed give the same file, bit
for bit (scenes/trajectories/regenerate.sh remakes every committed trajectory).)";

}  // namespace

int RecordCommand(const Args& args) {
  CommandOptions cli("record", kDescription);
  std::string scene_file, out_file;
  std::vector<std::string> overrides;
  std::optional<std::string> script_file;
  std::optional<long> seed;
  cli.AddScene(scene_file);
  cli.AddRequiredValue("--out", out_file, "TRAJ.csv", "the trajectory CSV to write");
  cli.AddValue("--script", script_file, "FILE.waypoints",
               "the waypoint script (default: the scene's [device] script)");
  cli.AddInteger("--seed", seed, 0, 1L << 62, "N", "the tremor's seed (default: the script's)");
  cli.AddOverrides(overrides);
  if (const auto status = cli.Parse(args)) return *status;
  CheckWritableFile(out_file, "--out");  // before any work
  const SceneDescription scene = ParseSceneFile(scene_file, overrides);
  std::string script_path;
  if (script_file)
    script_path = *script_file;
  else if (scene.device && !scene.device->script.empty())
    script_path = scene.device->script.string();
  else
    throw InputError(scene.file.string() +
                     ": no waypoint script: give --script FILE.waypoints or [device] script");
  const WaypointScript script = ReadWaypointScript(script_path);
  RecordOptions options = RecordOptions::FromScript(script);
  if (seed) options.seed = std::uint64_t(*seed);
  const Trajectory trajectory = RecordScript(script, ParseDevicePreset(script.preset), options);
  WriteTrajectoryCsv(out_file, trajectory);
  std::printf("superz record: %s: %zu samples over %.3f s -> %s\n", script_path.c_str(),
              trajectory.size(), trajectory.duration(), out_file.c_str());
  return 0;
}

}  // namespace superz
