#include "app/bench_replay.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "superz/base/check.h"
#include "superz/base/input_file.h"
#include "superz/base/input_limits.h"
#include "superz/base/nesting_depth.h"
#include "superz/base/output_file.h"
#include "superz/base/source_location.h"
#include "superz/geometry/mesh.h"
#include "superz/render/camera.h"
#include "superz/render/compositor.h"
#include "superz/render/frame_renderer.h"
#include "superz/render/superz_builder.h"
#include "superz/sim/scene_runtime.h"

namespace superz {
namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Probe poses, one a frame, on the path the scene allows.
std::vector<Eigen::Isometry3d> ProbePoses(const SceneModel& scene, int frames,
                                          BenchProbePath* path) {
  std::vector<Eigen::Isometry3d> poses;
  const auto& device = scene.description.device;
  if (scene.description.probe && device && scene.trajectory) {
    *path = BenchProbePath::kTrajectory;
    const Trajectory& trajectory = *scene.trajectory;
    for (int k = 0; k < frames; ++k) {
      const double t = trajectory.start_time() + trajectory.duration() * k / (frames - 1);
      const TrajectorySample s = trajectory.SampleAt(t);
      Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
      X_WP.linear() = s.R_WD.normalized().toRotationMatrix();
      X_WP.translation() = s.p_WD;
      poses.push_back(X_WP);
    }
  } else if (scene.description.probe) {
    *path = BenchProbePath::kFixed;
    poses.assign(std::size_t(frames), scene.description.probe->X_WP);
  } else {
    *path = BenchProbePath::kSweep;
    const Eigen::Vector3d lo = scene.bounds.min(), hi = scene.bounds.max();
    const Eigen::Vector3d size = hi - lo, centre = scene.bounds.center();
    for (int k = 0; k < frames; ++k) {
      Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
      const double u = double(k) / (frames - 1);
      X_WP.translation() =
          Eigen::Vector3d(lo.x() + size.x() * (0.15 + 0.7 * u), centre.y(), centre.z());
      poses.push_back(X_WP);
    }
  }
  return poses;
}

std::string Percent(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g%%", x * 100);
  return text;
}

}  // namespace

std::string ToString(BenchProbePath path) {
  switch (path) {
    case BenchProbePath::kTrajectory:
      return "trajectory";
    case BenchProbePath::kFixed:
      return "fixed";
    case BenchProbePath::kSweep:
      return "sweep";
  }
  return "?";
}

BenchReplay RunBenchReplay(const SceneModel& scene, const BenchOptions& options) {
  if (options.frames < 2)
    throw InputError("bench: --frames " + std::to_string(options.frames) +
                     ", expected at least 2 (the first frame is the full one)");
  BenchReplay r;
  r.scene = scene.description.file.filename().string();
  // The first full cast builds the buffer the frames use; the frames need no device.
  const BuildOptions build{.threads = options.build_threads, .progress = {}};
  const SceneRuntime runtime(scene, {.build = build, .haptics = RuntimeHaptics::kNone});
  const Camera& camera = runtime.camera();
  const RenderSettings& settings = runtime.settings();
  const std::vector<RenderMaterial>& materials = runtime.materials();
  const SuperZBuffer& buffer = runtime.buffer();
  const std::vector<MaterialLook>& looks = runtime.looks();
  r.width = camera.width();
  r.height = camera.height();
  r.frames = options.frames;
  r.build_threads = options.build_threads;
  std::vector<double> recast_ms{runtime.build_stats().seconds * 1e3};
  r.lists = MeasureLists(buffer);

  Compositor full;  // its own compositor and image: the frames' image stays as it is
  full.Reserve(buffer, settings.mode);
  Image full_image;
  full.Composite(buffer, looks, settings, full_image);  // warm-up
  std::vector<double> composite_ms;

  // The scene's objects (probe first, then static surfaces); a scene without a probe gets the
  // built-in one, swept across the volume.
  std::vector<MeshObject> objects = runtime.objects();
  if (!scene.description.probe) {
    MeshObject probe;
    probe.name = "probe";
    probe.mesh = std::make_shared<const Mesh>(MakeProbeMesh());
    probe.moving = true;
    objects.insert(objects.begin(), std::move(probe));
  }
  const std::vector<Eigen::Isometry3d> poses = ProbePoses(scene, options.frames, &r.probe_path);
  objects.front().X_WB = poses.front();
  FrameRenderer frames(camera, settings, buffer, looks, std::move(objects));

  // Frame k is followed by a full re-composite when k hits the composite schedule, and by a
  // re-cast when it hits the re-cast schedule (evenly spread, the last ones after the last frame).
  const int composites = std::max(1, options.composite_repeats);
  const int recasts = std::max(1, options.recast_repeats) - 1;
  auto due = [&](int k, int count) {
    if (count <= 0) return 0;
    const int n = options.frames;
    return int((long(k + 1) * count) / n) - int((long(k) * count) / n);
  };
  std::vector<double> rasterize, merge, total;
  double pixels = 0, segments = 0, fragments = 0, layers = 0;
  for (int k = 0; k < options.frames; ++k) {
    const FrameStats& s = frames.RenderFrame(poses[std::size_t(k)]);
    pixels += double(s.pixels);
    segments += double(s.segments);
    fragments += double(s.fragments);
    layers += s.layers;
    if (k > 0) {  // the full first frame is not the per-frame path
      rasterize.push_back(s.rasterize_seconds * 1e3);
      merge.push_back(s.merge_seconds * 1e3);
      total.push_back(s.total_seconds * 1e3);
    }
    for (int i = due(k, composites); i > 0; --i) {
      const auto start = Clock::now();
      full.Composite(buffer, looks, settings, full_image);
      composite_ms.push_back(MillisecondsSince(start));
    }
    for (int i = due(k, recasts); i > 0; --i) {
      SuperZBuilder builder(camera, settings, build);
      const SuperZBuffer again = builder.Build(materials);
      recast_ms.push_back(builder.last_stats().seconds * 1e3);
    }
  }
  r.full_composite_ms = Summarize(composite_ms).median;
  r.full_recast_ms = Summarize(recast_ms).median;
  r.rasterize_ms = Summarize(rasterize);
  r.merge_ms = Summarize(merge);
  r.total_ms = Summarize(total);

  r.counters = {{"frames", r.frames},
                {"width", r.width},
                {"height", r.height},
                {"pixels", pixels},
                {"segments", segments},
                {"fragments", fragments},
                {"layers", layers},
                {"list_segments", double(r.lists.segments)},
                {"list_covered_pixels", double(r.lists.covered_pixels)},
                {"list_max_segments", double(r.lists.max_segments)},
                {"list_bytes", double(r.lists.bytes)}};
  const double frame_ms = std::max(r.total_ms.median, 1e-6);
  r.ratios = {{"full_recast_over_frame", r.full_recast_ms / frame_ms},
              {"full_composite_over_frame", r.full_composite_ms / frame_ms}};
  return r;
}

