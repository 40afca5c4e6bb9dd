#include "superz/sim/scene.h"

#include <gmock/gmock.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "superz/base/check.h"
#include "tests/support/bounded_run.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr const char* kScene = R"(# a test scene
[volume]
phantom = "knee"
size = [32, 32, 32]

[[material]]
name = "bone"
label = 1
color = [0.9, 0.9, 0.8]
opacity = 0.8
haptics = { stiffness = 0.5 }

[render]
width = 64
height = 48
delta = 0.5
)";

std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    ParseSceneText(text, "scene.toml", std::filesystem::temp_directory_path(), overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SceneParser, ReadsEveryGivenKey) {
  const SceneDescription s = ParseSceneText(kScene, "scene.toml", ".");
  ASSERT_TRUE(s.volume.phantom.has_value());
  EXPECT_EQ(s.volume.phantom->kind, PhantomKind::kKnee);
  EXPECT_EQ(s.volume.phantom->size, Eigen::Vector3i(32, 32, 32));
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].look.name, "bone");
  EXPECT_EQ(s.materials[0].label, 1);
  EXPECT_FLOAT_EQ(s.materials[0].look.color.x(), 0.9f);
  EXPECT_DOUBLE_EQ(s.materials[0].haptics.stiffness, 0.5);
  EXPECT_EQ(s.camera.width, 64);
  EXPECT_EQ(s.camera.height, 48);
  EXPECT_DOUBLE_EQ(s.render.delta, 0.5);
  EXPECT_FALSE(s.probe.has_value()) << "no [probe]: no geometry";
  EXPECT_FALSE(s.device.has_value()) << "no [device]: no haptic loop";
}

TEST(SceneParser, SideCameraTakesTheCameraKeysAndTheImageSize) {
  const std::string side =
      "\n[preview]\nside_camera = { projection = \"perspective\", from = [-90, 16, 16], "
      "at = [16, 16, 16], fov_deg = 40 }\n";
  EXPECT_FALSE(ParseSceneText(kScene, "scene.toml", ".").side_camera.has_value());
  const SceneDescription s = ParseSceneText(kScene + side, "scene.toml", ".");
  ASSERT_TRUE(s.side_camera.has_value());
  EXPECT_EQ(s.side_camera->projection, Projection::kPerspective);
  EXPECT_EQ(s.side_camera->from, Eigen::Vector3d(-90, 16, 16));
  EXPECT_DOUBLE_EQ(s.side_camera->fov_deg, 40);
  EXPECT_EQ(s.side_camera->width, 64);  // [render]'s
  EXPECT_EQ(s.side_camera->height, 48);
  EXPECT_THAT(ErrorOf(kScene + side, {"preview.side_camera.fov=3"}),
              HasSubstr("unknown key 'preview.side_camera.fov'"));
  EXPECT_THAT(ErrorOf(std::string(kScene) + "\n[preview]\nside = 1\n"),
              HasSubstr("unknown key 'preview.side'"));
  // A degenerate one is refused when the scene loads, naming it.
  EXPECT_THAT(
      [&] {
        LoadScene(ParseSceneText(kScene + side, "scene.toml", ".",
                                 {"preview.side_camera.at=[-90, 16, 16]"}));
      },
      ::testing::ThrowsMessage<InputError>(
          HasSubstr("scene.toml: preview.side_camera: camera: 'from' [-90, 16, 16] and 'at'")));
}

TEST(SceneParser, UnknownKeyNamesFileLineAndKey) {
  const std::string text = std::string(kScene) + "colour = 3\n";
  EXPECT_THAT(ErrorOf(text), HasSubstr("scene.toml:17:1: unknown key 'render.colour'"));
}

TEST(SceneParser, UnknownKeyInsideAnInlineTable) {
  std::string text = kScene;
  text.replace(text.find("stiffness"), 9, "stifness");
  EXPECT_THAT(ErrorOf(text), HasSubstr("unknown key 'material.bone.haptics.stifness'"));
  EXPECT_THAT(ErrorOf(text), HasSubstr("scene.toml:11:"));
}

TEST(SceneParser, WrongTypeNamesLineAndExpectedType) {
  std::string text = kScene;
  text.replace(text.find("delta = 0.5"), 11, "delta = \"big\"");
  EXPECT_THAT(ErrorOf(text), HasSubstr("scene.toml:16:9: render.delta: expected a number, got a "
                                       "string 'big'"));
}

