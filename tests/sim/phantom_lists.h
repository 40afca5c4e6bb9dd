#pragma once
// Super-z lists of a 64³ phantom (1 mm voxels) seen along +y at 0.55 mm a pixel with
// half-millimetre steps, the default scene's sampling, and their contact queries: the fixture of
// the contact and proxy tests, which check them against the phantom's analytic shape.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "superz/render/superz_builder.h"
#include "superz/sim/list_contact.h"
#include "superz/sim/scene.h"

namespace superz::testing {

/** The sphere phantom's centre and radius at 64³, 1 mm (0.3 · 64 mm). */
inline const Eigen::Vector3d kSphereCentre(31.5, 31.5, 31.5);
constexpr double kSphereRadius = 19.2;

struct PhantomLists {
  /** `materials`: the scene's [[material]] tables. */
  PhantomLists(const std::string& phantom, const std::string& materials, double delta = 1.0) {
    scene = std::make_unique<SceneModel>(
        LoadScene(ParseSceneText("[volume]\nphantom = \"" + phantom + "\"\nsize = [64, 64, 64]\n" +
                                     materials + R"(
[camera]
from = [31.5, -100.0, 31.5]
at = [31.5, 31.5, 31.5]
view_width = 70.0
[render]
width = 128
height = 128
step = 0.5
delta = )" + std::to_string(delta) + "\n",
                                 "phantom.toml", ".")));
    camera = std::make_unique<Camera>(scene->description.camera);
    looks = RenderMaterials(*scene);
    SuperZBuilder builder(*camera, scene->description.render);
    buffer = builder.Build(looks);
    contact = std::make_unique<ListContact>(buffer, *camera, looks);
  }
  std::unique_ptr<SceneModel> scene;
  std::unique_ptr<Camera> camera;
  std::vector<RenderMaterial> looks;
  SuperZBuffer buffer;
  std::unique_ptr<ListContact> contact;
};

inline double AngleDegrees(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  constexpr double kPi = 3.14159265358979323846;
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / kPi;
}

}  // namespace superz::testing