BenchBaseline BaselineOf(const BenchReplay& r, const std::string& machine) {
  BenchBaseline b;
  b.scene = r.scene;
  b.machine = machine;
  b.counters = r.counters;
  b.ratios = r.ratios;
  b.times_ms = {
      {"frame_total_median", r.total_ms.median},         {"frame_total_p99", r.total_ms.p99},
      {"frame_rasterize_median", r.rasterize_ms.median}, {"frame_merge_median", r.merge_ms.median},
      {"full_composite", r.full_composite_ms},           {"full_recast", r.full_recast_ms}};
  return b;
}

void WriteBaseline(const std::filesystem::path& file, const BenchBaseline& b) {
  nlohmann::json j;
  j["comment"] =
      "superz bench baseline: counters must match within a relative tolerance, ratios must not "
      "fall below baseline x (1 - tolerance); times_ms are for information only";
  j["scene"] = b.scene;
  j["machine"] = b.machine;
  j["counters"] = b.counters;
  j["ratios"] = b.ratios;
  j["times_ms"] = b.times_ms;
  if (file.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
  }
  WriteFileAtomically(file, j.dump(2) + "\n");
}

BenchBaseline ReadBaseline(const std::filesystem::path& file) {
  const InputLimits& limits = DefaultInputLimits();
  std::string text;
  try {
    text = ReadRegularFile(file, "a baseline", limits.max_text_bytes);
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (make one with --update-baseline)");
  }
  // nlohmann's parser, dump and error messages recurse once per level.
  if (const NestingDepth n = JsonNesting(text, limits.max_nesting_depth);
      n.depth > limits.max_nesting_depth)
    throw InputError(FileLocation(file.string(), n.line, n.column) + "nesting deeper than " +
                     std::to_string(limits.max_nesting_depth) + " levels; expected at most " +
                     CapText("SUPERZ_MAX_NESTING_DEPTH", limits.max_nesting_depth));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // a parse_error, or out_of_range for 1e400
    throw InputError(file.string() + ": not valid JSON: " + e.what());
  }
  BenchBaseline b;
  auto numbers = [&](const char* field, bool required) {
    std::map<std::string, double> values;
    if (!j.is_object() || !j.contains(field)) {
      if (required)
        throw InputError(file.string() + ": field '" + field + "' missing, expected an object");
      return values;
    }
    const nlohmann::json& o = j[field];
    if (!o.is_object())
      throw InputError(file.string() + ": field '" + field + "' is " + o.type_name() +
                       ", expected an object");
    for (const auto& [key, value] : o.items()) {
      if (!value.is_number())
        throw InputError(file.string() + ": field '" + field + "." + key + "' is " + value.dump() +
                         ", expected a number");
      values[key] = value.get<double>();
    }
    return values;
  };
  b.counters = numbers("counters", true);
  b.ratios = numbers("ratios", true);
  b.times_ms = numbers("times_ms", false);
  if (j.contains("scene") && j["scene"].is_string()) b.scene = j["scene"].get<std::string>();
  if (j.contains("machine") && j["machine"].is_string())
    b.machine = j["machine"].get<std::string>();
  return b;
}

