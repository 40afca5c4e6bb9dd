#include "superz/sim/scene.h"

#include <cmath>
#include <unordered_set>

#include "superz/base/check.h"
#include "superz/base/input_file.h"
#include "superz/base/input_limits.h"
#include "superz/base/nesting_depth.h"
#include "superz/base/source_location.h"
#include "superz/base/text_fields.h"
#include "superz/devices/device_spec.h"
#include "superz/geometry/volume_io.h"
#include "superz/sim/internal/material_overrides.h"
#include "superz/sim/internal/toml_reader.h"

namespace superz {
namespace {

constexpr int kMaxImageSide = 8192;
// The built-in probe's size (mm): from a fine needle to a thick tool, thin enough to rasterize.
constexpr double kMinProbeRadius = 0.1, kMaxProbeRadius = 50.0;
constexpr double kMinProbeLength = 1.0, kMaxProbeLength = 500.0;

// A fetch script (fetch*.sh) in a folder between a missing file and the scene's folder: data that
// is downloaded rather than shipped says how to get it. Empty when there is none.
std::string FetchHint(const std::filesystem::path& base, const std::filesystem::path& missing) {
  std::error_code ec;
  for (std::filesystem::path dir = missing.parent_path(); !dir.empty(); dir = dir.parent_path()) {
    if (std::filesystem::is_directory(dir, ec))
      for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind("fetch", 0) == 0 && entry.path().extension() == ".sh")
          return "; run " + entry.path().string() + " first, it fetches the data";
      }
    if (dir == base || dir == dir.parent_path()) break;
  }
  return "";
}

std::filesystem::path ResolveExisting(TomlReader& t, const std::string& key,
                                      const std::filesystem::path& base, const std::string& what) {
  const std::string value = *t.OptionalString(key);
  const std::filesystem::path given(value);
  const std::filesystem::path p = given.is_absolute() ? given : base / given;
  if (!std::filesystem::exists(p))
    t.Fail(key, what + " '" + value + "' not found (looked for " + p.string() + ")" +
                    (given.is_absolute() ? "" : FetchHint(base, p)));
  try {
    RequireRegularFile(p, "a " + what);
  } catch (const InputError& e) {
    t.Fail(key, e.what());
  }
  return std::filesystem::weakly_canonical(p);
}

VolumeSource ParseVolume(TomlReader& root, const std::filesystem::path& base) {
  auto t = root.Table("volume");
  if (!t) root.Fail("volume", "missing: a scene needs a [volume] table with phantom or file");
  VolumeSource v;
  const bool has_phantom = t->Has("phantom"), has_file = t->Has("file");
  if (has_phantom == has_file)
    t->Fail(has_file ? "file" : "phantom", "expected exactly one of 'phantom' and 'file'");
  if (has_phantom) {
    PhantomSpec spec;
    const std::string kind = *t->OptionalString("phantom");
    try {
      spec.kind = ParsePhantomKind(kind);
    } catch (const InputError& e) {
      t->Fail("phantom", e.what());
    }
    spec.size = t->Integer3("size", spec.size, 2, 2048);
    spec.spacing = t->Vector3("spacing", spec.spacing);
    if ((spec.spacing.array() <= 0).any()) t->Fail("spacing", "expected positive spacing in mm");
    v.phantom = spec;
  } else {
    v.file = ResolveExisting(*t, "file", base, "volume file");
  }
  if (auto s = t->Table("scalar")) {
    for (const std::string& name : s->Keys())
      v.scalars[name] = ResolveExisting(*s, name, base, "scalar volume file");
    s->RejectUnknownKeys();
  }
  t->RejectUnknownKeys();
  return v;
}

// The keys given override `s` (a default material's values, or the defaults).
Shading ParseShading(TomlReader& m, Shading s) {
  if (auto t = m.Table("shading")) {
    s.ambient = t->NumberIn("ambient", s.ambient, 0, 1);
    s.diffuse = t->NumberIn("diffuse", s.diffuse, 0, 1);
    s.specular = t->NumberIn("specular", s.specular, 0, 1);
    s.shininess = t->NumberIn("shininess", s.shininess, 0, 1e4);
    t->RejectUnknownKeys();
  }
  return s;
}

