#include <cstdio>

#include "app/command_line.h"
#include "app/commands.h"
#include "app/output_paths.h"
#include "superz/base/check.h"
#include "superz/devices/record_script.h"
#include "superz/devices/trajectory_io.h"
#include "superz/devices/waypoint_script.h"
#include "superz/sim/scene.h"

namespace superz {
namespace {

constexpr const char* kUsage =
    R"(usage: superz record SCENE --out TRAJ.csv [--script FILE.waypoints]
                     [--seed N] [--set KEY=VALUE]...

Records a trajectory from the virtual device: a scripted hand (minimum-jerk moves between the
script's timed waypoints, plus seeded tremor) drives the simulated device of the script's preset,
and the sensed device pose is written as CSV (t,x,y,z,qw,qx,qy,qz). The script is --script or the
scene's [device] script. Timing-free and seeded: the same script and seed give the same file, bit
for bit (scenes/trajectories/regenerate.sh remakes every committed trajectory).
)";

}  // namespace

int RecordCommand(const Args& args) {
  if (WantsHelp(args, kUsage)) return 0;
  const CommandLine cl(args, {"--out", "--script", "--seed", "--set"}, {});
  if (cl.positionals().size() != 1 || !cl.Value("--out")) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  CheckWritableFile(*cl.Value("--out"), "--out");  // before any work
  const SceneDescription scene = ParseSceneFile(cl.positionals()[0], cl.Values("--set"));
  std::string script_path;
  if (const auto s = cl.Value("--script"))
    script_path = *s;
  else if (scene.device && !scene.device->script.empty())
    script_path = scene.device->script.string();
  else
    throw InputError(scene.file.string() +
                     ": no waypoint script: give --script FILE.waypoints or [device] script");
  const WaypointScript script = ReadWaypointScript(script_path);
  RecordOptions options = RecordOptions::FromScript(script);
  if (const auto seed = cl.Integer("--seed", 0, 1L << 62)) options.seed = std::uint64_t(*seed);
  const Trajectory trajectory = RecordScript(script, ParseDevicePreset(script.preset), options);
  WriteTrajectoryCsv(*cl.Value("--out"), trajectory);
  std::printf("superz record: %s: %zu samples over %.3f s -> %s\n", script_path.c_str(),
              trajectory.size(), trajectory.duration(), cl.Value("--out")->c_str());
  return 0;
}

}  // namespace superz
