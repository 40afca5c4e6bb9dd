#include "app/scene_export.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "superz/base/check.h"
#include "superz/geometry/mesh.h"
#include "superz/geometry/volume_io.h"
#include "tests/support/small_knee_scene.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using Json = nlohmann::json;

Json ReadJson(const fs::path& file) {
  Json j;
  std::ifstream(file) >> j;
  return j;
}

Eigen::Vector3d Vector(const Json& j) {
  return Eigen::Vector3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
}

void ExpectSameVoxels(const LabelVolume& back, const LabelVolume& original) {
  ASSERT_EQ(back.geometry().dims, original.geometry().dims);
  EXPECT_EQ(back.geometry().spacing, original.geometry().spacing);
  EXPECT_EQ(back.geometry().origin, original.geometry().origin);
  EXPECT_EQ(back.bits_per_label(), original.bits_per_label());
  EXPECT_TRUE(back.labels() == original.labels());
}

constexpr const char* kKneeMaterials = R"(
[[material]]
name = "femur"
label = 1
color = [0.9, 0.8, 0.7]
opacity = 0.8
[[material]]
name = "skin"
label = 6
opacity = 0.04
transparency = 0.5
[probe]
mesh = "probe"
position = [20.0, 10.0, 30.0]
)";

TEST(ExportScene, PhantomVoxelsCameraMaterialsAndOverridesReachThePeer) {
  const testing::TempDir dir("export");
  std::ofstream(dir / "knee.toml") << testing::SmallKneeScene(32) << kKneeMaterials;
  const std::vector<std::string> overrides = {"render.width=40", "material.femur.opacity=0.25"};
  const SceneModel scene = LoadScene(ParseSceneFile(dir / "knee.toml", overrides));
  const fs::path out = dir / "out";
  PrepareExportFolder(out);
  const std::vector<fs::path> files = ExportScene(scene, overrides, out);
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files.back(), out / "scene.json");

  // The phantom's voxels as superz's own loader reads them back.
  ExpectSameVoxels(LoadLabelVolume(out / "labels.nii.gz"), *scene.labels);

  const Json j = ReadJson(out / "scene.json");
  EXPECT_EQ(j["format"], "superz scene export 1");
  EXPECT_EQ(j["overrides"], Json(overrides));
  EXPECT_THAT(j["volume"]["convention"].get<std::string>(),
              HasSubstr("centre at origin + direction * (spacing * (i, j, k))"));
  EXPECT_EQ(j["volume"]["direction"], Json::parse("[[1, 0, 0], [0, 1, 0], [0, 0, 1]]"));
  EXPECT_EQ(Vector(j["volume"]["spacing"]), scene.labels->geometry().spacing);
  EXPECT_EQ(j["volume"]["source"], "phantom knee");

  const CameraSpec& camera = scene.description.camera;
  EXPECT_EQ(j["camera"]["width"], 40);  // the --set override
  EXPECT_EQ(j["camera"]["height"], 32);
  EXPECT_EQ(j["camera"]["projection"], "orthographic");
  EXPECT_EQ(Vector(j["camera"]["from"]), camera.from);
  EXPECT_EQ(Vector(j["camera"]["at"]), camera.at);
  EXPECT_EQ(Vector(j["camera"]["up"]), camera.up);
  EXPECT_EQ(j["camera"]["view_width"].get<double>(), 60.0);
  EXPECT_DOUBLE_EQ(j["camera"]["view_height"].get<double>(), 60.0 * 32 / 40);
  EXPECT_EQ(j["camera"]["near"].get<double>(), camera.near);
  EXPECT_EQ(j["camera"]["far"].get<double>(), camera.far);
  EXPECT_EQ(j["render"]["step"].get<double>(), 1.0);
  EXPECT_EQ(Vector(j["light"]["direction"]), scene.description.render.light_direction);

  ASSERT_EQ(j["materials"].size(), 2u);
  const Json& femur = j["materials"][0];
  EXPECT_EQ(femur["name"], "femur");
  EXPECT_EQ(femur["label"], 1);
  EXPECT_TRUE(femur["scalar"].is_null());
  EXPECT_EQ(femur["opacity"].get<double>(), 0.25);  // the --set override
  EXPECT_EQ(femur["color"][0].get<double>(), 0.9);  // as the scene file says, not 0.899999976
  EXPECT_EQ(femur["shading"]["shininess"].get<double>(), 20.0);
  EXPECT_EQ(j["materials"][1]["transparency"].get<double>(), 0.5);

  ASSERT_FALSE(j["probe"].is_null());
  EXPECT_EQ(j["probe"]["mesh"], "probe");
  EXPECT_TRUE(j["probe"]["mesh_file"].is_null());  // built in, no file
  EXPECT_EQ(j["probe"]["X_WP"][0][3].get<double>(), 20.0);
  EXPECT_EQ(j["probe"]["X_WP"][2][3].get<double>(), 30.0);
  const Mesh probe = LoadMesh(out / j["probe_mesh"]["file"].get<std::string>());
  EXPECT_EQ(probe.num_triangles(), scene.probe_mesh->num_triangles());
  EXPECT_EQ(j["probe_mesh"]["triangles"], probe.num_triangles());
}

