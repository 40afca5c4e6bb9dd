#include "superz/devices/virtual_device.h"

namespace superz {
DynamicsParams MakeDynamicsParams(const VirtualDeviceOptions& options) {
  DynamicsParams params = DynamicsParams::FromPreset(options.preset, options.workspace_centre_W);
  params.hand = options.hand;
  params.substeps = options.substeps;
  return params;
}

VirtualDevice::VirtualDevice(const VirtualDeviceOptions& options)
    : VirtualDevice(options, SafetyLimits::FromPreset(options.preset)) {}

VirtualDevice::VirtualDevice(const VirtualDeviceOptions& options, const SafetyLimits& limits)
    : HapticDevice(options.preset.spec, limits), dynamics_(MakeDynamicsParams(options)) {
  Sense(&mutable_state());
}

void VirtualDevice::SetHandTarget(const Eigen::Vector3d& p_WH, const Eigen::Quaterniond& R_WH,
                                  const Eigen::Vector3d& v_WH, std::uint32_t buttons) {
  if (!dynamics_.SetHandTarget(p_WH, R_WH, v_WH, buttons)) ++pending_bad_targets_;
}

void VirtualDevice::PlaceAt(const Eigen::Vector3d& p_W, const Eigen::Quaterniond& R_W) {
  dynamics_.Reset(p_W, R_W.normalized());
  Sense(&mutable_state());
  ResetVelocityWindow();
}

void VirtualDevice::Sense(DeviceState* state) const {
  state->p_WD = dynamics_.sensed_position();
  state->R_WD = dynamics_.rotation();
  state->buttons = dynamics_.buttons();
}

void VirtualDevice::DoOpen(DeviceState* state) { Sense(state); }

bool VirtualDevice::DoStep(double T, const Eigen::Vector3d& f_W, const Eigen::Vector3d&,
                           DeviceState* state, DeviceCounters* counters) {
  counters->bad_targets += pending_bad_targets_;
  pending_bad_targets_ = 0;
  dynamics_.Step(T, f_W, counters);
  Sense(state);
  return false;
}

}  // namespace superz