TEST(SceneParser, OutOfRangeValueNamesTheRange) {
  std::string text = kScene;
  text.replace(text.find("delta = 0.5"), 11, "delta = 1.5");
  EXPECT_THAT(ErrorOf(text), HasSubstr("render.delta: expected a number in [0, 1], got 1.5"));
}

TEST(SceneParser, ProbeContactSpheresAndAStall) {
  const std::string text = std::string(kScene) +
                           "[probe]\ncontact_spheres = 4\n[sim]\nstall = { at = 2.5, duration = "
                           "0.003 }\n";
  const SceneDescription s = ParseSceneText(text, "scene.toml", ".");
  ASSERT_TRUE(s.probe.has_value());
  EXPECT_EQ(s.probe->contact_spheres, 4);
  EXPECT_DOUBLE_EQ(s.sim.stall_at, 2.5);
  EXPECT_DOUBLE_EQ(s.sim.stall_duration, 0.003);
  EXPECT_EQ(
      ParseSceneText(kScene + std::string("[probe]\n"), "scene.toml", ".").probe->contact_spheres,
      16);
  EXPECT_THAT(ErrorOf(kScene + std::string("[probe]\ncontact_spheres = 0\n")),
              HasSubstr("probe.contact_spheres"));
  EXPECT_THAT(ErrorOf(kScene + std::string("[sim]\nstall = { at = 1, for = 2 }\n")),
              HasSubstr("unknown key 'sim.stall.for'"));
}

TEST(SceneParser, ProbeRadiusAndLengthShapeTheBuiltInProbe) {
  const SceneDescription s = ParseSceneText(
      kScene + std::string("[probe]\nradius = 2.5\nlength = 45\n"), "scene.toml", ".");
  ASSERT_TRUE(s.probe.has_value());
  EXPECT_DOUBLE_EQ(s.probe->shape.radius, 2.5);
  EXPECT_DOUBLE_EQ(s.probe->shape.length, 45.0);
  const SceneDescription d = ParseSceneText(kScene + std::string("[probe]\n"), "scene.toml", ".");
  EXPECT_DOUBLE_EQ(d.probe->shape.radius, ProbeShape{}.radius);
  EXPECT_DOUBLE_EQ(d.probe->shape.length, ProbeShape{}.length);
  // The mesh has the size asked for: a 5 mm tip sphere, 45 mm of shaft behind its centre.
  const SceneModel model = LoadScene(s);
  const Eigen::AlignedBox3f box = model.probe_mesh->Bounds();
  EXPECT_NEAR(box.sizes().x(), 5.0, 1e-3);
  EXPECT_NEAR(box.min().z(), -2.5, 1e-3);
  EXPECT_NEAR(box.max().z(), 45.0, 1e-3);
}

TEST(SceneParser, ProbeRadiusAndLengthOutOfRangeOrForAnotherMesh) {
  // [probe] starts on line 17 of the text, so its n-th key is on line 17 + n.
  EXPECT_THAT(ErrorOf(kScene + std::string("[probe]\nradius = 0\n")),
              HasSubstr("scene.toml:18:10: probe.radius: expected a number in [0.1, 50], got 0"));
  EXPECT_THAT(
      ErrorOf(kScene + std::string("[probe]\nlength = 1e4\n")),
      HasSubstr("scene.toml:18:10: probe.length: expected a number in [1, 500], got 10000"));
  EXPECT_THAT(ErrorOf(kScene + std::string("[probe]\nradius = \"thin\"\n")),
              HasSubstr("probe.radius: expected a number"));
  EXPECT_THAT(ErrorOf(kScene + std::string("[probe]\nmesh = \"sphere\"\nlength = 30\n")),
              HasSubstr("scene.toml:19:10: probe.length: only for mesh = \"probe\"; got mesh = "
                        "\"sphere\""));
}

TEST(SceneParser, NanIsRejected) {
  std::string text = kScene;
  text.replace(text.find("delta = 0.5"), 11, "delta = nan");
  EXPECT_THAT(ErrorOf(text), HasSubstr("render.delta: expected a finite number, got nan"));
}

TEST(SceneParser, ZeroImageSizeIsRejected) {
  std::string text = kScene;
  text.replace(text.find("width = 64"), 10, "width = 0");
  EXPECT_THAT(ErrorOf(text), HasSubstr("render.width: expected an integer in [1, 8192], got 0"));
}