void WriteBenchJson(const std::filesystem::path& file, const BenchReplay& r) {
  auto percentiles = [](const Percentiles& p) {
    return nlohmann::json{
        {"count", p.count}, {"mean", p.mean}, {"median", p.median}, {"p99", p.p99}, {"max", p.max}};
  };
  nlohmann::json j;
  j["scene"] = r.scene;
  j["width"] = r.width;
  j["height"] = r.height;
  j["frames"] = r.frames;
  j["probe_path"] = ToString(r.probe_path);
  j["full_recast_threads"] = r.build_threads;
  j["times_ms"] = {{"frame_rasterize", percentiles(r.rasterize_ms)},
                   {"frame_merge", percentiles(r.merge_ms)},
                   {"frame_total", percentiles(r.total_ms)},
                   {"full_composite", r.full_composite_ms},
                   {"full_recast", r.full_recast_ms}};
  j["ratios"] = r.ratios;
  j["counters"] = r.counters;
  WriteFileAtomically(file, j.dump(2) + "\n");
}

std::string BenchRegression::ToString() const {
  char text[256];
  std::snprintf(text, sizeof text, "regression: %s = %.6g, baseline %.6g (expected %s)",
                metric.c_str(), value, baseline, rule.c_str());
  return text;
}

std::vector<BenchRegression> CompareToBaseline(const BenchReplay& result,
                                               const BenchBaseline& baseline,
                                               const BenchTolerances& tolerances) {
  std::vector<BenchRegression> out;
  for (const auto& [name, b] : baseline.counters) {
    const auto it = result.counters.find(name);
    const bool exact = name == "frames" || name == "width" || name == "height";
    const std::string rule = exact ? "equal to the baseline"
                                   : "within " + Percent(tolerances.counters) + " of the baseline";
    if (it == result.counters.end()) {
      out.push_back({"counters." + name, NAN, b, rule + "; the run has no such counter"});
      continue;
    }
    const double v = it->second;
    const bool ok = exact ? v == b : std::abs(v - b) <= tolerances.counters * std::abs(b);
    if (!ok) out.push_back({"counters." + name, v, b, rule});
  }
  for (const auto& [name, b] : baseline.ratios) {
    const auto it = result.ratios.find(name);
    const std::string rule = "at least baseline x (1 - " + Percent(tolerances.ratios) + ")";
    if (it == result.ratios.end()) {
      out.push_back({"ratios." + name, NAN, b, rule + "; the run has no such ratio"});
      continue;
    }
    if (!(it->second >= b * (1 - tolerances.ratios)))
      out.push_back({"ratios." + name, it->second, b, rule});
  }
  return out;
}

std::string FormatBenchTable(const BenchReplay& r, const BenchBaseline* baseline,
                             const BenchTolerances& tolerances) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "superz bench: %s, %dx%d, %d frames, probe path %s\n",
                r.scene.c_str(), r.width, r.height, r.frames, ToString(r.probe_path).c_str());
  out << line;
  std::snprintf(line, sizeof line, "%-28s %12s %12s\n", "time (ms, this machine)", "median", "p99");
  out << line;
  const std::pair<const char*, const Percentiles*> times[] = {{"frame rasterize", &r.rasterize_ms},
                                                              {"frame merge", &r.merge_ms},
                                                              {"frame total", &r.total_ms}};
  for (const auto& [name, p] : times) {
    std::snprintf(line, sizeof line, "%-28s %12.3f %12.3f\n", name, p->median, p->p99);
    out << line;
  }
  std::snprintf(line, sizeof line, "%-28s %12.3f\n%-28s %12.3f\n", "full re-composite",
                r.full_composite_ms, "full re-cast", r.full_recast_ms);
  out << line;

  const std::vector<BenchRegression> regressions =
      baseline ? CompareToBaseline(r, *baseline, tolerances) : std::vector<BenchRegression>{};
  auto status = [&](const std::string& metric) {
    if (!baseline) return "";
    for (const BenchRegression& g : regressions)
      if (g.metric == metric) return "REGRESSION";
    return "ok";
  };
  auto section = [&](const char* title, const std::map<std::string, double>& values,
                     const std::map<std::string, double>* base, const char* prefix) {
    std::snprintf(line, sizeof line, "%-28s %16s %16s  %s\n", title, "value",
                  baseline ? "baseline" : "", "");
    out << line;
    for (const auto& [name, v] : values) {
      char b[32] = "";
      if (base) {
        const auto it = base->find(name);
        if (it != base->end())
          std::snprintf(b, sizeof b, "%.6g", it->second);
        else
          std::snprintf(b, sizeof b, "(none)");
      }
      std::snprintf(line, sizeof line, "%-28s %16.6g %16s  %s\n", name.c_str(), v, b,
                    status(std::string(prefix) + name));
      out << line;
    }
  };
  section("ratio (same run)", r.ratios, baseline ? &baseline->ratios : nullptr, "ratios.");
  section("counter (deterministic)", r.counters, baseline ? &baseline->counters : nullptr,
          "counters.");
  for (const BenchRegression& g : regressions) out << g.ToString() << "\n";
  return out.str();
}

}  // namespace superz