MaterialHaptics ParseHaptics(TomlReader& m, MaterialHaptics h) {
  if (auto t = m.Table("haptics")) {
    h.stiffness = t->NumberIn("stiffness", h.stiffness, 0, 1e6);
    h.damping = t->NumberIn("damping", h.damping, 0, 1e6);
    h.friction = t->NumberIn("friction", h.friction, 0, 10);
    h.yield_force = t->NumberIn("yield_force", h.yield_force, 0, 1e12);
    t->RejectUnknownKeys();
  }
  return h;
}

// What a material looks and feels like: the keys given override sm's values.
void ReadMaterialLook(TomlReader& m, SceneMaterial& sm) {
  sm.color_given = sm.color_given || m.Has("color");
  sm.look.color = m.Vector3("color", sm.look.color.cast<double>()).cast<float>();
  if ((sm.look.color.array() < 0).any() || (sm.look.color.array() > 1).any())
    m.Fail("color", "expected RGB components in [0, 1]");
  sm.look.opacity = m.NumberIn("opacity", sm.look.opacity, 0, 1);
  sm.look.transparency = m.NumberIn("transparency", sm.look.transparency, 0, 1);
  sm.look.shading = ParseShading(m, sm.look.shading);
  sm.haptics = ParseHaptics(m, sm.haptics);
}

std::vector<SceneMaterial> ParseMaterials(TomlReader& root, const VolumeSource& volume) {
  std::vector<TomlReader> entries = root.TableArray("material");
  const std::uint64_t cap = DefaultInputLimits().max_materials;
  if (entries.size() > cap)
    root.Fail("material", "found " + std::to_string(entries.size()) +
                              " [[material]] entries, expected at most " +
                              CapText("SUPERZ_MAX_MATERIALS", cap));
  std::vector<SceneMaterial> materials;
  std::unordered_set<std::string> names;  // a set: comparing each with all before is quadratic
  for (TomlReader& m : entries) {
    SceneMaterial sm;
    const auto name = m.OptionalString("name");
    if (!name || name->empty()) m.Fail("name", "every [[material]] needs a non-empty name");
    if (!names.insert(*name).second) m.Fail("name", "duplicate material name '" + *name + "'");
    sm.look.name = *name;
    const bool has_label = m.Has("label"), has_scalar = m.Has("scalar");
    if (has_label && has_scalar) m.Fail("label", "expected exactly one of 'label' and 'scalar'");
    if (!has_label && !has_scalar && volume.phantom)
      m.Fail("name",
             "expected exactly one of 'label' and 'scalar' (a volume file's segments "
             "give labels by name)");
    if (!has_label && !has_scalar) {
      sm.label_from_segment = true;
    } else if (has_label) {
      sm.label = int(*m.OptionalInteger("label", 1, 65535));
    } else {
      sm.scalar = *m.OptionalString("scalar");
      if (!volume.scalars.count(sm.scalar))
        m.Fail("scalar", "no scalar volume named '" + sm.scalar + "' in [volume.scalar]");
      for (const auto& [x, y] : m.Pairs("transfer")) {
        if (y < 0 || y > 1)
          m.Fail("transfer", "opacity " + std::to_string(y) + " is outside [0, 1]");
        if (!sm.look.transfer.points.empty() && x <= sm.look.transfer.points.back().first)
          m.Fail("transfer", "intensities must increase; got " + std::to_string(x) + " after " +
                                 std::to_string(sm.look.transfer.points.back().first));
        sm.look.transfer.points.emplace_back(float(x), float(y));
      }
      if (sm.look.transfer.points.empty())
        m.Fail("transfer", "a scalar material needs transfer = [[intensity, opacity], ...]");
    }
    ReadMaterialLook(m, sm);
    m.RejectUnknownKeys();
    materials.push_back(std::move(sm));
  }
  return materials;
}

// A [camera] table's keys, over `c`'s values.
void ReadCamera(std::optional<TomlReader>& t, CameraSpec& c) {
  const std::string projection = t->String("projection", "orthographic");
  if (projection == "orthographic")
    c.projection = Projection::kOrthographic;
  else if (projection == "perspective")
    c.projection = Projection::kPerspective, c.near = 1.0;
  else
    t->Fail("projection",
            "got \"" + projection + "\", expected \"orthographic\" or \"perspective\"");
  c.from = t->Vector3("from", c.from);
  c.at = t->Vector3("at", c.at);
  c.up = t->Vector3("up", c.up);
  c.view_width = t->NumberIn("view_width", c.view_width, 1e-6, 1e6);
  c.fov_deg = t->NumberIn("fov_deg", c.fov_deg, 1e-3, 179);
  c.near = t->NumberIn("near", c.near, 0, 1e6);
  c.far = t->NumberIn("far", c.far, 1e-6, 1e7);
  t->RejectUnknownKeys();
}