TEST(SceneParser, MissingFileNamesKeyAndPath) {
  const std::string text =
      "[volume]\nfile = \"no/such/volume.nii.gz\"\n[[material]]\nname = \"a\"\nlabel = 1\n";
  const std::string e = ErrorOf(text);
  EXPECT_THAT(e, HasSubstr("scene.toml:2:8: volume.file: volume file 'no/such/volume.nii.gz' not "
                           "found"));
}

TEST(SceneParser, MissingDownloadedFileNamesItsFetchScript) {
  // Data that a script downloads (as scenes/data/fetch_brain.sh does): the error says which.
  const testing::TempDir dir;
  std::filesystem::create_directories(dir / "data");
  std::ofstream(dir / "data" / "fetch_ct.sh") << "#!/bin/sh\n";
  const std::string text =
      "[volume]\nfile = \"data/cache/ct/labels.nii.gz\"\n[[material]]\nname = \"a\"\nlabel = 1\n";
  try {
    ParseSceneText(text, "scene.toml", dir.path());
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("not found"));
    EXPECT_THAT(e.what(), HasSubstr("run " + (dir / "data" / "fetch_ct.sh").string() + " first"));
  }
  // Without a script nearby, no hint.
  std::filesystem::remove(dir / "data" / "fetch_ct.sh");
  try {
    ParseSceneText(text, "scene.toml", dir.path());
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), Not(HasSubstr("fetch")));
  }
}

TEST(SceneParser, SyntaxErrorNamesLine) {
  const std::string text = "[volume]\nphantom = \"knee\"\n[render\nwidth = 3\n";
  EXPECT_THAT(ErrorOf(text), HasSubstr("scene.toml:3:"));
}

TEST(SceneParser, NeedsExactlyOneVolumeSource) {
  EXPECT_THAT(ErrorOf("[render]\nwidth = 3\n"), HasSubstr("volume: missing"));
  EXPECT_THAT(ErrorOf("[volume]\nphantom = \"knee\"\nfile = \"x.nii\"\n"),
              HasSubstr("expected exactly one of 'phantom' and 'file'"));
}

TEST(SceneParser, UnknownPhantomNamesTheChoices) {
  EXPECT_THAT(ErrorOf("[volume]\nphantom = \"teapot\"\n"), HasSubstr("volume.phantom"));
  EXPECT_THAT(ErrorOf("[volume]\nphantom = \"teapot\"\n"), HasSubstr("teapot"));
}

TEST(SceneParser, DuplicateMaterialIsRejected) {
  const std::string text = std::string(kScene) + "[[material]]\nname = \"bone\"\nlabel = 2\n";
  EXPECT_THAT(ErrorOf(text), HasSubstr("duplicate material name 'bone'"));
}

TEST(SceneParser, SetOverridesAKey) {
  const SceneDescription s =
      ParseSceneText(kScene, "scene.toml", ".",
                     {"render.delta=0.3", "render.mode=paper", "render.color_moment=false"});
  EXPECT_DOUBLE_EQ(s.render.delta, 0.3);
  EXPECT_EQ(s.render.mode, CompositeMode::kPaper);
  EXPECT_FALSE(s.render.color_moment);
  EXPECT_TRUE(ParseSceneText(kScene, "scene.toml", ".", {}).render.color_moment);
}

TEST(SceneParser, SetAddressesAMaterialByName) {
  const SceneDescription s =
      ParseSceneText(kScene, "scene.toml", ".", {"material.bone.transparency=0.25"});
  EXPECT_DOUBLE_EQ(s.materials[0].look.transparency, 0.25);
}

TEST(SceneParser, SetOfAnUnknownMaterialOrKeyFails) {
  EXPECT_THAT(ErrorOf(kScene, {"material.skin.transparency=0.5"}),
              HasSubstr("no material named 'skin'; the scene's are: bone"));
  EXPECT_THAT(ErrorOf(kScene, {"render.dleta=0.5"}), HasSubstr("unknown key 'render.dleta'"));
  EXPECT_THAT(ErrorOf(kScene, {"render.delta"}), HasSubstr("expected KEY=VALUE"));
}

