#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "geometry/check.h"
#include "render/compositor.h"
#include "render/image.h"
#include "render/superz_builder.h"
#include "sim/command_line.h"
#include "sim/commands.h"
#include "sim/list_statistics.h"
#include "sim/output_image.h"
#include "sim/scene.h"

namespace superz {
namespace {

constexpr const char* kUsage = R"(usage: superz render SCENE --out IMAGE [--set KEY=VALUE]...
                     [--deep FILE.exr] [--stats FILE.json] [--reference]

Renders one frame of SCENE. IMAGE by extension: .png (8-bit sRGB), .pfm or .exr (linear float
RGBA, alpha kept).
  --set KEY=VALUE   override a scene key (render.delta=0.3, material.bone.transparency=0.5)
  --deep FILE.exr   also write the super-z buffer as a deep OpenEXR image
  --stats FILE.json list statistics and timings (and, with --reference, errors against the
                    full per-sample ray cast)
  --reference       also render the reference and report mean/max opacity error and PSNR
)";

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

int RenderCommand(const Args& args) {
  if (WantsHelp(args, kUsage)) return 0;
  const CommandLine cl(args, {"--out", "--set", "--deep", "--stats"}, {"--reference"});
  if (cl.positionals().size() != 1 || !cl.Value("--out")) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const SceneModel scene = LoadScene(ParseSceneFile(cl.positionals()[0], cl.Values("--set")));
  const Camera camera(scene.description.camera);
  const RenderSettings& settings = scene.description.render;
  const std::vector<RenderMaterial> materials = RenderMaterials(scene);

  BuildOptions options;
  options.progress = StderrProgress();
  SuperZBuilder builder(camera, settings, options);
  const SuperZBuffer buffer = builder.Build(materials);
  const BuildStats build = builder.last_stats();

  const std::vector<MaterialLook> looks = LooksOf(materials);
  Compositor compositor;
  Image image;
  const auto composite_start = std::chrono::steady_clock::now();
  const CompositeStats composite = compositor.Composite(buffer, looks, settings, image);
  const double composite_seconds = Seconds(composite_start);
  WriteOutputImage(*cl.Value("--out"), image);

  const ListStatistics lists = MeasureLists(buffer);
  std::printf(
      "superz render: %dx%d, %zu segments (%.2f per covered pixel, max %zu), %.1f bytes/px\n",
      buffer.width, buffer.height, lists.segments, lists.mean_segments, lists.max_segments,
      lists.bytes_per_pixel);
  std::printf("superz render: build %.3f s, composite %.4f s (%s mode) -> %s\n", build.seconds,
              composite_seconds, ToString(composite.mode).c_str(), cl.Value("--out")->c_str());

  if (const auto stats_file = cl.Value("--stats")) {
    nlohmann::json j;
    j["scene"] = scene.description.file.string();
    j["width"] = buffer.width;
    j["height"] = buffer.height;
    j["mode"] = ToString(settings.mode);
    j["criterion"] = ToString(settings.criterion);
    j["delta"] = settings.delta;
    j["lists"] = {{"segments", lists.segments},
                  {"covered_pixels", lists.covered_pixels},
                  {"mean_segments_per_covered_pixel", lists.mean_segments},
                  {"max_segments", lists.max_segments},
                  {"bytes", lists.bytes},
                  {"bytes_per_pixel", lists.bytes_per_pixel}};
    j["timings"] = {{"build_seconds", build.seconds}, {"composite_seconds", composite_seconds}};
    std::ofstream out(*stats_file);
    if (!out) throw InputError(*stats_file + ": cannot write the stats file");
    out << j.dump(2) << "\n";
  }
  return 0;
}

}  // namespace superz