void ParseCamera(TomlReader& root, SceneDescription& scene) {
  auto t = root.Table("camera");
  if (!t) return;
  scene.camera_given = true;
  ReadCamera(t, scene.camera);
}

// After [render]: the side camera's image is as large as the main one's.
void ParsePreview(TomlReader& root, SceneDescription& scene) {
  auto t = root.Table("preview");
  if (!t) return;
  if (auto side = t->Table("side_camera")) {
    CameraSpec c;
    ReadCamera(side, c);
    c.width = scene.camera.width;
    c.height = scene.camera.height;
    scene.side_camera = c;
  }
  t->RejectUnknownKeys();
}

void ParseRender(TomlReader& root, SceneDescription& scene) {
  auto t = root.Table("render");
  if (t) {
    RenderSettings& r = scene.render;
    scene.camera.width = int(t->Integer("width", scene.camera.width, 1, kMaxImageSide));
    scene.camera.height = int(t->Integer("height", scene.camera.height, 1, kMaxImageSide));
    r.step = t->NumberIn("step", r.step, 1e-3, 100);
    r.alpha_min = t->NumberIn("alpha_min", r.alpha_min, 0, 1);
    r.delta = t->NumberIn("delta", r.delta, 0, 1);
    try {
      r.criterion = ParseSegmentCriterion(t->String("criterion", ToString(r.criterion)));
    } catch (const InputError& e) {
      t->Fail("criterion", e.what());
    }
    try {
      r.mode = ParseCompositeMode(t->String("mode", ToString(r.mode)));
    } catch (const InputError& e) {
      t->Fail("mode", e.what());
    }
    try {
      r.merge = ParseMergeMethod(t->String("merge", ToString(r.merge)));
    } catch (const InputError& e) {
      t->Fail("merge", e.what());
    }
    r.background = t->Vector3("background", r.background.cast<double>()).cast<float>();
    r.color_moment = t->Bool("color_moment", r.color_moment);
    t->RejectUnknownKeys();
  }
  if (auto light = root.Table("light")) {
    scene.render.light_direction = light->Vector3("direction", scene.render.light_direction);
    if (scene.render.light_direction.norm() < 1e-9)
      light->Fail("direction", "expected a non-zero direction");
    light->RejectUnknownKeys();
  }
}

std::optional<ProbeSpec> ParseProbe(TomlReader& root, const std::filesystem::path& base) {
  auto t = root.Table("probe");
  if (!t) return std::nullopt;
  ProbeSpec p;
  p.mesh = t->String("mesh", p.mesh);
  if (p.mesh != "probe" && p.mesh != "sphere")
    p.mesh_file = ResolveExisting(*t, "mesh", base, "mesh file");
  if (p.mesh == "probe") {
    p.shape.radius = t->NumberIn("radius", p.shape.radius, kMinProbeRadius, kMaxProbeRadius);
    p.shape.length = t->NumberIn("length", p.shape.length, kMinProbeLength, kMaxProbeLength);
  } else {
    // The other meshes have their own sizes: a key that would change nothing is a mistake.
    for (const char* key : {"radius", "length"})
      if (t->Has(key)) t->Fail(key, "only for mesh = \"probe\"; got mesh = \"" + p.mesh + "\"");
  }
  p.color = t->Vector3("color", p.color.cast<double>()).cast<float>();
  p.opacity = t->NumberIn("opacity", p.opacity, 0, 1);
  p.contact_spheres = int(t->Integer("contact_spheres", p.contact_spheres, 1, 256));
  p.X_WP.translation() = t->Vector3("position", Eigen::Vector3d::Zero());
  // Rotation as the direction the shaft points (+z of P) in W.
  const Eigen::Vector3d axis = t->Vector3("axis", Eigen::Vector3d::UnitZ());
  if (axis.norm() < 1e-9) t->Fail("axis", "expected a non-zero direction");
  p.X_WP.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized()).matrix();
  t->RejectUnknownKeys();
  return p;
}

