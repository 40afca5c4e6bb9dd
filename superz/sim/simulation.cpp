#include "superz/sim/simulation.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "superz/base/check.h"
#include "superz/render/image.h"
#include "superz/render/superz_builder.h"
#include "superz/sim/contact_ground_truth.h"
#include "superz/sim/list_statistics.h"
#include "superz/sim/output_image.h"
#include "superz/sim/scene_objects.h"

namespace superz {
namespace {

nlohmann::json ToJson(const Percentiles& p) {
  return {
      {"count", p.count}, {"mean", p.mean}, {"median", p.median}, {"p99", p.p99}, {"max", p.max}};
}

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// The list query at the tip against the ground truth: errors overall and per surface kind, and
// the cost of each side.
nlohmann::json GroundTruthJson(const ContactGroundTruth& truth, const ContactErrorLog& errors,
                               std::size_t num_materials) {
  nlohmann::json j;
  nlohmann::json sources;
  for (std::size_t m = 0; m < num_materials; ++m) sources.push_back(truth.source(int(m)));
  j["sources"] = sources;
  j["queries"] = errors.count();
  j["depth_error_mm"] = ToJson(errors.DepthError());
  j["normal_error_deg"] = ToJson(errors.NormalError());
  for (SurfaceKind kind : {SurfaceKind::kFront, SurfaceKind::kBack, SurfaceKind::kSide})
    j["by_kind"][ToString(kind)] = {{"depth_error_mm", ToJson(errors.DepthError(kind))},
                                    {"normal_error_deg", ToJson(errors.NormalError(kind))}};
  j["list_query_us"] = ToJson(errors.ListMicroseconds());
  j["truth_us"] = ToJson(errors.TruthMicroseconds());
  return j;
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
  haptics_csv << "t,x,y,z,proxy_x,proxy_y,proxy_z,contact,material,penetration,nx,ny,nz,planes,"
                 "sticking,spheres_in_contact,spheres_inside,yields,list_material,list_distance,"
                 "list_kind,"
                 "true_distance,depth_error,normal_error_deg,"
                 "fx,fy,fz,tx,ty,tz,fx_out,fy_out,fz_out,passivity_damping,missed_deadline,"
                 "queries,runs_visited,list_us,truth_us,query_us,step_us\n";

  RunSummary summary;
  summary.build_seconds = build_seconds_;
  std::vector<double> total_ms, rasterize_ms, merge_ms, pixels, step_us, query_us;

  const double T = 1.0 / sim.haptic_rate;
  const double frame_period = 1.0 / sim.frame_rate;
  const long steps = device_ ? long(std::llround(duration * sim.haptic_rate)) : 0;
  const long num_frames = std::max(1L, long(std::floor(duration / frame_period + 1e-9)) + 1);
  if (device_) device_->Open();
  std::unique_ptr<HapticStepper> stepper;
  if (device_) {
    stepper =
        std::make_unique<HapticStepper>(scene_, materials_, camera_, buffer_, device_->spec());
    stepper->Reset(*device_);
  }
  // The lists' own answer at the tip, for the log: every material, 5 mm around, against the
  // ground truth, both off the haptic clock.
  const std::vector<std::uint8_t> every_material(materials_.size(), 1);
  constexpr double kTipReach = 5.0;  // mm
  const ContactGroundTruth truth(scene_);
  ContactErrorLog errors;
  const long stall_step = sim.stall_duration > 0 ? long(std::llround(sim.stall_at / T)) : -1;
  const long stall_ticks = long(std::ceil(sim.stall_duration / T - 1e-9));

  char line[1024];
  long step = 0;
  for (long frame = 0; frame < num_frames; ++frame) {
    const double t_frame = frame * frame_period;
    // Haptic steps up to this frame's time, on the simulated clock.
    for (; device_ && step < steps && step * T < t_frame + 1e-12; ++step) {
      // A stall holds up every step until it is over (a 3 ms stall misses three 1 ms ticks).
      const long held = step - stall_step;
      const double stall =
          stall_step >= 0 && held >= 0 && held < stall_ticks ? double(stall_ticks - held) * T : 0.0;
      const HapticRecord r = stepper->Step(*device_, step * T, T, stall);
      const ProxyContact& c = r.tip_contact;
      const auto list_start = Clock::now();
      const ListSurface tip = stepper->contact().Nearest(r.p_WT, kTipReach, every_material);
      const auto truth_start = Clock::now();
      const ContactError e = truth.Compare(tip, r.p_WT, kTipReach);
      const auto truth_end = Clock::now();
      const double list_seconds = Seconds(truth_start - list_start);
      const double truth_seconds = Seconds(truth_end - truth_start);
      errors.Add(tip, e, list_seconds, truth_seconds);
      char error_fields[96] = ",,";  // empty where there is no truth to compare with
      if (e.valid)
        std::snprintf(error_fields, sizeof error_fields, "%.6f,%.6f,%.4f", e.true_distance,
                      e.depth_error, e.normal_error_deg);
      std::snprintf(
          line, sizeof line,
          "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%d,%d,%.6f,%.6f,%.6f,%.6f,%d,%d,%d,%d,%d,%d,"
          "%.6f,%s,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6g,%d,%ld,%ld,%.3f,%.3f,"
          "%.3f,%.3f\n",
          r.t, r.p_WT.x(), r.p_WT.y(), r.p_WT.z(), r.proxy_WT.x(), r.proxy_WT.y(), r.proxy_WT.z(),
          int(c.in_contact), c.material, c.penetration, c.normal_W.x(), c.normal_W.y(),
          c.normal_W.z(), c.planes, int(c.sticking), r.spheres_in_contact, r.spheres_inside,
          r.yields, tip.material, tip.found() ? tip.distance : 0.0, ToString(tip.kind),
          error_fields, r.f_W.x(), r.f_W.y(), r.f_W.z(), r.tau_W.x(), r.tau_W.y(), r.tau_W.z(),
          r.f_out_W.x(), r.f_out_W.y(), r.f_out_W.z(), r.passivity_damping, int(r.missed_deadline),
          r.queries, r.runs_visited, list_seconds * 1e6, truth_seconds * 1e6, r.query_seconds * 1e6,
          r.step_seconds * 1e6);
      haptics_csv << line;
      step_us.push_back(r.step_seconds * 1e6);
      query_us.push_back(r.query_seconds * 1e6);
      if (r.spheres_in_contact > 0) ++summary.contact_steps;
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
  summary.haptic_query_us = Summarize(query_us);
  if (stepper) {
    summary.haptics = stepper->totals();
    summary.passivity_min_energy = stepper->passivity().min_energy();
    summary.passivity_acted_steps = stepper->passivity().acted_steps();
  }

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
  j["haptic_query_us"] = ToJson(summary.haptic_query_us);
  j["contact"] = {{"steps", summary.contact_steps},
                  {"yields", summary.haptics.yields},
                  {"spheres", stepper ? stepper->spheres().size() : 0}};
  j["passivity"] = {{"min_energy_nmm", summary.passivity_min_energy},
                    {"controller_acted_steps", summary.passivity_acted_steps}};
  j["haptic_timing"] = {{"steps_over_period", summary.haptics.steps_over_period},
                        {"steps_over_half_period", summary.haptics.steps_over_half_period}};
  j["ground_truth"] = GroundTruthJson(truth, errors, materials_.size());
  nlohmann::json counters;
  summary.device_counters.ForEach(
      [&](const char* name, std::uint64_t value) { counters[name] = value; });
  counters["errors"] = summary.device_counters.errors();
  j["device_counters"] = counters;
  std::ofstream(options.out_dir / "summary.json") << j.dump(2) << "\n";
  return summary;
}

}  // namespace superz
