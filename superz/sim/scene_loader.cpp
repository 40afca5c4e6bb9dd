#include <array>
#include <memory>
#include <set>
#include <string>
#include <string_view>

#include "superz/base/check.h"
#include "superz/base/progress_line.h"
#include "superz/devices/trajectory_io.h"
#include "superz/geometry/surface_extraction.h"
#include "superz/geometry/volume_io.h"
#include "superz/sim/internal/material_overrides.h"
#include "superz/sim/scene.h"

namespace superz {
namespace {

// Distinct default colours for materials a scene does not describe.
constexpr std::array<std::array<float, 3>, 8> kPalette{{{0.95f, 0.92f, 0.84f},
                                                        {0.85f, 0.35f, 0.30f},
                                                        {0.40f, 0.75f, 0.45f},
                                                        {0.35f, 0.55f, 0.90f},
                                                        {0.95f, 0.80f, 0.30f},
                                                        {0.70f, 0.45f, 0.85f},
                                                        {0.30f, 0.80f, 0.80f},
                                                        {0.90f, 0.60f, 0.55f}}};

SceneMaterial DefaultMaterial(const std::string& name, int label, std::size_t index) {
  SceneMaterial m;
  m.look.name = name;
  m.label = label;
  const auto& c = kPalette[index % kPalette.size()];
  m.look.color = {c[0], c[1], c[2]};
  m.look.opacity = 0.5;
  return m;
}

CameraSpec FrameVolume(CameraSpec camera, const Eigen::AlignedBox3d& box) {
  // Look along +y at the volume's centre, the image wide enough to hold it.
  const Eigen::Vector3d centre = box.center(), extent = box.sizes();
  camera.at = centre;
  camera.from = centre - Eigen::Vector3d(0, extent.y() + 2 * extent.norm(), 0);
  camera.up = Eigen::Vector3d::UnitZ();
  const double aspect = double(camera.width) / double(camera.height);
  camera.view_width = 1.1 * std::max(extent.x(), extent.z() * aspect);
  camera.far = 4 * extent.norm() + 2 * extent.y();
  return camera;
}

const VolumeSegment* FindSegment(const std::vector<VolumeSegment>& segments,
                                 const SceneMaterial& m) {
  for (const VolumeSegment& s : segments)
    if (m.label_from_segment ? s.name == m.look.name : int(s.label) == m.label) return &s;
  return nullptr;
}

// A segmentation's colours (3D Slicer's .seg.nrrd) for the materials of its labels, and a label
// for a scene material that names a segment instead; the scene's own colour wins over the file's.
void ApplySegments(const std::filesystem::path& file, const std::vector<VolumeSegment>& segments,
                   std::vector<SceneMaterial>& materials) {
  for (SceneMaterial& m : materials) {
    if (m.label < 0 && !m.label_from_segment) continue;  // a transfer-function material
    const VolumeSegment* s = FindSegment(segments, m);
    if (m.label_from_segment) {
      if (!s) {
        std::string names;
        for (const VolumeSegment& t : segments)
          if (!t.name.empty()) names += (names.empty() ? "'" : ", '") + t.name + "'";
        throw InputError(
            file.string() + ": material '" + m.look.name +
            "' has no label and names no segment of this file (" +
            (names.empty() ? std::string("it has no named segments") : "its segments: " + names) +
            "); give it a label or a segment's name");
      }
      m.label = s->label;
    }
    if (s && s->color && !m.color_given) m.look.color = *s->color;
  }
}

}  // namespace

SceneModel LoadScene(const SceneDescription& description) {
  SceneModel model;
  model.description = description;
  model.materials = description.materials;
  const VolumeSource& source = description.volume;

  if (source.phantom) {
    Phantom phantom = MakePhantom(*source.phantom);
    model.bounds = phantom.labels.geometry().Bounds();
    if (model.materials.empty())
      for (std::size_t i = 0; i < phantom.materials.size(); ++i)
        model.materials.push_back(
            DefaultMaterial(phantom.materials[i].name, phantom.materials[i].label, i));
    ApplyMaterialOverrides(description.material_overrides, description.file.string(),
                           model.materials);
    for (SceneMaterial& m : model.materials) {
      if (m.label < 0) continue;
      const PhantomMaterial* found = nullptr;
      for (const PhantomMaterial& pm : phantom.materials)
        if (pm.label == m.label) found = &pm;
      if (!found)
        throw InputError(description.file.string() + ": material '" + m.look.name + "' has label " +
                         std::to_string(m.label) + ", which the " + ToString(source.phantom->kind) +
                         " phantom does not have");
      m.signed_distance = found->signed_distance;
      // Hidden materials are not classified at all: no work for what is not shown.
      if (m.look.shown()) m.look.field = std::make_shared<ScalarVolume>(found->occupancy);
    }
    model.labels = std::move(phantom.labels);
  } else {
    model.labels = LoadLabelVolume(source.file);
    model.bounds = model.labels->geometry().Bounds();
    const std::vector<VolumeSegment> segments = ReadVolumeInfo(source.file).segments;
    if (model.materials.empty()) {
      std::size_t i = 0;
      std::set<std::string> names;
      for (const auto& [label, count] : model.labels->LabelCounts()) {
        if (label == 0) continue;
        // A segment's name when the file has one (and it is not taken), else "labelN".
        std::string name = "label" + std::to_string(label);
        for (const VolumeSegment& s : segments)
          if (s.label == label && !s.name.empty() && !names.count(s.name)) name = s.name;
        names.insert(name);
        model.materials.push_back(DefaultMaterial(name, label, i++));
      }
    }
    ApplySegments(source.file, segments, model.materials);
    ApplyMaterialOverrides(description.material_overrides, description.file.string(),
                           model.materials);
    for (SceneMaterial& m : model.materials)
      if (m.label >= 0 && m.look.shown()) {
        auto field = std::make_shared<ScalarVolume>(LabelIndicator(*model.labels, m.label));
        if (field->values().empty())
          throw InputError(source.file.string() + ": material '" + m.look.name + "' has label " +
                           std::to_string(m.label) + ", which the volume does not contain");
        m.look.field = std::move(field);
      }
  }
  for (const auto& [name, path] : source.scalars)
    model.scalars[name] = std::make_shared<ScalarVolume>(LoadScalarVolume(path));
  for (SceneMaterial& m : model.materials)
    if (m.label < 0 && m.look.shown()) m.look.field = model.scalars.at(m.scalar);

  if (!description.camera_given)
    model.description.camera = FrameVolume(description.camera, model.bounds);
  Camera check(model.description.camera);  // throws for a degenerate camera
  (void)check;
  if (description.side_camera) {
    try {
      Camera side(*description.side_camera);
      (void)side;
    } catch (const InputError& e) {
      throw InputError(description.file.string() + ": preview.side_camera: " + e.what());
    }
  }

  if (const auto& probe = description.probe) {
    if (probe->mesh == "probe")
      model.probe_mesh = MakeProbeMesh(probe->shape);
    else if (probe->mesh == "sphere")
      model.probe_mesh = MakeSphereMesh(5.0);
    else
      model.probe_mesh = LoadMesh(probe->mesh_file);
  }
  if (description.device && description.device->kind == DeviceKind::kTrajectory)
    model.trajectory = ReadTrajectory(description.device->trajectory.string());
  for (const SurfaceSpec& surface : description.surfaces) {
    if (!surface.mesh_file.empty()) {
      model.surface_meshes.push_back(LoadMesh(surface.mesh_file));
      continue;
    }
    SurfaceOptions options;
    options.smoothing_passes = surface.smoothing_passes;
    options.target_triangles = surface.target_triangles;
    options.downsample = surface.downsample;
    // A line per phase: extracting a large label and decimating it can take tens of seconds.
    std::unique_ptr<ProgressLine> line;
    std::string phase;
    options.progress = [&](std::string_view now, double done, double total) {
      if (!line || phase != now) {
        phase = now;
        line = std::make_unique<ProgressLine>("surface '" + surface.name + "': " + phase, total,
                                              phase == "extracting" ? "slices" : "collapses");
      }
      line->Update(done);
    };
    const ScalarVolume indicator = LabelIndicator(*model.labels, std::uint16_t(surface.label));
    Mesh mesh = indicator.values().empty() ? Mesh() : ExtractSurface(indicator, options);
    line.reset();
    if (mesh.num_triangles() == 0)
      throw InputError(description.file.string() + ": surface '" + surface.name + "': label " +
                       std::to_string(surface.label) + " is not in the volume");
    model.surface_meshes.push_back(std::move(mesh));
  }
  return model;
}

std::vector<RenderMaterial> RenderMaterials(const SceneModel& model) {
  std::vector<RenderMaterial> looks;
  for (const SceneMaterial& m : model.materials) looks.push_back(m.look);
  return looks;
}

}  // namespace superz