TEST(SceneParser, SetErrorsNameTheOptionNotTheFile) {
  // A bad value given on the command line is the option's fault, not the scene file's.
  const std::string bad_delta = ErrorOf(kScene, {"render.delta=2"});
  EXPECT_THAT(bad_delta, HasSubstr("--set render.delta: expected a number in [0, 1], got 2"));
  EXPECT_THAT(bad_delta, Not(HasSubstr("scene.toml")));
  EXPECT_THAT(ErrorOf(kScene, {"material.bone.color=[2, 0, 0]"}),
              HasSubstr("--set material.bone.color: "));
  EXPECT_THAT(ErrorOf(kScene, {"render.mode=sideways"}), HasSubstr("--set render.mode: "));
  // The file's own values still carry their place in it.
  std::string text = kScene;
  text.replace(text.find("delta = 0.5"), 11, "delta = 5.0");
  EXPECT_THAT(ErrorOf(text), HasSubstr("scene.toml:16:9: render.delta: expected a number"));
}

TEST(SceneParser, MaterialErrorsNameTheMaterial) {
  std::string text = kScene;
  text.replace(text.find("color = [0.9, 0.9, 0.8]"), 23, "color = [0.9, 1.5, 0.8]");
  EXPECT_THAT(ErrorOf(text), HasSubstr("scene.toml:9:9: material.bone.color: "));
  // A name that cannot stand in a dotted key keeps the entry's position.
  text = kScene;
  text.replace(text.find("name = \"bone\""), 13, "name = \"a bone\"");
  text.replace(text.find("stiffness"), 9, "stifness");
  EXPECT_THAT(ErrorOf(text), HasSubstr("unknown key 'material[0].haptics.stifness'"));
}

TEST(SceneParser, TransferMaterialNeedsItsScalarVolume) {
  const std::string text =
      "[volume]\nphantom = \"knee\"\n[[material]]\nname = \"t1\"\nscalar = \"t1\"\n"
      "transfer = [[0, 0], [100, 0.5]]\n";
  EXPECT_THAT(ErrorOf(text), HasSubstr("no scalar volume named 't1'"));
}

TEST(SceneParser, TransferIntensitiesMustIncrease) {
  const testing::TempDir dir;
  std::ofstream(dir / "t1.nii") << "x";
  const std::string text =
      "[volume]\nphantom = \"knee\"\nscalar = { t1 = \"t1.nii\" }\n[[material]]\nname = "
      "\"t1\"\nscalar = \"t1\"\ntransfer = [[100, 0], [50, 0.5]]\n";
  try {
    ParseSceneText(text, "scene.toml", dir.path());
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("material.t1.transfer: intensities must increase"));
  }
}

TEST(SceneParser, SurfaceNeedsExactlyOneSource) {
  const std::string text = std::string(kScene) + "[[surface]]\nname = \"s\"\n";
  EXPECT_THAT(ErrorOf(text), HasSubstr("expected exactly one of 'label' and 'mesh'"));
  EXPECT_THAT(ErrorOf(std::string(kScene) + "[[surface]]\nname = \"s\"\nlabel = 1\n"
                                            "downsample = 0\n"),
              HasSubstr("surface.s.downsample: expected an integer in [1, 16], got 0"));
}

TEST(SceneLoader, ExtractsALabelSurfaceAsAStaticObject) {
  const SceneModel scene = LoadScene(ParseSceneText(
      "[volume]\nphantom = \"sphere\"\nsize = [24, 24, 24]\n[[surface]]\nname = \"ball\"\n"
      "label = 1\ntarget_triangles = 200\n",
      "scene.toml", "."));
  ASSERT_EQ(scene.surface_meshes.size(), 1u);
  EXPECT_LE(scene.surface_meshes[0].num_triangles(), 200u);
  EXPECT_GT(scene.surface_meshes[0].num_triangles(), 50u);
  // The sphere's radius is 0.3 · 24 = 7.2 mm around the grid centre.
  const Eigen::AlignedBox3f box = scene.surface_meshes[0].Bounds();
  EXPECT_NEAR(box.sizes().x(), 2 * 7.2, 1.0);
  EXPECT_THAT(
      [] {
        LoadScene(
            ParseSceneText("[volume]\nphantom = \"sphere\"\nsize = [24, 24, 24]\n"
                           "[[surface]]\nname = \"x\"\nlabel = 9\n",
                           "scene.toml", "."));
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr("label 9 is not in the volume")));
}