TEST(ExportScene, FileVolumeKeepsItsOriginSpacingAndScalars) {
  const testing::TempDir dir("export");
  GridGeometry g;
  g.dims = {6, 5, 4};
  g.spacing = {0.5, 0.75, 1.25};
  g.origin = {10.0, -5.0, 3.0};
  std::vector<std::uint16_t> labels(std::size_t(g.dims.prod()), 0);
  std::vector<float> values(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    labels[i] = std::uint16_t(i % 7 == 0 ? 300 : i % 3);  // 16-bit labels
    values[i] = 0.25f * float(i);
  }
  const LabelVolume original(g, labels, 16);
  SaveNifti(dir / "labels.nii", original);
  SaveNifti(dir / "t1.nii", ScalarVolume(g, values));
  std::ofstream(dir / "file.toml") << R"(
[volume]
file = "labels.nii"
scalar = { t1 = "t1.nii" }
[[material]]
name = "tissue"
label = 300
[[material]]
name = "t1"
scalar = "t1"
transfer = [[0.0, 0.0], [20.0, 0.5]]
)";
  const SceneModel scene = LoadScene(ParseSceneFile(dir / "file.toml"));
  const fs::path out = dir / "out";
  PrepareExportFolder(out);
  ExportScene(scene, {}, out);

  ExpectSameVoxels(LoadLabelVolume(out / "labels.nii.gz"), original);
  const ScalarVolume t1 = LoadScalarVolume(out / "scalar_t1.nii.gz");
  EXPECT_EQ(t1.geometry().origin, g.origin);
  EXPECT_EQ(t1.geometry().spacing, g.spacing);
  EXPECT_TRUE(t1.values() == values);

  const Json j = ReadJson(out / "scene.json");
  EXPECT_EQ(Vector(j["volume"]["origin"]), g.origin);
  EXPECT_EQ(j["volume"]["bits_per_label"], 16);
  EXPECT_EQ(j["scalars"][0]["file"], "scalar_t1.nii.gz");
  const Json& t1_material = j["materials"][1];
  EXPECT_TRUE(t1_material["label"].is_null());
  EXPECT_EQ(t1_material["scalar"], "t1");
  EXPECT_EQ(t1_material["transfer"], Json::parse("[[0.0, 0.0], [20.0, 0.5]]"));
  // No probe in the scene: the built-in one that `superz bench` sweeps.
  EXPECT_TRUE(j["probe"].is_null());
  EXPECT_EQ(LoadMesh(out / "probe.obj").num_triangles(), MakeProbeMesh().num_triangles());
}

TEST(ExportCommand, ChecksTheOutputFolderBeforeLoadingTheScene) {
  const testing::TempDir dir("export");
  std::ofstream(dir / "a_file") << "x";
  // The scene does not exist: the folder's error comes first.
  EXPECT_THAT(
      [&] {
        ExportCommand({"no_such_scene.toml", "--out", (dir / "a_file").string()});
      },
      ::testing::ThrowsMessage<InputError>(
          HasSubstr("a_file: --out: found a file, expected a folder for the export")));
  EXPECT_THAT(
      [&] {
        ExportCommand({"no_such_scene.toml", "--out", (dir / "a_file" / "below").string()});
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr("below: --out: cannot make the folder")));
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(ExportCommand({"scene.toml"}), 2);  // no --out: the usage
  EXPECT_THAT(::testing::internal::GetCapturedStderr(), HasSubstr("usage: superz export"));
}

TEST(ExportCommand, WritesEveryFileAndNamesThem) {
  const testing::TempDir dir("export");
  std::ofstream(dir / "knee.toml") << testing::SmallKneeScene(16);
  ::testing::internal::CaptureStdout();
  ASSERT_EQ(ExportCommand({(dir / "knee.toml").string(), "--out", (dir / "out").string(), "--set",
                           "render.step=0.75"}),
            0);
  const std::string printed = ::testing::internal::GetCapturedStdout();
  for (const char* name : {"labels.nii.gz", "probe.obj", "scene.json"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / name)) << name;
    EXPECT_THAT(printed, HasSubstr((dir / "out" / name).string()));
  }
  const Json j = ReadJson(dir / "out" / "scene.json");
  EXPECT_EQ(j["render"]["step"].get<double>(), 0.75);
  // No materials in the scene: the phantom's, with default colours, as superz renders them.
  EXPECT_EQ(j["materials"].size(), 6u);
}

}  // namespace
}  // namespace superz
