#pragma once
// A simulated haptic device in place of hardware, moved by a virtual hand, so that stiff contact
// pushes back and stability can be tested in closed loop.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "superz/devices/device_dynamics.h"
#include "superz/devices/device_spec.h"
#include "superz/devices/haptic_device.h"

namespace superz {

struct VirtualDeviceOptions {
  DevicePreset preset = TouchPreset();
  /** Centre of the workspace sphere in W (mm); the device starts there at rest. */
  Eigen::Vector3d workspace_centre_W = Eigen::Vector3d::Zero();
  HandParams hand;
  int substeps = 10;
};

/** The mechanism's parameters for these options (preset, centre, hand, substeps). */
DynamicsParams MakeDynamicsParams(const VirtualDeviceOptions& options);

/** HapticDevice whose mechanism is DeviceDynamics with the preset's mass, physical damping and
 * friction, saturation, workspace and encoders. It senses quantised positions only; velocities come
 * from the windowed finite difference, as on hardware. Move it with SetHandTarget (mouse, script or
 * trajectory). */
class VirtualDevice final : public HapticDevice {
 public:
  explicit VirtualDevice(const VirtualDeviceOptions& options = {});
  VirtualDevice(const VirtualDeviceOptions& options, const SafetyLimits& limits);

  /** The hand's target pose (mm, W) and velocity (mm/s) from now on. A NaN/Inf target is the
   * hand model's fault, not a sensed pose: it is ignored (the old target kept) and counted in
   * counters().bad_targets at the next step; the mechanism's pose stays finite, so it is no
   * nan_poses event and forces go on. */
  void SetHandTarget(const Eigen::Vector3d& p_WH,
                     const Eigen::Quaterniond& R_WH = Eigen::Quaterniond::Identity(),
                     const Eigen::Vector3d& v_WH = Eigen::Vector3d::Zero(),
                     std::uint32_t buttons = 0);
  void set_hand_attached(bool attached) { dynamics_.set_hand_attached(attached); }
  /** Moves the device to rest at p_W, R_W (hand target included); open or not. */
  void PlaceAt(const Eigen::Vector3d& p_W, const Eigen::Quaterniond& R_W);

  const DeviceDynamics& dynamics() const { return dynamics_; }

 protected:
  void DoOpen(DeviceState* state) override;
  bool DoStep(double T, const Eigen::Vector3d& f_W, const Eigen::Vector3d& tau_W,
              DeviceState* state, DeviceCounters* counters) override;

 private:
  void Sense(DeviceState* state) const;

  DeviceDynamics dynamics_;
  std::uint64_t pending_bad_targets_ = 0;
};

}  // namespace superz