/** A 3D Slicer segmentation (3-D, one layer): femur (label 1) and tibia (label 4), each named and
 * coloured in its Segment<i>_* keys. */
std::filesystem::path WriteNamedSegmentation(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / "knee.seg.nrrd";
  superz::testing::WriteBytes(
      path,
      "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 2 1\nkinds: domain domain domain\n"
      "space: left-posterior-superior\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n"
      "space origin: (0,0,0)\nencoding: raw\nSegment0_Name:=femur\nSegment0_Color:=0.9 0.8 0.7\n"
      "Segment0_LabelValue:=1\nSegment0_Layer:=0\nSegment1_Name:=tibia\n"
      "Segment1_Color:=0.2 0.4 0.6\nSegment1_LabelValue:=4\nSegment1_Layer:=0\n\n" +
          std::string("\x01\x01\x00\x04\x04\x04\x00\x01", 8));
  return path;
}

TEST(SceneLoader, SegNrrdNamesAndColoursBecomeTheMaterials) {
  superz::testing::TempDir dir;
  WriteNamedSegmentation(dir.path());
  const SceneModel scene =
      LoadScene(ParseSceneText("[volume]\nfile = \"knee.seg.nrrd\"\n", "s.toml", dir.path()));
  ASSERT_EQ(scene.materials.size(), 2u);
  EXPECT_EQ(scene.materials[0].look.name, "femur");
  EXPECT_EQ(scene.materials[0].label, 1);
  EXPECT_TRUE(scene.materials[0].look.color.isApprox(Eigen::Vector3f(0.9f, 0.8f, 0.7f)));
  EXPECT_EQ(scene.materials[1].look.name, "tibia");
  EXPECT_EQ(scene.materials[1].label, 4);
  EXPECT_TRUE(scene.materials[1].look.color.isApprox(Eigen::Vector3f(0.2f, 0.4f, 0.6f)));
}

