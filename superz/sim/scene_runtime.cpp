#include "superz/sim/scene_runtime.h"

#include "superz/base/check.h"
#include "superz/devices/trajectory_player.h"
#include "superz/devices/virtual_device.h"

namespace superz {
namespace {

// Where the probe is when no device moves it: at its trajectory's first pose when the scene
// replays one (so that a still shows it where the run starts), else at the scene's pose.
Eigen::Isometry3d RestProbePose(const SceneModel& scene) {
  if (scene.trajectory && !scene.trajectory->empty()) {
    const TrajectorySample first = scene.trajectory->StoredSample(0);
    Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
    X_WP.linear() = first.R_WD.normalized().toRotationMatrix();
    X_WP.translation() = first.p_WD;
    return X_WP;
  }
  return scene.description.probe ? scene.description.probe->X_WP : Eigen::Isometry3d::Identity();
}

std::vector<MeshObject> SceneObjects(const SceneModel& scene, const Eigen::Isometry3d& X_WP) {
  std::vector<MeshObject> objects;
  if (const auto& probe = scene.description.probe) {
    MeshObject o;
    o.name = "probe";
    o.mesh = std::make_shared<const Mesh>(*scene.probe_mesh);
    o.material.color = probe->color;
    o.material.opacity = probe->opacity;
    o.moving = true;
    o.X_WB = X_WP;
    objects.push_back(std::move(o));
  }
  for (std::size_t i = 0; i < scene.description.surfaces.size(); ++i) {
    const SurfaceSpec& surface = scene.description.surfaces[i];
    MeshObject o;
    o.name = surface.name;
    o.mesh = std::make_shared<const Mesh>(scene.surface_meshes[i]);
    o.material.color = surface.color;
    o.material.opacity = surface.opacity;
    o.material.wireframe = surface.wireframe;
    o.moving = false;
    objects.push_back(std::move(o));
  }
  return objects;
}

}  // namespace

SceneRuntime::SceneRuntime(const SceneModel& scene, const RuntimeOptions& options)
    : scene_(&scene),
      camera_(scene.description.camera),
      settings_(options.settings.value_or(scene.description.render)),
      materials_(RenderMaterials(scene)),
      looks_(LooksOf(materials_)),
      rest_pose_(RestProbePose(scene)),
      objects_(SceneObjects(scene, rest_pose_)) {
  SuperZBuilder builder(camera_, settings_, options.build);
  buffer_ = builder.Build(materials_);
  build_stats_ = builder.last_stats();
  const bool haptics = options.haptics == RuntimeHaptics::kAlways ||
                       (options.haptics == RuntimeHaptics::kAsScene && scene.description.device);
  if (haptics) contact_ = std::make_shared<const ListContact>(buffer_, camera_, materials_);
}

std::unique_ptr<HapticDevice> SceneRuntime::MakeDevice(double* duration) const {
  if (duration) *duration = 0;
  const auto& d = scene_->description.device;
  if (!d || !contact_) return nullptr;
  VirtualDeviceOptions device;
  device.preset = ParseDevicePreset(d->preset);
  device.workspace_centre_W = scene_->bounds.center();
  switch (d->kind) {
    case DeviceKind::kTrajectory: {
      SUPERZ_CHECK(scene_->trajectory.has_value(), "a trajectory device's scene has its samples");
      Trajectory trajectory = *scene_->trajectory;
      if (duration) *duration = trajectory.duration();
      PlayerOptions options;
      options.mode = d->dynamic_replay ? ReplayMode::kDynamic : ReplayMode::kKinematic;
      options.device = device;
      return std::make_unique<TrajectoryPlayer>(std::move(trajectory), options);
    }
    case DeviceKind::kVirtual:
      return std::make_unique<VirtualDevice>(device);
    case DeviceKind::kNull:
      return std::make_unique<NullDevice>();
  }
  return nullptr;
}

Eigen::Isometry3d SceneRuntime::ProbePose(const HapticDevice* device) const {
  if (!device) return rest_pose_;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.linear() = device->rotation().normalized().toRotationMatrix();
  X_WP.translation() = device->position();
  return X_WP;
}

}  // namespace superz
