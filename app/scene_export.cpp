#include "app/scene_export.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <nlohmann/json.hpp>

#include "superz/base/check.h"
#include "superz/base/output_file.h"
#include "superz/geometry/mesh.h"
#include "superz/geometry/volume_io.h"
#include "superz/render/camera.h"

namespace superz {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr const char* kFormat = "superz scene export 1";
constexpr const char* kWorldFrame =
    "superz's world frame W: millimetres, right-handed, RAS (x right, y anterior, z superior) as "
    "3D Slicer shows it";
constexpr const char* kGridConvention =
    "voxel (i, j, k) has its centre at origin + direction * (spacing * (i, j, k)) in W, i fastest "
    "in memory; direction (rows here) has the world directions of the i, j and k axes as its "
    "columns; the NIfTI sform and qform (code 1, scanner) hold direction * diag(spacing) with the "
    "origin as translation";
constexpr const char* kCameraConvention =
    "pixel (i, j) has its centre at (i + 0.5, j + 0.5), row 0 at the top of the image (along "
    "image_up); near and far are distances from `from` along the view direction; depth is "
    "measured from the near plane; view_width (orthographic) is the image's width in mm, "
    "fov_deg (perspective) its horizontal field of view";
constexpr const char* kOpacityConvention =
    "opacity is per 1 mm of fully occupied material: a sample of step s (mm) at occupancy or "
    "transfer opacity o has alpha = 1 - (1 - o * opacity)^(s / 1 mm) for a label material, "
    "1 - (1 - o)^(s / 1 mm) for a transfer material; transparency t scales optical depth in "
    "exact mode (alpha -> 1 - (1 - alpha)^t) and alpha in paper mode (alpha -> t * alpha); a "
    "material with t = 0 is not shown";
constexpr const char* kLabelOccupancy =
    "label material: the trilinear interpolation of its label's indicator (a phantom: its "
    "analytic anti-aliased occupancy, from which labels.nii.gz takes each voxel's largest)";

Json Vector(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }
// A float as the shortest decimal that reads back as the same float (0.95f is 0.95, not
// 0.949999988): what the scene file said.
double Decimal(float x) {
  char text[32];
  for (int digits = 1;; ++digits) {  // max_digits10 digits always read back
    std::snprintf(text, sizeof text, "%.*g", digits, x);
    if (std::strtof(text, nullptr) == x || digits >= std::numeric_limits<float>::max_digits10)
      return std::strtod(text, nullptr);
  }
}
Json Vector(const Eigen::Vector3f& v) {
  return Json::array({Decimal(v.x()), Decimal(v.y()), Decimal(v.z())});
}

Json RowMajor3(const Eigen::Matrix3d& m) {
  Json rows = Json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return rows;
}

Json Grid(const GridGeometry& g) {
  const Eigen::AlignedBox3d bounds = g.Bounds();
  return {{"dims", Json::array({g.dims.x(), g.dims.y(), g.dims.z()})},
          {"spacing", Vector(g.spacing)},
          {"origin", Vector(g.origin)},
          {"direction", RowMajor3(g.direction)},
          {"bounds", {{"min", Vector(bounds.min())}, {"max", Vector(bounds.max())}}}};
}

Json RowMajor(const Eigen::Matrix4d& m) {
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

Json CameraJson(const CameraSpec& spec) {
  const Camera camera(spec);
  return {{"projection", ToString(spec.projection)},
          {"from", Vector(spec.from)},
          {"at", Vector(spec.at)},
          {"up", Vector(spec.up)},
          {"view_width", spec.view_width},
          {"view_height", spec.view_width * spec.height / spec.width},
          {"fov_deg", spec.fov_deg},
          {"near", spec.near},
          {"far", spec.far},
          {"width", spec.width},
          {"height", spec.height},
          {"forward", Vector(camera.forward())},
          {"image_right", Vector(camera.right())},
          {"image_up", Vector(camera.up())},
          {"convention", kCameraConvention}};
}

Json MaterialJson(const SceneMaterial& m, std::size_t index) {
  const RenderMaterial& look = m.look;
  Json transfer = Json::array();
  for (const auto& [intensity, opacity] : look.transfer.points)
    transfer.push_back({intensity, opacity});
  return {{"name", look.name},
          {"index", index},
          {"label", m.label >= 0 ? Json(m.label) : Json()},
          {"scalar", m.label >= 0 ? Json() : Json(m.scalar)},
          {"color", Vector(look.color)},
          {"opacity", look.opacity},
          {"transparency", look.transparency},
          {"shown", look.shown()},
          {"shading",
           {{"ambient", look.shading.ambient},
            {"diffuse", look.shading.diffuse},
            {"specular", look.shading.specular},
            {"shininess", look.shading.shininess}}},
          {"transfer", transfer}};
}

// Scalar names come from TOML keys: keep file names to letters, digits, '-' and '_'.
std::string FileSafe(const std::string& name) {
  std::string safe = name;
  for (char& c : safe)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return safe;
}

}  // namespace

void PrepareExportFolder(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(dir.string() + ": --out: found a file, expected a folder for the export");
  fs::create_directories(dir, ec);
  if (ec)
    throw InputError(dir.string() + ": --out: cannot make the folder (" + ec.message() +
                     "), expected a writable folder");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(dir.string() +
                     ": --out: the folder is not writable, expected a writable "
                     "folder");
}

std::vector<fs::path> ExportScene(const SceneModel& scene,
                                  const std::vector<std::string>& overrides, const fs::path& dir) {
  SUPERZ_CHECK(scene.labels.has_value(), "a loaded scene has a label volume");
  const SceneDescription& d = scene.description;
  std::vector<fs::path> files;
  Json j;
  j["format"] = kFormat;
  j["scene"] = d.file.string();
  j["overrides"] = overrides;
  j["frame"] = kWorldFrame;

  files.push_back(dir / "labels.nii.gz");
  SaveNifti(files.back(), *scene.labels);
  Json volume = Grid(scene.labels->geometry());
  volume["file"] = files.back().filename().string();
  volume["bits_per_label"] = scene.labels->bits_per_label();
  volume["source"] =
      d.volume.phantom ? "phantom " + ToString(d.volume.phantom->kind) : d.volume.file.string();
  volume["convention"] = kGridConvention;
  j["volume"] = volume;

  Json scalars = Json::array();
  for (const auto& [name, field] : scene.scalars) {
    files.push_back(dir / ("scalar_" + FileSafe(name) + ".nii.gz"));
    SaveNifti(files.back(), *field);
    Json s = Grid(field->geometry());
    s["name"] = name;
    s["file"] = files.back().filename().string();
    scalars.push_back(s);
  }
  j["scalars"] = scalars;

  j["camera"] = CameraJson(d.camera);
  j["light"] = {{"direction", Vector(d.render.light_direction)},
                {"convention", "the direction the light travels, in W (not normalized)"}};
  j["render"] = {{"step", d.render.step},
                 {"alpha_min", d.render.alpha_min},
                 {"delta", d.render.delta},
                 {"criterion", ToString(d.render.criterion)},
                 {"mode", ToString(d.render.mode)},
                 {"merge", ToString(d.render.merge)},
                 {"background", Vector(d.render.background)},
                 {"early_termination", d.render.early_termination},
                 {"colors", "linear RGB in [0, 1]; superz's PNG files are sRGB-encoded"}};

  Json materials = Json::array();
  for (std::size_t i = 0; i < scene.materials.size(); ++i)
    materials.push_back(MaterialJson(scene.materials[i], i));
  j["materials"] = materials;
  j["material_conventions"] = {{"opacity", kOpacityConvention},
                               {"label_occupancy", kLabelOccupancy},
                               {"shading", "Phong, the occupancy's gradient as normal"}};

  // The probe: the scene's, or the built-in one `superz bench` sweeps across a probe-less scene.
  files.push_back(dir / "probe.obj");
  const Mesh probe_mesh = scene.probe_mesh ? *scene.probe_mesh : MakeProbeMesh();
  SaveMesh(files.back(), probe_mesh);
  Json mesh = {{"file", files.back().filename().string()},
               {"frame", "the probe frame P (tip centre at its origin, shaft along +z), mm"},
               {"vertices", probe_mesh.num_vertices()},
               {"triangles", probe_mesh.num_triangles()}};
  if (const auto& probe = d.probe) {
    mesh["source"] = "the scene's probe";
    j["probe"] = {
        {"mesh", probe->mesh},
        {"mesh_file", probe->mesh_file.empty() ? Json() : Json(probe->mesh_file.string())},
        {"color", Vector(probe->color)},
        {"opacity", probe->opacity},
        {"X_WP", RowMajor(probe->X_WP.matrix())},
        {"moved_by", d.device ? "the scene's device (" + ToString(d.device->kind) + ")"
                              : std::string("nothing: fixed at X_WP")}};
  } else {
    mesh["source"] = "built-in probe (the scene has none; superz bench sweeps this one)";
    j["probe"] = nullptr;
  }
  j["probe_mesh"] = mesh;

  files.push_back(dir / "scene.json");
  WriteFileAtomically(files.back(), j.dump(2) + "\n");
  return files;
}

}  // namespace superz
