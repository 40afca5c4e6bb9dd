#include "sim/simulation.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "geometry/check.h"
#include "render/image.h"
#include "render/superz_builder.h"
#include "sim/list_statistics.h"
#include "sim/output_image.h"
#include "sim/scene_objects.h"

namespace superz {
namespace {

nlohmann::json ToJson(const Percentiles& p) {
  return {
      {"count", p.count}, {"mean", p.mean}, {"median", p.median}, {"p99", p.p99}, {"max", p.max}};
}

}  // namespace

Simulation::Simulation(const SceneModel& scene)
    : scene_(scene), camera_(scene.description.camera), materials_(RenderMaterials(scene)) {
  BuildOptions options;
  options.progress = StderrProgress();
  SuperZBuilder builder(camera_, scene.description.render, options);
  buffer_ = builder.Build(materials_);
  build_seconds_ = builder.last_stats().seconds;

  frames_ = std::make_unique<FrameRenderer>(camera_, scene.description.render, buffer_,
                                            LooksOf(materials_), SceneGeometry(scene));
  device_ = MakeSceneDevice(scene, &default_duration_);
}

Simulation::~Simulation() = default;

RunSummary Simulation::Run(const RunOptions& options) {
  const SimSettings& sim = scene_.description.sim;
  const double duration = options.duration.value_or(sim.duration.value_or(default_duration_));
  std::filesystem::create_directories(options.out_dir / "frames");
  std::ofstream frames_csv(options.out_dir / "frames.csv");
  std::ofstream haptics_csv(options.out_dir / "haptics.csv");
  if (!frames_csv || !haptics_csv)
    throw InputError(options.out_dir.string() + ": cannot write the run's outputs there");
  frames_csv << "frame,t,rect_x0,rect_y0,rect_x1,rect_y1,pixels,segments,fragments,layers,"
                "rasterize_ms,merge_ms,total_ms\n";
  haptics_csv << "t,x,y,z,superz_inside,superz_material,superz_penetration,volume_inside,"
                 "volume_material,volume_penetration,fx,fy,fz,fx_out,fy_out,fz_out,query_us\n";

  RunSummary summary;
  summary.build_seconds = build_seconds_;
  std::vector<double> total_ms, rasterize_ms, merge_ms, pixels, step_us, penetration_error;

  const double T = 1.0 / sim.haptic_rate;
  const double frame_period = 1.0 / sim.frame_rate;
  const long steps = device_ ? long(std::llround(duration * sim.haptic_rate)) : 0;
  const long num_frames = std::max(1L, long(std::floor(duration / frame_period + 1e-9)) + 1);
  if (device_) device_->Open();
  const HapticStepper stepper(scene_.materials, materials_, camera_, buffer_);

  char line[512];
  long step = 0;
  for (long frame = 0; frame < num_frames; ++frame) {
    const double t_frame = frame * frame_period;
    // Haptic steps up to this frame's time, on the simulated clock.
    for (; device_ && step < steps && step * T < t_frame + 1e-12; ++step) {
      const HapticRecord r = stepper.Step(*device_, step * T, T);
      std::snprintf(
          line, sizeof line,
          "%.6f,%.6f,%.6f,%.6f,%d,%d,%.6f,%d,%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.3f\n", r.t,
          r.p_WT.x(), r.p_WT.y(), r.p_WT.z(), int(r.superz.inside), r.superz.material,
          r.superz.penetration, int(r.volume.inside), r.volume.material, r.volume.penetration,
          r.f_W.x(), r.f_W.y(), r.f_W.z(), r.f_out_W.x(), r.f_out_W.y(), r.f_out_W.z(),
          r.query_seconds * 1e6);
      haptics_csv << line;
      step_us.push_back(r.query_seconds * 1e6);
      if (r.superz.inside || r.volume.inside) ++summary.contact_steps;
      if (r.superz.inside != r.volume.inside) ++summary.contact_disagreements;
      if (r.superz.inside && r.volume.inside)
        penetration_error.push_back(std::abs(r.superz.penetration - r.volume.penetration));
    }
    const FrameStats& s = scene_.description.probe
                              ? frames_->RenderFrame(ProbePose(scene_, device_.get()))
                              : frames_->RenderFrame();
    std::snprintf(line, sizeof line, "%ld,%.6f,%d,%d,%d,%d,%zu,%zu,%zu,%d,%.4f,%.4f,%.4f\n", frame,
                  t_frame, s.rect.x0, s.rect.y0, s.rect.x1, s.rect.y1, s.pixels, s.segments,
                  s.fragments, s.layers, s.rasterize_seconds * 1e3, s.merge_seconds * 1e3,
                  s.total_seconds * 1e3);
    frames_csv << line;
    if (frame > 0) {  // the first frame is the full one; the rest are the per-frame path
      total_ms.push_back(s.total_seconds * 1e3);
      rasterize_ms.push_back(s.rasterize_seconds * 1e3);
      merge_ms.push_back(s.merge_seconds * 1e3);
      pixels.push_back(double(s.pixels));
    }
    if (options.write_frames) {
      char name[64];
      std::snprintf(name, sizeof name, "frame_%05ld.png", frame);
      WriteOutputImage(options.out_dir / "frames" / name, frames_->image());
    }
  }
  WriteOutputImage(options.out_dir / "last_frame.png", frames_->image());
  if (device_) {
    summary.device_counters = device_->counters();
    device_->Close();
  }
  summary.frames = std::size_t(num_frames);
  summary.haptic_steps = std::size_t(step);
  summary.frame_total_ms = Summarize(total_ms);
  summary.frame_rasterize_ms = Summarize(rasterize_ms);
  summary.frame_merge_ms = Summarize(merge_ms);
  summary.frame_pixels = Summarize(pixels);
  summary.haptic_step_us = Summarize(step_us);
  summary.penetration_error_mm = Summarize(penetration_error);

  const ListStatistics lists = MeasureLists(buffer_);
  nlohmann::json j;
  j["scene"] = scene_.description.file.string();
  j["image"] = {buffer_.width, buffer_.height};
  j["mode"] = ToString(scene_.description.render.mode);
  j["merge"] = ToString(scene_.description.render.merge);
  j["delta"] = scene_.description.render.delta;
  j["build_seconds"] = summary.build_seconds;
  j["lists"] = {{"segments", lists.segments},
                {"mean_segments_per_covered_pixel", lists.mean_segments},
                {"max_segments", lists.max_segments},
                {"bytes_per_pixel", lists.bytes_per_pixel}};
  j["frames"] = summary.frames;
  j["frame_ms"] = {{"total", ToJson(summary.frame_total_ms)},
                   {"rasterize", ToJson(summary.frame_rasterize_ms)},
                   {"merge", ToJson(summary.frame_merge_ms)}};
  j["frame_pixels"] = ToJson(summary.frame_pixels);
  j["has_geometry"] = frames_->has_geometry();
  j["has_device"] = device_ != nullptr;
  j["haptic_steps"] = summary.haptic_steps;
  j["haptic_step_us"] = ToJson(summary.haptic_step_us);
  j["contact"] = {{"steps", summary.contact_steps},
                  {"disagreements", summary.contact_disagreements},
                  {"penetration_error_mm", ToJson(summary.penetration_error_mm)}};
  const DeviceCounters& c = summary.device_counters;
  j["device_counters"] = {{"steps", c.steps},
                          {"errors", c.errors()},
                          {"clamped_force", c.clamped_force},
                          {"waiting_to_engage", c.waiting_to_engage}};
  std::ofstream(options.out_dir / "summary.json") << j.dump(2) << "\n";
  return summary;
}

}  // namespace superz
