#pragma once
// What a loaded scene turns into at run time, shared by the loop, the viewer and the benchmark.

#include <memory>
#include <vector>

#include "superz/devices/haptic_device.h"
#include "superz/render/mesh_object.h"
#include "superz/sim/scene.h"

namespace superz {

/** The scene's polygonal objects: the probe first (moving, at its scene pose until a device moves
 * it) when the scene has one, then the static [[surface]] models. None: no GL context is made. */
std::vector<MeshObject> SceneGeometry(const SceneModel& scene);

/** The scene's device, or null when it has none (no haptic loop). A trajectory device replays its
 * file (kinematic or dynamic); `duration` (s), when given, receives the trajectory's length (0 for
 * other devices). The virtual device's workspace is centred on the volume. */
std::unique_ptr<HapticDevice> MakeSceneDevice(const SceneModel& scene, double* duration = nullptr);

/** The probe pose X_WP: the device's pose (its tip frame is the probe frame) when there is a
 * device, else the scene's probe pose, else identity. */
Eigen::Isometry3d ProbePose(const SceneModel& scene, const HapticDevice* device);

}  // namespace superz
