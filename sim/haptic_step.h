#pragma once
// One haptic step (DESIGN.md §7-8): device pose → probe tip → contact queries on the super-z lists
// and on the volume → force → device. Shared by the run loop and the viewer. Never throws, never
// allocates; a bad force is zeroed.

#include <Eigen/Core>
#include <vector>

#include "devices/haptic_device.h"
#include "render/camera.h"
#include "render/material.h"
#include "render/superz_buffer.h"
#include "sim/contact_query.h"
#include "sim/scene.h"

namespace superz {

/** One haptic step's record (haptics.csv). */
struct HapticRecord {
  double t = 0;                                       // s
  Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();     // probe tip, mm
  Contact superz;                                     // the 2.5-D query
  Contact volume;                                     // the 3-D ground truth
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();      // force commanded, N
  Eigen::Vector3d f_out_W = Eigen::Vector3d::Zero();  // force the device output, N
  double query_seconds = 0;                           // both queries and the force
};

/** A penalty force k·penetration·n out of the material the super-z query found (k the material's
 * stiffness), clamped to max_force (N, 0: no clamp); zero when not in contact or not finite.
 * The stand-in until the proxy (god-object) force model lands. */
Eigen::Vector3d PenaltyForce(const Contact& contact, const std::vector<SceneMaterial>& materials,
                             double max_force);

class HapticStepper {
 public:
  /** All references must outlive the stepper. */
  HapticStepper(const std::vector<SceneMaterial>& scene_materials,
                const std::vector<RenderMaterial>& materials, const Camera& camera,
                const SuperZBuffer& buffer);

  /** Queries at the device's tip, commands the force and steps the device by T (s). */
  HapticRecord Step(HapticDevice& device, double t, double T) const;

 private:
  const std::vector<SceneMaterial>& scene_materials_;
  const std::vector<RenderMaterial>& materials_;
  const Camera& camera_;
  const SuperZBuffer& buffer_;
};

}  // namespace superz
