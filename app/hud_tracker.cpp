#include "app/hud_tracker.h"

namespace superz {

void HudTracker::HapticStep(const HapticRecord& record) {
  has_step_ = true;
  last_ = record;
  if (record.yields > 0) last_yield_t_ = record.t;
}

FrameHud HudTracker::Frame(double t, const Eigen::Vector3d& tip_W, const DeviceCounters* counters) {
  if (counters && counters->saturated > saturated_seen_) {
    saturated_seen_ = counters->saturated;
    last_saturation_t_ = t;
  }
  FrameHud hud;
  hud.t = t;
  hud.has_device = counters != nullptr;
  hud.tip_W = tip_W;
  if (has_step_) {
    hud.force_W = last_.f_out_W;
    const ProxyContact& c = last_.tip_contact;
    if (c.in_contact && c.material >= 0 && c.material < int(materials_.size()))
      hud.contact = materials_[std::size_t(c.material)].name;
    hud.spheres_in_contact = last_.spheres_in_contact;
    hud.spheres_inside = last_.spheres_inside;
  }
  hud.yielded = t - last_yield_t_ < kHudEventHold;
  hud.saturated = t - last_saturation_t_ < kHudEventHold;
  return hud;
}

void HudTracker::Reset() {
  has_step_ = false;
  last_ = {};
  last_yield_t_ = last_saturation_t_ = -1e300;
  saturated_seen_ = 0;
}

}  // namespace superz
