#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/command_options.h"
#include "app/commands.h"
#include "app/error_heat_map.h"
#include "app/output_paths.h"
#include "app/overlap_legend.h"
#include "app/report.h"
#include "superz/base/check.h"
#include "superz/base/output_file.h"
#include "superz/render/compositor.h"
#include "superz/render/deep_exr.h"
#include "superz/render/frame_renderer.h"
#include "superz/render/image.h"
#include "superz/render/list_statistics.h"
#include "superz/render/mesh_reference.h"
#include "superz/render/output_image.h"
#include "superz/render/overlap_view.h"
#include "superz/render/reference_renderer.h"
#include "superz/sim/scene.h"
#include "superz/sim/scene_runtime.h"
#include "superz/sim/sim_state.h"

namespace superz {
namespace {

constexpr const char* kDescription =
    R"(Renders one frame of SCENE (with its probe at the scene pose, when it has one). IMAGE by
extension: .png (8-bit sRGB, opaque over the background), .pfm or .exr (linear float, alpha kept
in .exr).)";

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// --error-map's file, else one beside the reference image (ref.png -> ref_error.png), else none.
std::optional<std::filesystem::path> ErrorMapFile(bool reference,
                                                  const std::optional<std::string>& reference_file,
                                                  const std::optional<std::string>& error_map) {
  if (error_map && !reference)
    throw InputError("--error-map " + *error_map + ": needs --reference (the map is its error)");
  std::optional<std::filesystem::path> file;
  if (error_map) {
    file = *error_map;
  } else if (reference_file) {
    const std::filesystem::path ref(*reference_file);
    file = ref.parent_path() / (ref.stem().string() + "_error.png");
  }
  if (!file) return file;
  CheckImageFile(*file, "--error-map");
  if (file->extension() != ".png")
    throw InputError("--error-map " + file->string() + ": extension \"" +
                     file->extension().string() +
                     "\", expected .png (a picture with a colour bar)");
  return file;
}

}  // namespace

