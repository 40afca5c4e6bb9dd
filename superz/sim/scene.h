#pragma once
// A scene file (DESIGN.md §12) parsed into a description, then loaded into an immutable model
// holding only what the scene needs.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "superz/devices/trajectory.h"
#include "superz/geometry/mesh.h"
#include "superz/geometry/phantom.h"
#include "superz/geometry/volume.h"
#include "superz/render/camera.h"
#include "superz/render/material.h"
#include "superz/render/render_settings.h"

namespace superz {

/** How a material resists the probe. Units: N/mm, N·s/mm, dimensionless, N. */
struct MaterialHaptics {
  /** A yield force at least this large means the material never yields. */
  static constexpr double kRigidYieldForce = 1e9;  // N

  double stiffness = 0.8;
  double damping = 0.002;
  double friction = 0.3;
  double yield_force = kRigidYieldForce;

  bool rigid() const { return !(yield_force < kRigidYieldForce); }
};

struct SceneMaterial {
  RenderMaterial look;  // field filled by LoadScene
  int label = -1;       // label material: its label; -1 for a transfer-function material
  std::string scalar;   // transfer-function material: the [volume.scalar] it reads
  /** Neither label nor scalar in the scene: the label of the volume file's segment (.seg.nrrd)
   * of this name, set by LoadScene. */
  bool label_from_segment = false;
  bool color_given = false;  // the scene's colour wins over a segment's
  MaterialHaptics haptics;
  /** A phantom's material: its exact signed distance (mm, < 0 inside), the contact ground truth.
   * Empty for file volumes. Set by LoadScene. */
  std::function<double(const Eigen::Vector3d& p_W)> signed_distance;
};

struct VolumeSource {
  std::optional<PhantomSpec> phantom;                    // exactly one of phantom and file
  std::filesystem::path file;                            // label volume, absolute
  std::map<std::string, std::filesystem::path> scalars;  // named scalar volumes, absolute
};

struct ProbeSpec {
  std::string mesh = "probe";       // "probe", "sphere", or a file
  std::filesystem::path mesh_file;  // absolute, when mesh names a file
  ProbeShape shape;                 // mesh = "probe": its radius and length (mm) from the scene
  Eigen::Vector3f color{0.2f, 0.4f, 0.9f};
  double opacity = 1.0;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();  // pose when no device drives it
  int contact_spheres = 16;  // along the shaft, for contact; 1: the tip alone (radii: the mesh's)
};

/** A static polygonal object: a label's surface extracted as a mesh (the paper's skin as
 * polygons, Fig. 17e), or a mesh file. Merged with the volume like the probe. */
struct SurfaceSpec {
  std::string name;
  int label = -1;                   // extract this label's surface (exactly one of label, mesh)
  std::filesystem::path mesh_file;  // absolute
  int target_triangles = 4000;      // decimate an extracted surface to at most this many
  int smoothing_passes = 1;         // of the label's indicator before extraction
  int downsample = 1;               // extract from the smoothed indicator averaged over n³ blocks
  Eigen::Vector3f color{0.9f, 0.7f, 0.6f};
  double opacity = 1.0;
  bool wireframe = false;
};

enum class DeviceKind { kVirtual, kTrajectory, kNull };

struct SceneDevice {
  DeviceKind kind = DeviceKind::kTrajectory;
  std::filesystem::path trajectory;  // absolute
  std::filesystem::path script;      // absolute; waypoints `superz record` drives the hand with
  bool dynamic_replay = false;       // false: kinematic (pose imposed)
  std::string preset = "touch";      // a name ParseDevicePreset accepts
};

struct SimSettings {
  double haptic_rate = 1000.0;     // Hz
  double frame_rate = 60.0;        // Hz
  std::optional<double> duration;  // s; default: the trajectory's length
  /** An injected stall: the haptic step at stall_at (s) is held up stall_duration (s), so a
   * replay can test missed deadlines reproducibly. 0: none. */
  double stall_at = 0;
  double stall_duration = 0;
};

struct SceneDescription {
  std::filesystem::path file;
  VolumeSource volume;
  std::vector<SceneMaterial> materials;
  CameraSpec camera;
  bool camera_given = false;  // false: framed on the volume by LoadScene
  RenderSettings render;
  /** [preview] side_camera: a second view beside the main one in `run`'s preview and contact
   * sheet (its own lists, cast once; the frames stay the main camera's). Same size as camera. */
  std::optional<CameraSpec> side_camera;
  std::optional<ProbeSpec> probe;     // absent (and no surfaces): no geometry, no GL context
  std::vector<SurfaceSpec> surfaces;  // static polygonal objects
  std::optional<SceneDevice> device;  // absent: no haptic loop
  SimSettings sim;
  /** `--set material.NAME.KEY=VALUE` of a scene without [[material]]: its materials come from
   * the volume (a .seg.nrrd's segments, a phantom's or the labels' defaults), so LoadScene
   * applies these to them by name once they exist. */
  std::vector<std::string> material_overrides;
};

/** Parses a scene file; `overrides` are `--set KEY=VALUE` assignments applied first. Throws
 * InputError naming the file, line, column and key for syntax errors, unknown keys, wrong types,
 * bad values and missing files. */
SceneDescription ParseSceneFile(const std::filesystem::path& file,
                                const std::vector<std::string>& overrides = {});
/** The same from text; relative paths resolve against `base_dir`. */
SceneDescription ParseSceneText(const std::string& text, const std::string& file_name,
                                const std::filesystem::path& base_dir,
                                const std::vector<std::string>& overrides = {});

/** What a scene loads; immutable once built. */
struct SceneModel {
  SceneDescription description;
  std::optional<LabelVolume> labels;
  std::map<std::string, std::shared_ptr<const ScalarVolume>> scalars;
  std::vector<SceneMaterial> materials;  // look.field set
  std::optional<Mesh> probe_mesh;        // only with a probe
  std::vector<Mesh> surface_meshes;      // one per description.surfaces
  /** A trajectory device's samples, read once here: a run, its restarts and its stills use
   * these, so that the file may change or go while the program runs. */
  std::optional<Trajectory> trajectory;
  Eigen::AlignedBox3d bounds;  // of the volume, mm
};

SceneModel LoadScene(const SceneDescription& description);

/** The render materials alone, in scene order (their index is the buffer's material id). */
std::vector<RenderMaterial> RenderMaterials(const SceneModel& model);

std::string ToString(DeviceKind kind);

}  // namespace superz