// --set addresses the materials a .seg.nrrd's segments make (the scene lists none) by name, with
// the checks and messages of a scene's [[material]], once LoadScene has made them.
TEST(SceneLoader, SetAddressesTheSegmentsMaterials) {
  superz::testing::TempDir dir;
  WriteNamedSegmentation(dir.path());
  const std::string text = "[volume]\nfile = \"knee.seg.nrrd\"\n";
  auto load = [&](const std::vector<std::string>& overrides) {
    return LoadScene(ParseSceneText(text, "s.toml", dir.path(), overrides));
  };
  const SceneModel scene =
      load({"material.tibia.transparency=0.5", "material.femur.color=[0.1, 0.2, 0.3]",
            "material.femur.haptics.stiffness=0.25"});
  ASSERT_EQ(scene.materials.size(), 2u);
  EXPECT_EQ(scene.materials[1].look.name, "tibia");
  EXPECT_EQ(scene.materials[1].label, 4);
  EXPECT_DOUBLE_EQ(scene.materials[1].look.transparency, 0.5);
  EXPECT_TRUE(scene.materials[1].look.color.isApprox(Eigen::Vector3f(0.2f, 0.4f, 0.6f)));
  // The command line wins over the file's colour; what it does not name keeps its default.
  EXPECT_TRUE(scene.materials[0].look.color.isApprox(Eigen::Vector3f(0.1f, 0.2f, 0.3f)));
  EXPECT_DOUBLE_EQ(scene.materials[0].haptics.stiffness, 0.25);
  EXPECT_DOUBLE_EQ(scene.materials[0].haptics.damping, MaterialHaptics().damping);
  EXPECT_DOUBLE_EQ(scene.materials[0].look.transparency, 1.0);
  // Hidden by --set: not classified at all, as a hidden scene material.
  EXPECT_TRUE(load({"material.tibia.transparency=0"}).materials[1].look.field == nullptr);

  auto error = [&](const std::string& assignment) {
    try {
      load({assignment});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("material.patella.transparency=0.5"),
            "--set material.patella.transparency: no material named 'patella'; the scene's are: "
            "femur, tibia");
  EXPECT_THAT(error("material.tibia.transparency=2"),
              HasSubstr("--set material.tibia.transparency: expected a number in [0, 1], got 2"));
  EXPECT_THAT(error("material.tibia.haptics.stifness=2"),
              HasSubstr("unknown key 'material.tibia.haptics.stifness'"));
  EXPECT_THAT(error("material.tibia.label=1"),
              HasSubstr("--set material.tibia.label: a material the volume gives"));
}

// A phantom's default materials alike.
TEST(SceneLoader, SetAddressesAPhantomsDefaultMaterials) {
  const SceneModel scene =
      LoadScene(ParseSceneText("[volume]\nphantom = \"knee\"\nsize = [16, 16, 16]\n", "s.toml", ".",
                               {"material.skin.transparency=0", "material.femur.opacity=0.25"}));
  bool skin = false, femur = false;
  for (const SceneMaterial& m : scene.materials) {
    if (m.look.name == "skin") {
      skin = true;
      EXPECT_EQ(m.look.transparency, 0.0);
      EXPECT_TRUE(m.look.field == nullptr);
    }
    if (m.look.name == "femur") {
      femur = true;
      EXPECT_EQ(m.look.opacity, 0.25);
      EXPECT_TRUE(m.look.field != nullptr);
    }
  }
  EXPECT_TRUE(skin && femur);
}

TEST(SceneLoader, SceneMaterialsNameSegmentsAndTheirOwnValuesWin) {
  superz::testing::TempDir dir;
  WriteNamedSegmentation(dir.path());
  // tibia by its segment's name (no label) with the scene's colour; femur by label, its colour
  // from the file.
  const SceneModel scene = LoadScene(
      ParseSceneText("[volume]\nfile = \"knee.seg.nrrd\"\n[[material]]\nname = \"tibia\"\n"
                     "color = [0.1, 0.2, 0.3]\n[[material]]\nname = \"bone\"\nlabel = 1\n",
                     "s.toml", dir.path()));
  ASSERT_EQ(scene.materials.size(), 2u);
  EXPECT_EQ(scene.materials[0].label, 4);
  EXPECT_TRUE(scene.materials[0].look.color.isApprox(Eigen::Vector3f(0.1f, 0.2f, 0.3f)));
  ASSERT_TRUE(scene.materials[0].look.field);
  EXPECT_FLOAT_EQ(scene.materials[0].look.field->Sample(Eigen::Vector3d(-1, -1, 0)), 1.0f);
  EXPECT_EQ(scene.materials[1].look.name, "bone");
  EXPECT_TRUE(scene.materials[1].look.color.isApprox(Eigen::Vector3f(0.9f, 0.8f, 0.7f)));
  // A name that is no segment is refused, listing the segments.
  EXPECT_THAT(
      [&] {
        LoadScene(
            ParseSceneText("[volume]\nfile = \"knee.seg.nrrd\"\n[[material]]\n"
                           "name = \"patella\"\n",
                           "s.toml", dir.path()));
      },
      ::testing::ThrowsMessage<InputError>(
          HasSubstr("material 'patella' has no label and names no segment of this file (its "
                    "segments: 'femur', 'tibia')")));
}

TEST(SceneParser, DefaultSceneParses) {
  const std::filesystem::path file =
      std::filesystem::path(SUPERZ_SOURCE_DIR) / "scenes" / "default.toml";
  const SceneDescription s = ParseSceneFile(file);
  EXPECT_TRUE(s.probe.has_value());
  EXPECT_TRUE(s.device.has_value());
  EXPECT_FALSE(s.materials.empty());
}

// The probe-frame benchmark's scene: the default knee in mm (the phantom scales with the grid's
// smallest extent, 256 x 0.5 = 128 mm as 128 x 1 mm) at 512², with the 2.5 x 45 mm probe.
TEST(SceneParser, KneeLargeSceneParses) {
  const SceneDescription s =
      ParseSceneFile(std::filesystem::path(SUPERZ_SOURCE_DIR) / "scenes" / "knee_large.toml");
  ASSERT_TRUE(s.volume.phantom.has_value());
  const PhantomSpec& phantom = *s.volume.phantom;
  EXPECT_DOUBLE_EQ((phantom.size.cast<double>().cwiseProduct(phantom.spacing)).minCoeff(), 128.0);
  EXPECT_NEAR(double(phantom.size.prod()), 25.5e6, 0.5e6);
  EXPECT_EQ(s.camera.width, 512);
  ASSERT_TRUE(s.probe.has_value());
  EXPECT_DOUBLE_EQ(s.probe->shape.radius, 2.5);
  EXPECT_DOUBLE_EQ(s.probe->shape.length, 45.0);
  EXPECT_NEAR(double(MakeProbeMesh(s.probe->shape).num_triangles()), 1160, 20);
  EXPECT_TRUE(s.device.has_value());
}

TEST(SceneParser, ASixtyThousandPartDottedKeyIsAQuickClearError) {
  // toml++ nests a table per part and overflowed its stack.
  std::string key = "a";
  for (int i = 1; i < 60000; ++i) key += ".a";
  const auto start = std::chrono::steady_clock::now();
  const std::string e = ErrorOf(std::string(kScene) + key + " = 1\n");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
  EXPECT_THAT(e, HasSubstr("scene.toml:17:127: nesting deeper than 64 levels (key parts, tables, "
                           "arrays); expected at most SUPERZ_MAX_NESTING_DEPTH = 64"));
  EXPECT_THAT(ErrorOf(std::string(kScene) + "x = " + std::string(5000, '[') + "\n"),
              HasSubstr("nesting deeper than 64 levels"));
  EXPECT_THAT(
      ErrorOf(kScene, {key + "=1"}),
      HasSubstr("found a key of 60000 parts, expected at most SUPERZ_MAX_NESTING_DEPTH = 64"));
  EXPECT_THAT(ErrorOf(kScene, {"render.delta=" + std::string(100, '[') + std::string(100, ']')}),
              HasSubstr("found a value nested deeper than 64 levels"));
}

TEST(SceneParser, MaterialsAreCappedAndDuplicatesFoundInLinearTime) {
  std::string many = "[volume]\nphantom = \"knee\"\n";
  for (int i = 0; i < 65535; ++i)
    many += "[[material]]\nname = \"m" + std::to_string(i) +
            "\"\nlabel = " + std::to_string(1 + i % 5) + "\n";
  auto start = std::chrono::steady_clock::now();
  EXPECT_THAT(ErrorOf(many), HasSubstr("scene.toml:3:1: material: found 65535 [[material]] "
                                       "entries, expected at most SUPERZ_MAX_MATERIALS = 4096"));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  // At the cap, a duplicate at the end is found (comparing each name with every earlier one
  // took 11.5 s for 65,535 materials).
  std::string at_cap = "[volume]\nphantom = \"knee\"\n";
  for (int i = 0; i < 4096; ++i)
    at_cap += "[[material]]\nname = \"m" + std::to_string(i == 4095 ? 7 : i) + "\"\nlabel = 1\n";
  start = std::chrono::steady_clock::now();
  EXPECT_THAT(ErrorOf(at_cap), HasSubstr("duplicate material name 'm7'"));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
}

TEST(SceneParser, DurationIsCapped) {
  for (const char* d : {"1e6", "1e300"})
    EXPECT_THAT(ErrorOf(std::string(kScene) + "[sim]\nduration = " + d + "\n"),
                HasSubstr("sim.duration: found " +
                          std::string(d == std::string("1e6") ? "1000000" : "1e+300") +
                          " s, expected at most SUPERZ_MAX_DURATION_S = 86400 s"));
  EXPECT_THAT(ErrorOf(std::string(kScene) + "[sim]\nduration = 86400\n"), HasSubstr("no error"));
}

TEST(SceneParser, FifosAreRefusedAtOnce) {
  const testing::TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "scene.toml").c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo((dir / "t.csv").c_str(), 0600), 0);
  const auto scene = testing::RunBounded([&] { ParseSceneFile(dir / "scene.toml"); }, 5.0);
  ASSERT_TRUE(scene.finished) << "blocked on the FIFO";
  EXPECT_THAT(scene.message,
              HasSubstr("scene.toml: file: found a FIFO (named pipe), expected a scene file"));
  const std::string text =
      std::string(kScene) + "[device]\nkind = \"trajectory\"\ntrajectory = \"t.csv\"\n";
  const auto trajectory =
      testing::RunBounded([&] { ParseSceneText(text, "s.toml", dir.path()); }, 5.0);
  ASSERT_TRUE(trajectory.finished) << "blocked on the FIFO";
  EXPECT_THAT(trajectory.message,
              HasSubstr("device.trajectory: " + (dir / "t.csv").string() +
                        ": file: found a FIFO (named pipe), expected a trajectory file"));
}

}  // namespace
}  // namespace superz