std::vector<SurfaceSpec> ParseSurfaces(TomlReader& root, const std::filesystem::path& base) {
  std::vector<SurfaceSpec> surfaces;
  for (TomlReader& t : root.TableArray("surface")) {
    SurfaceSpec s;
    const auto name = t.OptionalString("name");
    if (!name || name->empty()) t.Fail("name", "every [[surface]] needs a non-empty name");
    s.name = *name;
    if (t.Has("label") == t.Has("mesh"))
      t.Fail(t.Has("mesh") ? "mesh" : "name", "expected exactly one of 'label' and 'mesh'");
    if (t.Has("label"))
      s.label = int(*t.OptionalInteger("label", 1, 65535));
    else
      s.mesh_file = ResolveExisting(t, "mesh", base, "mesh file");
    s.target_triangles = int(t.Integer("target_triangles", s.target_triangles, 4, 10000000));
    s.smoothing_passes = int(t.Integer("smoothing_passes", s.smoothing_passes, 0, 10));
    s.downsample = int(t.Integer("downsample", s.downsample, 1, 16));
    s.color = t.Vector3("color", s.color.cast<double>()).cast<float>();
    s.opacity = t.NumberIn("opacity", s.opacity, 0, 1);
    s.wireframe = t.Bool("wireframe", s.wireframe);
    t.RejectUnknownKeys();
    surfaces.push_back(std::move(s));
  }
  return surfaces;
}

std::optional<SceneDevice> ParseDevice(TomlReader& root, const std::filesystem::path& base) {
  auto t = root.Table("device");
  if (!t) return std::nullopt;
  SceneDevice d;
  const std::string kind = t->String("kind", "trajectory");
  if (kind == "trajectory")
    d.kind = DeviceKind::kTrajectory;
  else if (kind == "virtual")
    d.kind = DeviceKind::kVirtual;
  else if (kind == "null")
    d.kind = DeviceKind::kNull;
  else
    t->Fail("kind", "got \"" + kind + "\", expected \"virtual\", \"trajectory\" or \"null\"");
  // A trajectory may stay in the file when --set device.kind=virtual switches it off.
  if (t->Has("trajectory"))
    d.trajectory = ResolveExisting(*t, "trajectory", base, "trajectory file");
  else if (d.kind == DeviceKind::kTrajectory)
    t->Fail("trajectory", "a trajectory device needs a trajectory file");
  if (t->Has("script")) d.script = ResolveExisting(*t, "script", base, "waypoint script");
  const std::string replay = t->String("replay", "kinematic");
  if (replay != "kinematic" && replay != "dynamic")
    t->Fail("replay", "got \"" + replay + "\", expected \"kinematic\" or \"dynamic\"");
  d.dynamic_replay = replay == "dynamic";
  d.preset = t->String("preset", d.preset);
  try {
    ParseDevicePreset(d.preset);
  } catch (const InputError& e) {
    t->Fail("preset", e.what());
  }
  t->RejectUnknownKeys();
  return d;
}

SimSettings ParseSim(TomlReader& root) {
  SimSettings s;
  if (auto t = root.Table("sim")) {
    s.haptic_rate = t->NumberIn("haptic_rate", s.haptic_rate, 1, 1e5);
    s.frame_rate = t->NumberIn("frame_rate", s.frame_rate, 1e-3, 1e4);
    if (t->Has("duration")) {
      // A run steps the haptic loop through the whole duration.
      const double cap = DefaultInputLimits().max_duration_s;
      s.duration = t->NumberIn("duration", 0, 0, 1e300);
      if (*s.duration > cap)
        t->Fail("duration", "found " + FormatNumber9(*s.duration) + " s, expected at most " +
                                CapText("SUPERZ_MAX_DURATION_S", cap) + " s");
    }
    if (auto stall = t->Table("stall")) {
      s.stall_at = stall->NumberIn("at", 0, 0, 1e6);
      s.stall_duration = stall->NumberIn("duration", 0, 0, 1);
      stall->RejectUnknownKeys();
    }
    t->RejectUnknownKeys();
  }
  return s;
}

