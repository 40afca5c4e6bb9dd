#include <cstdio>
#include <string>
#include <vector>

#include "app/command_options.h"
#include "app/commands.h"
#include "app/scene_export.h"
#include "superz/sim/scene.h"

namespace superz {
namespace {

constexpr const char* kDescription =
    R"(Writes what a peer renderer needs to see exactly what superz sees, in superz's world frame
(mm), into DIR (made when missing; files there of the same names are replaced):
  labels.nii.gz        the scene's label volume (a phantom's generated labels; NIfTI-1, the
                       sform/qform diag(spacing) + origin, voxel centres at origin + spacing*index)
  scalar_NAME.nii.gz   each named scalar volume ([volume.scalar])
  probe.obj            the probe's triangles in its frame P (the built-in probe when the scene
                       has none: the one `superz bench` sweeps)
  scene.json           the resolved camera, light, render settings, background, every material
                       (label or scalar, colour, opacity per mm, shading, transfer function,
                       transparency), the probe, and the conventions of each
The --set overrides are recorded in scene.json.)";

}  // namespace

int ExportCommand(const Args& args) {
  CommandOptions cli("export", kDescription);
  std::string scene_file, out_dir;
  std::vector<std::string> overrides;
  cli.AddScene(scene_file);
  cli.AddRequiredValue("--out", out_dir, "DIR", "the folder to write (made when missing)");
  cli.AddOverrides(overrides);
  if (const auto status = cli.Parse(args)) return *status;
  const std::filesystem::path dir = out_dir;
  PrepareExportFolder(dir);  // before the scene: a phantom takes seconds to make
  const SceneModel scene = LoadScene(ParseSceneFile(scene_file, overrides));
  for (const std::filesystem::path& file : ExportScene(scene, overrides, dir))
    std::printf("superz export: %s\n", file.string().c_str());
  return 0;
}

}  // namespace superz