int RenderCommand(const Args& args) {
  CommandOptions cli("render", kDescription);
  std::string scene_file, out_file;
  std::vector<std::string> overrides;
  std::optional<std::string> deep_file, stats_file, reference_arg, error_map_file, overlap_file;
  cli.AddScene(scene_file);
  cli.AddRequiredValue("--out", out_file, "IMAGE", "the frame: .png, .pfm or .exr");
  cli.AddOverrides(overrides);
  cli.AddValue("--deep", deep_file, "FILE.exr",
               "also write the super-z buffer as a deep OpenEXR image (Z, ZBack, RGBA)");
  cli.AddValue("--stats", stats_file, "FILE.json",
               "list statistics and timings (with --reference, errors against it)");
  cli.AddOptionalValue("--reference", reference_arg, "FILE",
                       "also render the full per-sample ray cast (with exact ray-mesh hits for\n"
                       "the probe) in the scene's mode, report mean/max opacity error, colour\n"
                       "error and PSNR, and write it to FILE when given (the argument after\n"
                       "it, unless an option), with its error map beside it, FILE's name +\n"
                       "_error.png: ref.png -> ref_error.png");
  cli.AddValue("--error-map", error_map_file, "FILE.png",
               "with --reference: the signed luminance error per pixel (fast minus\n"
               "reference, Rec. 709 luminance of the linear colour) on a diverging map,\n"
               "white where they agree, red where the fast image is brighter, blue\n"
               "darker; its colour bar's ends are +-max |error|");
  cli.AddValue("--overlap", overlap_file, "FILE",
               "the overlap view (the paper's Fig. 15k): segments per ray as colours,\n"
               "with a key on a strip to its right");
  if (const auto status = cli.Parse(args)) return *status;
  const bool reference = reference_arg.has_value();
  std::optional<std::string> reference_file;
  if (reference && !reference_arg->empty()) reference_file = *reference_arg;
  CheckImageFile(out_file, "--out");
  if (reference_file) CheckImageFile(*reference_file, "--reference");
  const std::optional<std::filesystem::path> error_map =
      ErrorMapFile(reference, reference_file, error_map_file);
  if (overlap_file) CheckImageFile(*overlap_file, "--overlap");
  if (deep_file) CheckWritableFile(*deep_file, "--deep");
  if (stats_file) CheckWritableFile(*stats_file, "--stats");
  const auto load_start = Clock::now();
  const SceneModel scene = LoadScene(ParseSceneFile(scene_file, overrides));
  const double load_seconds = Since(load_start);
  // A still: no device and no contact runs, even when the scene has them.
  const SceneRuntime runtime(
      scene, {.build = {.progress = CastProgress()}, .haptics = RuntimeHaptics::kNone});
  const Camera& camera = runtime.camera();
  const RenderSettings& settings = runtime.settings();
  const std::vector<RenderMaterial>& materials = runtime.materials();
  const std::vector<MaterialLook>& looks = runtime.looks();
  const SuperZBuffer& buffer = runtime.buffer();
  const BuildStats& build = runtime.build_stats();
  const std::vector<MeshObject>& objects = runtime.objects();

  // The first frame of a frame renderer is the full composite, merged with the probe if any.
  SimState state(runtime);
  const FrameRenderer& frames = state.frame_renderer();
  const auto composite_start = Clock::now();
  const FrameStats& frame = state.RenderFrame();
  const double composite_seconds = Since(composite_start);
  WriteOutputImage(out_file, frames.image());

  const ListStatistics lists = MeasureLists(buffer);
  std::printf("superz render: %dx%d, %zu segments (%.2f per covered pixel, max %zu), %.1f B/px\n",
              buffer.width, buffer.height, lists.segments, lists.mean_segments, lists.max_segments,
              lists.bytes_per_pixel);
  std::printf("superz render: load %.3f s%s, build %.3f s, composite%s %.4f s (%s mode) -> %s\n",
              load_seconds,
              scene.description.surfaces.empty() ? "" : " (volume and surface meshes)",
              build.seconds, frames.has_geometry() ? " + probe" : "", composite_seconds,
              ToString(settings.mode).c_str(), out_file.c_str());
  const double grid_samples = double(build.samples + build.uniform_samples + build.skipped_samples);
  std::printf(
      "superz render: cast %zu rays, %.1f M grid samples: %.0f%% classified one by one, %.0f%% in "
      "uniform cells, %.0f%% skipped as empty\n",
      build.rays, grid_samples * 1e-6, 100.0 * double(build.samples) / std::max(1.0, grid_samples),
      100.0 * double(build.uniform_samples) / std::max(1.0, grid_samples),
      100.0 * double(build.skipped_samples) / std::max(1.0, grid_samples));

  if (deep_file) {
    WriteDeepExr(*deep_file, buffer, looks);
    std::printf("superz render: deep buffer -> %s\n", deep_file->c_str());
  }
  if (overlap_file)
    WriteOutputImage(*overlap_file, OverlapViewWithLegend(OverlapView(buffer, looks)).image);

  nlohmann::json j;
  if (reference) {
    const auto start = Clock::now();
    Image ref;
    if (objects.empty()) {
      ReferenceRenderer renderer(camera, settings);
      ref = renderer.Render(materials, looks, settings.mode);
    } else {
      const MeshReference meshes(camera, settings.light_direction, objects);
      std::vector<Eigen::Isometry3d> X_WB;
      for (const MeshObject& o : objects) X_WB.push_back(o.X_WB);
      ref = RenderReferenceWithGeometry(camera, settings, materials, looks, settings.mode, meshes,
                                        X_WB, {}, PixelRect::Full(camera.width(), camera.height()));
    }
    const double reference_seconds = Since(start);
    const ImageErrors e = CompareImages(frames.image(), ref);
    std::printf(
        "superz render: reference %.3f s (%.0fx the composite); %s mode error: mean "
        "opacity %.5f, max %.5f, mean colour %.5f, PSNR %.1f dB\n",
        reference_seconds, reference_seconds / composite_seconds, ToString(settings.mode).c_str(),
        e.mean_opacity, e.max_opacity, e.mean_color, e.psnr_db);
    if (reference_file) WriteOutputImage(*reference_file, ref);
    if (error_map) {
      const ErrorHeatMap heat = DrawErrorHeatMap(frames.image(), ref);
      WriteOutputImage(*error_map, heat.image);
      std::printf(
          "superz render: error map (luminance, fast - reference, max |error| %.4g) -> %s\n",
          heat.max_abs_error, error_map->c_str());
    }
    j["reference"] = {{"seconds", reference_seconds},
                      {"mean_opacity_error", e.mean_opacity},
                      {"max_opacity_error", e.max_opacity},
                      {"mean_color_error", e.mean_color},
                      {"psnr_db", e.psnr_db}};
  }

  if (stats_file) {
    j["scene"] = scene.description.file.string();
    j["width"] = buffer.width;
    j["height"] = buffer.height;
    j["mode"] = ToString(settings.mode);
    j["merge"] = ToString(settings.merge);
    j["criterion"] = ToString(settings.criterion);
    j["delta"] = settings.delta;
    j["has_geometry"] = frames.has_geometry();
    j["lists"] = {{"segments", lists.segments},
                  {"covered_pixels", lists.covered_pixels},
                  {"mean_segments_per_covered_pixel", lists.mean_segments},
                  {"max_segments", lists.max_segments},
                  {"bytes", lists.bytes},
                  {"bytes_per_pixel", lists.bytes_per_pixel}};
    j["build"] = {{"rays", build.rays},
                  {"samples", build.samples},
                  {"uniform_samples", build.uniform_samples},
                  {"skipped_samples", build.skipped_samples},
                  {"segments", build.segments}};
    j["timings"] = {{"build_seconds", build.seconds},
                    {"composite_seconds", composite_seconds},
                    {"rasterize_seconds", frame.rasterize_seconds}};
    WriteFileAtomically(*stats_file, j.dump(2) + "\n");
  }
  return 0;
}

}  // namespace superz
