#include "superz/sim/run_outputs.h"

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "superz/base/check.h"
#include "superz/render/list_statistics.h"
#include "superz/render/output_image.h"
#include "superz/sim/sim_state.h"

namespace superz {
namespace {

// How far around the tip the logged list query looks (mm).
constexpr double kTipReach = 5.0;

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

RunOutputs::RunOutputs(const SceneRuntime& runtime, const std::filesystem::path& out_dir,
                       bool write_frames)
    : runtime_(runtime),
      out_dir_(out_dir),
      write_frames_(write_frames),
      truth_(runtime.scene()),
      every_material_(runtime.materials().size(), 1) {
  std::error_code error;
  std::filesystem::create_directories(write_frames ? out_dir / "frames" : out_dir, error);
  if (error)
    throw InputError(out_dir.string() + ": cannot create the run's folder (" + error.message() +
                     ")");
  frames_csv_.emplace(out_dir / "frames.csv");
  haptics_csv_.emplace(out_dir / "haptics.csv");
  frames_csv_->Write(
      "frame,t,rect_x0,rect_y0,rect_x1,rect_y1,pixels,segments,fragments,layers,"
      "rasterize_ms,merge_ms,total_ms\n");
  haptics_csv_->Write(
      "t,x,y,z,proxy_x,proxy_y,proxy_z,contact,material,penetration,nx,ny,nz,planes,"
      "sticking,spheres_in_contact,spheres_inside,yields,list_material,list_distance,"
      "list_kind,"
      "true_distance,depth_error,normal_error_deg,"
      "fx,fy,fz,tx,ty,tz,fx_out,fy_out,fz_out,passivity_damping,missed_deadline,"
      "queries,runs_visited,list_us,truth_us,query_us,step_us\n");
}

void RunOutputs::AddHapticStep(const HapticRecord& r, const ListContact& contact) {
  const ProxyContact& c = r.tip_contact;
  const auto list_start = Clock::now();
  const ListSurface tip = contact.Nearest(r.p_WT, kTipReach, every_material_);
  const auto truth_start = Clock::now();
  const ContactError e = truth_.Compare(tip, r.p_WT, kTipReach);
  const auto truth_end = Clock::now();
  const double list_seconds = Seconds(truth_start - list_start);
  const double truth_seconds = Seconds(truth_end - truth_start);
  errors_.Add(tip, e, list_seconds, truth_seconds);
  char error_fields[96] = ",,";  // empty where there is no truth to compare with
  if (e.valid)
    std::snprintf(error_fields, sizeof error_fields, "%.6f,%.6f,%.4f", e.true_distance,
                  e.depth_error, e.normal_error_deg);
  char line[1024];
  std::snprintf(
      line, sizeof line,
      "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%d,%d,%.6f,%.6f,%.6f,%.6f,%d,%d,%d,%d,%d,%d,"
      "%.6f,%s,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6g,%d,%ld,%ld,%.3f,%.3f,"
      "%.3f,%.3f\n",
      r.t, r.p_WT.x(), r.p_WT.y(), r.p_WT.z(), r.proxy_WT.x(), r.proxy_WT.y(), r.proxy_WT.z(),
      int(c.in_contact), c.material, c.penetration, c.normal_W.x(), c.normal_W.y(), c.normal_W.z(),
      c.planes, int(c.sticking), r.spheres_in_contact, r.spheres_inside, r.yields, tip.material,
      tip.found() ? tip.distance : 0.0, ToString(tip.kind), error_fields, r.f_W.x(), r.f_W.y(),
      r.f_W.z(), r.tau_W.x(), r.tau_W.y(), r.tau_W.z(), r.f_out_W.x(), r.f_out_W.y(), r.f_out_W.z(),
      r.passivity_damping, int(r.missed_deadline), r.queries, r.runs_visited, list_seconds * 1e6,
      truth_seconds * 1e6, r.query_seconds * 1e6, r.step_seconds * 1e6);
  haptics_csv_->Write(line);
  step_us_.push_back(r.step_seconds * 1e6);
  query_us_.push_back(r.query_seconds * 1e6);
  if (r.spheres_in_contact > 0) ++contact_steps_;
  ++haptic_steps_;
}

void RunOutputs::AddFrame(long frame, double t, const FrameStats& s, const Image& image) {
  char line[256];
  std::snprintf(line, sizeof line, "%ld,%.6f,%d,%d,%d,%d,%zu,%zu,%zu,%d,%.4f,%.4f,%.4f\n", frame, t,
                s.rect.x0, s.rect.y0, s.rect.x1, s.rect.y1, s.pixels, s.segments, s.fragments,
                s.layers, s.rasterize_seconds * 1e3, s.merge_seconds * 1e3, s.total_seconds * 1e3);
  frames_csv_->Write(line);
  if (frame > 0) {  // the first frame is the full one; the rest are the per-frame path
    total_ms_.push_back(s.total_seconds * 1e3);
    rasterize_ms_.push_back(s.rasterize_seconds * 1e3);
    merge_ms_.push_back(s.merge_seconds * 1e3);
    pixels_.push_back(double(s.pixels));
  }
  if (write_frames_) {
    char name[64];
    std::snprintf(name, sizeof name, "frame_%05ld.png", frame);
    WriteOutputImage(out_dir_ / "frames" / name, image);
  }
  ++frames_;
}

RunSummary RunOutputs::Finish(const SimState& state, bool complete, std::size_t frames_planned) {
  frames_csv_->Commit();
  haptics_csv_->Commit();
  WriteOutputImage(out_dir_ / "last_frame.png", state.frame_renderer().image());
  RunSummary summary;
  summary.build_seconds = runtime_.build_stats().seconds;
  summary.complete = complete;
  summary.frames = frames_;
  summary.frames_planned = frames_planned;
  summary.haptic_steps = haptic_steps_;
  summary.contact_steps = contact_steps_;
  summary.frame_total_ms = Summarize(total_ms_);
  summary.frame_rasterize_ms = Summarize(rasterize_ms_);
  summary.frame_merge_ms = Summarize(merge_ms_);
  summary.frame_pixels = Summarize(pixels_);
  summary.haptic_step_us = Summarize(step_us_);
  summary.haptic_query_us = Summarize(query_us_);
  if (const HapticDevice* device = state.device()) summary.device_counters = device->counters();
  const HapticStepper* stepper = state.stepper();
  if (stepper) {
    summary.haptics = stepper->totals();
    summary.passivity_min_energy = stepper->passivity().min_energy();
    summary.passivity_acted_steps = stepper->passivity().acted_steps();
  }

  const SceneDescription& scene = runtime_.scene().description;
  const RenderSettings& settings = runtime_.settings();
  const SuperZBuffer& buffer = runtime_.buffer();
  const ListStatistics lists = MeasureLists(buffer);
  nlohmann::json j;
  j["scene"] = scene.file.string();
  j["image"] = {buffer.width, buffer.height};
  j["mode"] = ToString(settings.mode);
  j["merge"] = ToString(settings.merge);
  j["delta"] = settings.delta;
  j["build_seconds"] = summary.build_seconds;
  j["lists"] = {{"segments", lists.segments},
                {"mean_segments_per_covered_pixel", lists.mean_segments},
                {"max_segments", lists.max_segments},
                {"bytes_per_pixel", lists.bytes_per_pixel}};
  j["complete"] = summary.complete;
  j["frames"] = summary.frames;  // frames.csv rows, frames/frame_00000.png onwards
  j["frames_planned"] = summary.frames_planned;
  j["frame_ms"] = {{"total", ToJson(summary.frame_total_ms)},
                   {"rasterize", ToJson(summary.frame_rasterize_ms)},
                   {"merge", ToJson(summary.frame_merge_ms)}};
  j["frame_pixels"] = ToJson(summary.frame_pixels);
  j["has_geometry"] = state.frame_renderer().has_geometry();
  j["has_device"] = state.device() != nullptr;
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
  j["ground_truth"] = GroundTruthJson(truth_, errors_, runtime_.materials().size());
  nlohmann::json counters;
  summary.device_counters.ForEach(
      [&](const char* name, std::uint64_t value) { counters[name] = value; });
  counters["errors"] = summary.device_counters.errors();
  j["device_counters"] = counters;
  summary.warnings = WarningCounts();
  nlohmann::json warnings = nlohmann::json::array();
  for (const WarningCount& w : summary.warnings)
    warnings.push_back({{"key", w.key}, {"message", w.first_message}, {"count", w.count}});
  j["warnings"] = warnings;
  WriteFileAtomically(out_dir_ / "summary.json", j.dump(2) + "\n");
  return summary;
}

}  // namespace superz
