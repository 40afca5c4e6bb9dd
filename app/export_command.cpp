#include <cstdio>

#include "app/command_line.h"
#include "app/commands.h"
#include "app/scene_export.h"
#include "superz/sim/scene.h"

namespace superz {
namespace {

constexpr const char* kUsage = R"(usage: superz export SCENE --out DIR [--set KEY=VALUE]...

Writes what a peer renderer needs to see exactly what superz sees, in superz's world frame
(mm), into DIR (made when missing; files there of the same names are replaced):
  labels.nii.gz        the scene's label volume (a phantom's generated labels; NIfTI-1, the
                       sform/qform diag(spacing) + origin, voxel centres at origin + spacing*index)
  scalar_NAME.nii.gz   each named scalar volume ([volume.scalar])
  probe.obj            the probe's triangles in its frame P (the built-in probe when the scene
                       has none: the one `superz bench` sweeps)
  scene.json           the resolved camera, light, render settings, background, every material
                       (label or scalar, colour, opacity per mm, shading, transfer function,
                       transparency), the probe, and the conventions of each
  --set KEY=VALUE      override a scene key first (render.width=512); recorded in scene.json
)";

}  // namespace

int ExportCommand(const Args& args) {
  if (WantsHelp(args, kUsage)) return 0;
  const CommandLine cl(args, {"--out", "--set"}, {});
  if (cl.positionals().size() != 1 || !cl.Value("--out")) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::filesystem::path dir = *cl.Value("--out");
  PrepareExportFolder(dir);  // before the scene: a phantom takes seconds to make
  const std::vector<std::string> overrides = cl.Values("--set");
  const SceneModel scene = LoadScene(ParseSceneFile(cl.positionals()[0], overrides));
  for (const std::filesystem::path& file : ExportScene(scene, overrides, dir))
    std::printf("superz export: %s\n", file.string().c_str());
  return 0;
}

}  // namespace superz
