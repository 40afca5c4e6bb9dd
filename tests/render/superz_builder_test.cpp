#include "superz/render/superz_builder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "superz/base/check.h"
#include "superz/render/classification.h"
#include "superz/render/compositor.h"
#include "superz/render/reference_renderer.h"
#include "tests/support/analytic_volumes.h"
#include "tests/support/test_cameras.h"

namespace superz {
namespace {

using ::testing::HasSubstr;

void ExpectSameBuffer(const SuperZBuffer& a, const SuperZBuffer& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  EXPECT_EQ(a.offset, b.offset);
  EXPECT_EQ(a.z_front, b.z_front);
  EXPECT_EQ(a.z_back, b.z_back);
  EXPECT_EQ(a.tau, b.tau);
  EXPECT_EQ(a.shade_diffuse, b.shade_diffuse);
  EXPECT_EQ(a.shade_specular, b.shade_specular);
  EXPECT_EQ(a.material, b.material);
  EXPECT_EQ(a.count, b.count);
  EXPECT_EQ(a.shade_moments, b.shade_moments);
  EXPECT_EQ(a.moment, b.moment);
  EXPECT_EQ(a.material_rects, b.material_rects);
}

TEST(SuperZBuilder, UniformSphereOpacityFollowsChord) {
  // A ball of radius 8 mm, opacity 0.05 per mm, 0.5 mm voxels; pixel opacity = 1 − 0.95^chord.
  const double R = 8.0, per_mm = 0.05;
  std::vector<RenderMaterial> mats = {
      testing::Material("ball", testing::Ball(48, 0.5, {12, 12, 12}, R, 0.5), {1, 1, 1}, per_mm)};
  const Camera camera = testing::CubeCamera(24.0, 24);
  RenderSettings st;
  st.step = 0.1;
  st.alpha_min = 0.0;
  st.early_termination = 1.0;
  SuperZBuilder builder(camera, st);
  const SuperZBuffer buffer = builder.Build(mats);
  Compositor c;
  Image im;
  c.Composite(buffer, LooksOf(mats), st, im);
  int tested = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) {
      const Ray ray = camera.PixelCentreRay(x, y);
      const Eigen::Vector3d d = ray.origin - Eigen::Vector3d(12, 12, 12);
      const double r2 = d.squaredNorm() - std::pow(d.dot(ray.direction), 2);
      if (r2 > (R - 1) * (R - 1)) continue;
      const double chord = 2 * std::sqrt(R * R - r2);
      EXPECT_NEAR(im.pixel(x, y)[3], 1 - std::pow(1 - per_mm, chord), 4e-3) << x << "," << y;
      // δ = 1, linear: one segment through the ball.
      const std::size_t p = std::size_t(y) * 24 + x;
      EXPECT_EQ(buffer.offset[p + 1] - buffer.offset[p], 1u);
      ++tested;
    }
  EXPECT_GT(tested, 100);
}

TEST(SuperZBuilder, ListsSortedAndThreadCountDoesNotMatter) {
  const std::vector<RenderMaterial> mats = testing::TwoBalls();
  const Camera camera = testing::CubeCamera(24.0, 20);
  RenderSettings st;
  st.delta = 0.05;
  BuildOptions one;
  one.threads = 1;
  BuildOptions two;
  two.threads = 2;
  int calls = 0;
  two.progress = [&](int done, int total) {
    EXPECT_LE(done, total);
    ++calls;
  };
  const SuperZBuffer a = SuperZBuilder(camera, st, one).Build(mats);
  const SuperZBuffer b = SuperZBuilder(camera, st, two).Build(mats);
  ExpectSameBuffer(a, b);
  EXPECT_GT(calls, 0);
  ASSERT_GT(a.num_segments(), 0u);
  for (std::size_t p = 0; p < a.num_pixels(); ++p)
    for (std::uint32_t i = a.offset[p] + 1; i < a.offset[p + 1]; ++i)
      EXPECT_LE(a.z_front[i - 1], a.z_front[i]);
  for (std::size_t i = 0; i < a.num_segments(); ++i) {
    EXPECT_LT(a.z_front[i], a.z_back[i]);
    EXPECT_GT(a.tau[i], 0.0f);
    EXPECT_GE(a.count[i], 1);
  }
  ASSERT_TRUE(a.shade_moments);  // the default: 24 bytes a segment and the 12 of its moment
  EXPECT_GE(a.bytes(), a.num_segments() * 36);
  EXPECT_LT(a.bytes(), a.num_segments() * 36 + (a.num_pixels() + 1) * 4 + 64);
}

TEST(SuperZBuilder, DeltaControlsListLength) {
  const std::vector<RenderMaterial> mats = testing::TwoBalls();
  const Camera camera = testing::CubeCamera(24.0, 16);
  std::size_t last = std::size_t(-1);
  for (double delta : {0.0, 0.02, 0.1, 1.0}) {
    RenderSettings st;
    st.delta = delta;
    const std::size_t n = SuperZBuilder(camera, st).Build(mats).num_segments();
    EXPECT_LT(n, last) << "delta " << delta;
    last = n;
  }
  // δ = 0: one segment a sample; optical δ = 1 still splits steep ramps that linear merges.
  RenderSettings lin, opt;
  opt.criterion = SegmentCriterion::kOptical;
  lin.delta = opt.delta = 0.01;
  EXPECT_NE(SuperZBuilder(camera, lin).Build(mats).num_segments(),
            SuperZBuilder(camera, opt).Build(mats).num_segments());
}

TEST(SuperZBuilder, AlphaMinDropsFaintSamples) {
  std::vector<RenderMaterial> mats = {
      testing::Material("faint", testing::Ball(24, 1.0, {12, 12, 12}, 8), {1, 1, 1}, 0.004)};
  const Camera camera = testing::CubeCamera(24.0, 8);
  RenderSettings st;
  st.step = 1.0;  // α = 0.004 < alpha_min = 0.005
  EXPECT_EQ(SuperZBuilder(camera, st).Build(mats).num_segments(), 0u);
  st.alpha_min = 0.003;
  EXPECT_GT(SuperZBuilder(camera, st).Build(mats).num_segments(), 0u);
}

TEST(SuperZBuilder, EmptySpaceIsSkipped) {
  // A small ball in one corner of a large field: only rays through its box are sampled.
  std::vector<RenderMaterial> mats = {
      testing::Material("ball", testing::Ball(8, 1.0, {3.5, 3.5, 3.5}, 3), {1, 1, 1}, 0.5)};
  const Camera camera = testing::CubeCamera(64.0, 32);
  RenderSettings st;
  SuperZBuilder builder(camera, st);
  const SuperZBuffer b = builder.Build(mats);
  EXPECT_GT(b.num_segments(), 0u);
  // Full rays would take 32² × (640 mm / 0.5 mm) samples.
  EXPECT_LT(builder.last_stats().samples, 32u * 32u * 20u);
  EXPECT_LT(b.material_rects[0].area(), 32 * 32 / 4);
  // Nor are rays set up for the pixels outside the ball's projected box.
  const PixelRect reach = builder.ProjectBox(MaterialClassifier(mats[0], st).bounds());
  EXPECT_EQ(builder.last_stats().rays, std::size_t(reach.area()));
  EXPECT_LT(reach.area(), 32 * 32 / 4);
}

TEST(SuperZBuilder, PerspectiveDeltaZeroEqualsReference) {
  CameraSpec spec = testing::CubeCamera(24.0, 16).spec();
  spec.projection = Projection::kPerspective;
  spec.fov_deg = 20;
  spec.near = 5;
  const Camera camera(spec);
  const std::vector<RenderMaterial> mats = testing::TwoBalls();
  RenderSettings st;
  st.delta = 0;
  st.early_termination = 1.0;
  const SuperZBuffer b = SuperZBuilder(camera, st).Build(mats);
  Compositor c;
  Image im;
  c.Composite(b, LooksOf(mats), st, im);
  const Image ref = ReferenceRenderer(camera, st).Render(mats);
  double d = 0, amax = 0;
  for (std::size_t i = 0; i < im.rgba.size(); ++i)
    d = std::max(d, double(std::abs(im.rgba[i] - ref.rgba[i])));
  for (std::size_t i = 3; i < im.rgba.size(); i += 4) amax = std::max<double>(amax, im.rgba[i]);
  EXPECT_LT(d, 1e-5);
  EXPECT_GT(amax, 0.5);
}

TEST(SuperZBuilder, MovedObjectUpdateEqualsRebuild) {
  std::vector<RenderMaterial> mats = testing::TwoBalls();
  const Camera camera = testing::CubeCamera(24.0, 24);
  RenderSettings st;
  st.delta = 0.1;
  SuperZBuilder builder(camera, st);
  SuperZBuffer buffer = builder.Build(mats);
  mats[1].field = testing::Ball(24, 1.0, {16, 10, 9}, 5.0);  // moved and shrunk
  builder.Update(buffer, mats, 1);
  EXPECT_LT(builder.last_stats().recast_rect.area(), 24 * 24);
  const SuperZBuffer rebuilt = builder.Build(mats);
  ExpectSameBuffer(buffer, rebuilt);
}

TEST(SuperZBuilder, SculptInBoxUpdateEqualsRebuild) {
  std::vector<RenderMaterial> mats = testing::TwoBalls();
  const Camera camera = testing::CubeCamera(24.0, 24);
  RenderSettings st;
  SuperZBuilder builder(camera, st);
  SuperZBuffer buffer = builder.Build(mats);
  // Carve a hole into the red ball: voxels 5..8 in x, all y, 10..13 in z.
  auto carved = std::make_shared<ScalarVolume>(*mats[0].field);
  for (int k = 10; k <= 13; ++k)
    for (int j = 0; j < 24; ++j)
      for (int i = 5; i <= 8; ++i) carved->mutable_values()[carved->geometry().Index(i, j, k)] = 0;
  mats[0].field = carved;
  // Trilinear sampling reaches one voxel beyond the changed voxels.
  const Eigen::AlignedBox3d region(Eigen::Vector3d(4, -1, 9), Eigen::Vector3d(9, 24, 14));
  builder.Update(buffer, mats, 0, region);
  const PixelRect r = builder.last_stats().recast_rect;
  EXPECT_LT(r.area(), 24 * 24 / 4);
  const SuperZBuffer rebuilt = builder.Build(mats);
  ExpectSameBuffer(buffer, rebuilt);
}

// Each update records the pixels it may have changed, so that caches can follow a chain of them.
TEST(SuperZBuilder, UpdatesRecordTheirEdits) {
  std::vector<RenderMaterial> mats = testing::TwoBalls();
  SuperZBuilder builder(testing::CubeCamera(24.0, 24), RenderSettings{});
  SuperZBuffer buffer = builder.Build(mats);
  const std::uint64_t built = buffer.revision;
  EXPECT_TRUE(buffer.edits.empty());
  EXPECT_EQ(buffer.ChangedSince(built), PixelRect{});
  EXPECT_FALSE(buffer.ChangedSince(0));
  EXPECT_FALSE(buffer.ChangedSince(NewBufferRevision()));
  const Eigen::AlignedBox3d left(Eigen::Vector3d(2, -1, 2), Eigen::Vector3d(6, 24, 5)),
      right(Eigen::Vector3d(16, -1, 15), Eigen::Vector3d(20, 24, 19));
  builder.Update(buffer, mats, 0, left);
  const PixelRect a = builder.last_stats().recast_rect;
  const std::uint64_t once = buffer.revision;
  ASSERT_EQ(buffer.edits.size(), 1u);
  EXPECT_EQ(buffer.edits[0].from, built);
  EXPECT_EQ(buffer.edits[0].to, once);
  EXPECT_EQ(buffer.edits[0].rect, a);
  builder.Update(buffer, mats, 1, right);
  const PixelRect b = builder.last_stats().recast_rect;
  ASSERT_NE(a, b);
  EXPECT_EQ(buffer.ChangedSince(built), a.Union(b));
  EXPECT_EQ(buffer.ChangedSince(once), b);
  // Only the last kMaxEdits are kept.
  for (std::size_t i = 1; i < SuperZBuffer::kMaxEdits; ++i) builder.Update(buffer, mats, 1, right);
  EXPECT_EQ(buffer.edits.size(), SuperZBuffer::kMaxEdits);
  EXPECT_FALSE(buffer.ChangedSince(built));
  EXPECT_EQ(buffer.ChangedSince(once), b);
  // A revision set by hand breaks the chain; so does an update of a buffer of unknown revision.
  buffer.revision = NewBufferRevision();
  EXPECT_FALSE(buffer.ChangedSince(once));
  buffer.revision = 0;
  builder.Update(buffer, mats, 1, right);
  EXPECT_TRUE(buffer.edits.empty());
}

TEST(SuperZBuilder, RejectsBadSettings) {
  const Camera camera = testing::CubeCamera(24.0, 8);
  auto expect_error = [&](RenderSettings st, const std::string& what) {
    try {
      SuperZBuilder b(camera, st);
      ADD_FAILURE() << "accepted bad " << what;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(what));
    }
  };
  for (double v : {-0.1, 1.5, std::nan("")}) {
    RenderSettings st;
    st.delta = v;
    expect_error(st, "delta");
    st = RenderSettings();
    st.alpha_min = v;
    expect_error(st, "alpha_min");
  }
  RenderSettings st;
  st.step = 0;
  expect_error(st, "step");
  CameraSpec big = camera.spec();
  big.width = kMaxImageSide + 1;
  try {
    SuperZBuilder b{Camera(big), RenderSettings()};
    ADD_FAILURE() << "accepted a huge image";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("8193x8"));
  }
  CameraSpec zero = camera.spec();
  zero.width = 0;
  EXPECT_THROW(Camera{zero}, InputError);
}

TEST(SuperZBuilder, RejectsBadMaterial) {
  const Camera camera = testing::CubeCamera(24.0, 8);
  std::vector<RenderMaterial> mats = testing::TwoBalls();
  mats[1].opacity = 2.0;
  SuperZBuilder b(camera, RenderSettings());
  try {
    b.Build(mats);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("green"));
    EXPECT_THAT(e.what(), HasSubstr("opacity"));
  }
  mats[1].opacity = 0.5;
  mats[1].transparency = std::nan("");
  EXPECT_THROW(b.Build(mats), InputError);
  mats[1].transparency = 1;
  mats[1].field.reset();
  EXPECT_THROW(b.Build(mats), InputError);
}

}  // namespace
}  // namespace superz
