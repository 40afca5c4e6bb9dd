#include "sim/contact_query.h"

#include <gtest/gtest.h>

#include "render/superz_builder.h"
#include "sim/scene.h"

namespace superz {
namespace {

// A sphere phantom of radius 0.3·32 = 9.6 mm centred at (15.5, 15.5, 15.5), seen along +y.
class ContactQueryTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new SceneModel(LoadScene(ParseSceneText(R"(
[volume]
phantom = "sphere"
size = [32, 32, 32]
[[material]]
name = "ball"
label = 1
[camera]
from = [15.5, -50.0, 15.5]
at = [15.5, 15.5, 15.5]
view_width = 40.0
[render]
width = 80
height = 80
step = 0.25
)",
                                                     "sphere.toml", ".")));
    camera_ = new Camera(scene_->description.camera);
    SuperZBuilder builder(*camera_, scene_->description.render);
    buffer_ = new SuperZBuffer(builder.Build(RenderMaterials(*scene_)));
  }
  static void TearDownTestSuite() {
    delete buffer_;
    delete camera_;
    delete scene_;
  }
  static const Eigen::Vector3d kCentre;
  static constexpr double kRadius = 9.6;
  static SceneModel* scene_;
  static Camera* camera_;
  static SuperZBuffer* buffer_;
};
const Eigen::Vector3d ContactQueryTest::kCentre{15.5, 15.5, 15.5};
SceneModel* ContactQueryTest::scene_ = nullptr;
Camera* ContactQueryTest::camera_ = nullptr;
SuperZBuffer* ContactQueryTest::buffer_ = nullptr;

TEST_F(ContactQueryTest, PointOutsideTouchesNothing) {
  const Eigen::Vector3d p = kCentre - Eigen::Vector3d(0, kRadius + 2, 0);
  EXPECT_FALSE(QuerySuperZ(*buffer_, *camera_, p).inside);
  EXPECT_FALSE(QueryVolume(RenderMaterials(*scene_), *camera_, p).inside);
}

TEST_F(ContactQueryTest, BothQueriesAgreeJustBelowTheFrontSurface) {
  for (double depth : {0.5, 1.0, 1.5}) {
    const Eigen::Vector3d p = kCentre - Eigen::Vector3d(0, kRadius - depth, 0);
    const Contact s = QuerySuperZ(*buffer_, *camera_, p);
    const Contact v = QueryVolume(RenderMaterials(*scene_), *camera_, p);
    ASSERT_TRUE(s.inside) << depth;
    ASSERT_TRUE(v.inside) << depth;
    EXPECT_EQ(s.material, 0);
    EXPECT_EQ(v.material, 0);
    // The volume query finds the iso-surface to its resolution (plus the anti-aliasing of the
    // phantom); a segment starts where α first reaches alpha_min, up to a voxel and a ray step
    // before the iso-surface.
    EXPECT_NEAR(v.penetration, depth, 0.15) << depth;
    EXPECT_NEAR(s.penetration, depth, 1.0 + 0.25) << depth;
    EXPECT_GE(s.penetration, v.penetration - 0.25) << "fronts lie on or before the surface";
    // Out of the sphere, towards the viewer (-y).
    EXPECT_GT(s.normal_W.dot(-Eigen::Vector3d::UnitY()), 0.98) << s.normal_W.transpose();
    EXPECT_GT(v.normal_W.dot(-Eigen::Vector3d::UnitY()), 0.98) << v.normal_W.transpose();
    EXPECT_GT(s.work, 0);
  }
}

TEST_F(ContactQueryTest, SuperZNormalFollowsTheSurfaceOffAxis) {
  // A point under the front surface at 45° around the view axis: the normal tilts with it.
  const Eigen::Vector3d out = Eigen::Vector3d(std::sqrt(0.5), -std::sqrt(0.5), 0);
  const Eigen::Vector3d p = kCentre + (kRadius - 1.0) * out;
  const Contact s = QuerySuperZ(*buffer_, *camera_, p);
  ASSERT_TRUE(s.inside);
  EXPECT_GT(s.normal_W.dot(out), 0.95) << s.normal_W.transpose();
}

TEST_F(ContactQueryTest, PointBehindTheSphereIsOutside) {
  const Eigen::Vector3d p = kCentre + Eigen::Vector3d(0, kRadius + 1, 0);
  EXPECT_FALSE(QuerySuperZ(*buffer_, *camera_, p).inside);
}

}  // namespace
}  // namespace superz
