#pragma once
// What a loaded scene builds once at run time, and what changes as it runs: MuJoCo's model/data
// split. A SceneRuntime is built from the immutable SceneModel and is immutable itself (camera,
// render materials and their looks, the super-z buffer of the one cast, the scene's polygonal
// objects, the lists' contact runs); a SimState made from it holds everything a run changes (the
// frame renderer's image, the device, the proxies, the clocks). One runtime may serve several
// states; neither a new state nor SimState::Restart casts again.
//
//   const SceneRuntime runtime(scene, {.build = {.progress = CastProgress()}});
//   SimState state(runtime);
//   for (double t = 0; t < 1; t += 1.0 / 60) {
//     state.StepHapticsUntil(t, [](const HapticRecord& r) { use(r.f_out_W); });
//     show(state.RenderFrame().pixels, state.frame_renderer().image());
//   }
//
// Only what the scene has is built: without a device, no contact runs and no haptic loop;
// without geometry, no GL context.

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <vector>

#include "superz/devices/haptic_device.h"
#include "superz/render/camera.h"
#include "superz/render/material_look.h"
#include "superz/render/mesh_object.h"
#include "superz/render/superz_buffer.h"
#include "superz/render/superz_builder.h"
#include "superz/sim/list_contact.h"
#include "superz/sim/scene.h"

namespace superz {

/** Whether a runtime builds the lists' contact runs, which every haptic loop needs. */
enum class RuntimeHaptics {
  kAsScene,  // when the scene has a [device]
  kNone,     // never: states have no device (a still render, a report)
  kAlways,   // always: a program bringing its own device (SimState's device constructor)
};

struct RuntimeOptions {
  BuildOptions build;  // threads and progress of the one cast
  /** Render settings instead of the scene's (other δ or criteria over the same scene). */
  std::optional<RenderSettings> settings;
  RuntimeHaptics haptics = RuntimeHaptics::kAsScene;
};

class SceneRuntime {
 public:
  /** Casts the lists once; builds the contact runs as options.haptics says. `scene` must
   * outlive the runtime. */
  explicit SceneRuntime(const SceneModel& scene, const RuntimeOptions& options = {});

  const SceneModel& scene() const { return *scene_; }
  const Camera& camera() const { return camera_; }
  const RenderSettings& settings() const { return settings_; }
  /** In scene order: a material's index is its id in the buffer. */
  const std::vector<RenderMaterial>& materials() const { return materials_; }
  const std::vector<MaterialLook>& looks() const { return looks_; }
  const SuperZBuffer& buffer() const { return buffer_; }
  const BuildStats& build_stats() const { return build_stats_; }
  /** The polygonal objects: the probe first (moving, at ProbePose(nullptr)) when the scene has one,
   * then the static [[surface]] models. None: no GL context is made. */
  const std::vector<MeshObject>& objects() const { return objects_; }
  /** The lists' contact runs (ends on each material's isosurface); null without haptics. */
  const std::shared_ptr<const ListContact>& contact() const { return contact_; }
  bool has_haptics() const { return contact_ != nullptr; }

  /** A new device of the scene's kind (null without haptics or without a [device]). A
   * trajectory device replays its
   * file; `duration` (s), when given, receives the trajectory's length (0 for other devices).
   * The virtual device's workspace is centred on the volume. */
  std::unique_ptr<HapticDevice> MakeDevice(double* duration = nullptr) const;
  /** The probe pose X_WP: the device's pose (its tip frame is the probe frame) when there is a
   * device; without one, the first pose of the scene's trajectory when it replays one (a still
   * shows the probe where the run starts), else the scene's probe pose, else identity. */
  Eigen::Isometry3d ProbePose(const HapticDevice* device) const;

 private:
  const SceneModel* scene_;
  Camera camera_;
  RenderSettings settings_;
  std::vector<RenderMaterial> materials_;
  std::vector<MaterialLook> looks_;
  SuperZBuffer buffer_;
  BuildStats build_stats_;
  Eigen::Isometry3d rest_pose_;  // ProbePose without a device
  std::vector<MeshObject> objects_;
  std::shared_ptr<const ListContact> contact_;
};

}  // namespace superz
