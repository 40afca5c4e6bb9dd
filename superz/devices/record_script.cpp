#include "superz/devices/record_script.h"

#include <cmath>

#include "superz/base/check.h"
#include "superz/base/text_fields.h"
#include "superz/devices/hand_tremor.h"
#include "superz/devices/virtual_device.h"

namespace superz {

RecordOptions RecordOptions::FromScript(const WaypointScript& script) {
  RecordOptions options;
  options.rate = script.rate;
  options.seed = script.seed;
  options.tremor = script.tremor;
  options.workspace_centre_W = script.workspace_centre_W;
  return options;
}

Trajectory RecordScript(const WaypointScript& script, const DevicePreset& preset,
                        const RecordOptions& options) {
  SUPERZ_CHECK(!script.waypoints.empty(), "a parsed script has waypoints");
  const double ratio = options.haptic_rate / options.rate;
  const long every = std::lround(ratio);
  if (!(options.rate > 0) || every < 1 || std::abs(ratio - double(every)) > 1e-9 * ratio) {
    throw InputError(script.name + ": rate " + FormatNumber9(options.rate) +
                     " Hz does not divide the haptic rate " + FormatNumber9(options.haptic_rate) +
                     " Hz; expected e.g. 1000, 500, 250, 200 or 100");
  }
  VirtualDeviceOptions device_options;
  device_options.preset = preset;
  device_options.workspace_centre_W = options.workspace_centre_W.value_or(script.WorkspaceCentre());
  device_options.hand = options.hand;
  VirtualDevice device(device_options);
  const HandTremor tremor(options.seed, options.tremor);

  const double t0 = script.start_time();
  const double T = 1.0 / options.haptic_rate;
  const long steps = std::lround((script.end_time() - t0) * options.haptic_rate);
  auto hand_at = [&](long k) {
    const double t = t0 + double(k) / options.haptic_rate;
    HandPose pose = script.PoseAt(t);
    pose.p_W += tremor.position(t - t0);
    pose.v_W += tremor.velocity(t - t0);
    return pose;
  };
  const HandPose start = hand_at(0);
  device.PlaceAt(start.p_W, start.R_W);
  device.Open();

  Trajectory trajectory;
  auto record = [&](long k) {
    TrajectorySample s;
    s.t = t0 + double(k / every) / options.rate;
    s.p_WD = device.position();
    s.R_WD = device.rotation();
    trajectory.AddSample(s, false, false);
  };
  record(0);
  for (long k = 0; k < steps; ++k) {
    const HandPose hand = hand_at(k);
    device.SetHandTarget(hand.p_W, hand.R_W, hand.v_W);
    device.CommandForce(Eigen::Vector3d::Zero());
    device.Step(T);
    if ((k + 1) % every == 0) record(k + 1);
  }
  return trajectory;
}

Trajectory RecordScript(const WaypointScript& script) {
  return RecordScript(script, ParseDevicePreset(script.preset), RecordOptions::FromScript(script));
}

}  // namespace superz