SceneDescription Parse(toml::table& root_table, const std::string& file_name,
                       const std::filesystem::path& base,
                       const std::vector<std::string>& overrides) {
  SceneDescription scene;
  auto overridden = std::make_shared<std::set<std::string>>();
  for (const std::string& o : overrides) {
    // Without [[material]] the materials come from the volume: LoadScene applies these to them.
    if (o.starts_with("material.") && !root_table.contains("material"))
      scene.material_overrides.push_back(o);
    else
      overridden->insert(ApplyOverride(root_table, o));
  }
  TomlReader root(root_table, file_name, "", overridden);
  scene.file = file_name;
  scene.volume = ParseVolume(root, base);
  scene.materials = ParseMaterials(root, scene.volume);
  ParseCamera(root, scene);
  ParseRender(root, scene);
  ParsePreview(root, scene);
  scene.probe = ParseProbe(root, base);
  scene.surfaces = ParseSurfaces(root, base);
  scene.device = ParseDevice(root, base);
  scene.sim = ParseSim(root);
  root.RejectUnknownKeys();
  return scene;
}

toml::table ParseToml(const std::string& text, const std::string& file_name) {
  // toml++ nests a table per part of a dotted key and recurses per level: 60,000 parts overflow
  // its stack.
  const std::size_t max_depth = DefaultInputLimits().max_nesting_depth;
  if (const NestingDepth n = TomlNesting(text, max_depth); n.depth > max_depth)
    throw InputError(FileLocation(file_name, n.line, n.column) + "nesting deeper than " +
                     std::to_string(max_depth) +
                     " levels (key parts, tables, arrays); expected at most " +
                     CapText("SUPERZ_MAX_NESTING_DEPTH", max_depth));
  try {
    return toml::parse(text, file_name);
  } catch (const toml::parse_error& e) {
    const toml::source_position& at = e.source().begin;
    throw InputError(FileLocation(file_name, int(at.line), int(at.column)) +
                     std::string(e.description()));
  }
}

}  // namespace

void ApplyMaterialOverrides(const std::vector<std::string>& overrides, const std::string& file,
                            std::vector<SceneMaterial>& materials) {
  if (overrides.empty()) return;
  // The materials as [[material]] entries holding only their names, for ApplyOverride to address
  // (and to list when it finds no such name) and a reader to check, as in a scene file.
  toml::array entries;
  for (const SceneMaterial& m : materials) entries.push_back(toml::table{{"name", m.look.name}});
  toml::table root;
  root.insert("material", std::move(entries));
  auto overridden = std::make_shared<std::set<std::string>>();
  for (const std::string& o : overrides) overridden->insert(ApplyOverride(root, o));
  // Label, scalar and transfer come from the volume.
  const std::set<std::string> keys = {"name",         "color",   "opacity",
                                      "transparency", "shading", "haptics"};
  for (const toml::node& entry : *root["material"].as_array())
    for (const auto& [key, value] : *entry.as_table())
      if (!keys.count(std::string(key.str())))
        throw InputError("--set material." + entry.as_table()->get_as<std::string>("name")->get() +
                         "." + std::string(key.str()) +
                         ": a material the volume gives (the scene has no [[material]]) takes "
                         "color, opacity, transparency, shading and haptics");
  TomlReader reader(root, file, "", overridden);
  std::vector<TomlReader> tables = reader.TableArray("material");
  for (std::size_t i = 0; i < materials.size(); ++i) {
    tables[i].OptionalString("name");
    ReadMaterialLook(tables[i], materials[i]);
    tables[i].RejectUnknownKeys();
  }
}

SceneDescription ParseSceneText(const std::string& text, const std::string& file_name,
                                const std::filesystem::path& base_dir,
                                const std::vector<std::string>& overrides) {
  toml::table root = ParseToml(text, file_name);
  return Parse(root, file_name, base_dir, overrides);
}

SceneDescription ParseSceneFile(const std::filesystem::path& file,
                                const std::vector<std::string>& overrides) {
  const std::string text =
      ReadRegularFile(file, "a scene file", DefaultInputLimits().max_text_bytes);
  return ParseSceneText(text, file.string(), file.parent_path(), overrides);
}

std::string ToString(DeviceKind kind) {
  switch (kind) {
    case DeviceKind::kVirtual:
      return "virtual";
    case DeviceKind::kTrajectory:
      return "trajectory";
    case DeviceKind::kNull:
      return "null";
  }
  return "?";
}

}  // namespace superz
