#pragma once
// One haptic step (DESIGN.md §7-8): device pose → the probe's contact spheres → a proxy on the
// super-z lists for each (punctures leave tunnels the others pass through) → spring-damper forces
// through the virtual coupling and the drag of punctured tissue, summed to force and torque about
// the tip → passivity controller → device. Shared by the run loop and the viewer. Never throws,
// never allocates.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "superz/devices/haptic_device.h"
#include "superz/devices/passivity_controller.h"
#include "superz/render/camera.h"
#include "superz/render/material.h"
#include "superz/render/superz_buffer.h"
#include "superz/sim/contact_spheres.h"
#include "superz/sim/god_object.h"
#include "superz/sim/list_contact.h"
#include "superz/sim/scene.h"

namespace superz {

struct HapticOptions {
  /** Virtual coupling: a material's stiffness is rendered in series with the device's max
   * stiffness, k·k_c/(k + k_c), so the device never renders more than it can hold. */
  bool coupling = true;
  /** The passivity controller acts (off: it only observes). */
  bool passivity_control = true;
  /** Contact spheres along the probe's axis; 0: the scene's [probe] contact_spheres. */
  int contact_spheres = 0;
  /** Live loops: a step whose measured time (plus any injected stall) exceeds T misses its
   * deadline. Replays (false) judge by the injected stall alone and stay bit-reproducible. */
  bool wall_clock_deadlines = false;
};

/** One haptic step's record (haptics.csv). */
struct HapticRecord {
  double t = 0;                                        // s
  Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();      // device tip, mm
  Eigen::Vector3d proxy_WT = Eigen::Vector3d::Zero();  // the tip sphere's proxy, mm
  ProxyContact tip_contact;                            // the tip sphere's proxy contact
  int spheres_in_contact = 0;
  int spheres_inside = 0;                             // in a material they punctured
  int yields = 0;                                     // punctures this step
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();      // force commanded, N
  Eigen::Vector3d drag_W = Eigen::Vector3d::Zero();   // of it, the punctured tissue's drag, N
  Eigen::Vector3d tau_W = Eigen::Vector3d::Zero();    // torque about the tip, N·mm
  Eigen::Vector3d f_out_W = Eigen::Vector3d::Zero();  // force the device output, N
  double passivity_damping = 0;                       // N·s/mm added this step
  bool missed_deadline = false;
  long queries = 0;          // queries of the lists, all spheres (not answers a proxy kept)
  long runs_visited = 0;     // runs those queries looked at
  double query_seconds = 0;  // the proxies' queries and motion
  double step_seconds = 0;   // the whole step
};

/** What the steps of a run add up to. */
struct HapticTotals {
  std::uint64_t yields = 0;
  std::uint64_t steps_over_period = 0;       // measured step time above T
  std::uint64_t steps_over_half_period = 0;  // above T/2
};

class HapticStepper {
 public:
  /** Builds the lists' runs (ends on each material's isosurface) and one proxy per contact sphere
   * of the scene's probe (the tip alone without a probe mesh). All references must outlive the
   * stepper. */
  HapticStepper(const SceneModel& scene, const std::vector<RenderMaterial>& materials,
                const Camera& camera, const SuperZBuffer& buffer, const DeviceSpec& device,
                const HapticOptions& options = {});
  /** The same on runs built already (a SceneRuntime's, shared by every state made from it);
   * `materials` and `buffer` as above. */
  HapticStepper(const SceneModel& scene, std::shared_ptr<const ListContact> contact,
                const std::vector<RenderMaterial>& materials, const SuperZBuffer& buffer,
                const DeviceSpec& device, const HapticOptions& options = {});

  /** Proxies at the device's spheres now (pushed out of any material they start in). */
  void Reset(const HapticDevice& device);

  /** Computes the force at the device's pose, commands it and steps the device by T (s).
   * `stall` (s) is time the step is held up (an injected stall): a step that takes more than T
   * sends zero force for its tick (HapticDevice::MissedDeadline). */
  HapticRecord Step(HapticDevice& device, double t, double T, double stall = 0);

  const ListContact& contact() const { return *contact_; }
  const PassivityController& passivity() const { return passivity_; }
  const HapticTotals& totals() const { return totals_; }
  const std::vector<ContactSphere>& spheres() const { return spheres_; }
  const PunctureHoles& holes() const { return holes_; }
  const std::vector<GodObject>& proxies() const { return proxies_; }  // (num spheres)
  /** Materials whose stiffness is above the device's max stiffness; each is also reported once
   * through the warning channel (base/warnings.h). */
  const std::vector<std::string>& stiffness_warnings() const { return stiffness_warnings_; }

 private:
  std::shared_ptr<const ListContact> contact_;  // the runs, built once
  HapticOptions options_;
  DeviceSpec device_;
  std::vector<ProxyMaterial> proxy_materials_;  // (num_materials) rendered stiffness
  std::vector<double> damping_;                 // (num_materials) N·s/mm, capped
  std::vector<ContactSphere> spheres_;
  PunctureHoles holes_;                          // shared by the proxies
  std::vector<GodObject> proxies_;               // (num spheres)
  std::vector<Eigen::Vector3d> previous_proxy_;  // (num spheres) mm, last step's
  std::vector<double> drag_;                     // (num spheres) N·s/mm, this step's
  PassivityController passivity_;
  HapticTotals totals_;
  std::vector<std::string> stiffness_warnings_;
  bool started_ = false;
};

}  // namespace superz
