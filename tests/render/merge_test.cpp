#include "superz/render/merge.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "superz/base/check.h"
#include "superz/geometry/mesh.h"
#include "superz/geometry/phantom.h"
#include "superz/render/compositor.h"
#include "superz/render/mesh_reference.h"
#include "superz/render/superz_builder.h"
#include "tests/support/analytic_volumes.h"
#include "tests/support/test_cameras.h"

namespace superz {
namespace {

using ::testing::HasSubstr;

struct Seg {
  float z_front, z_back;
  double alpha;
  float red;  // premultiplied red before the look (shade_diffuse with a red look)
  std::uint16_t material = 0;
};

// A buffer of pixels in a row, each with its own segments; materials: 0 red, 1 blue.
SuperZBuffer MakeBuffer(const std::vector<std::vector<Seg>>& pixels) {
  SuperZBuffer b;
  b.width = int(pixels.size());
  b.height = 1;
  b.offset.push_back(0);
  for (const auto& list : pixels) {
    for (const Seg& s : list) {
      b.z_front.push_back(s.z_front);
      b.z_back.push_back(s.z_back);
      b.tau.push_back(float(-std::log1p(-s.alpha)));
      b.shade_diffuse.push_back(s.red);
      b.shade_specular.push_back(0);
      b.material.push_back(s.material);
      b.count.push_back(1);
    }
    b.offset.push_back(std::uint32_t(b.z_front.size()));
  }
  b.material_rects = {PixelRect::Full(b.width, 1), PixelRect::Full(b.width, 1)};
  return b;
}

std::vector<MaterialLook> RedBlue() {
  MaterialLook red, blue;
  red.color = {1, 0, 0};
  blue.color = {0, 0, 1};
  return {red, blue};
}

// One green fragment per listed depth at pixel x (others none).
FragmentLayers Fragments(int width, int x, const std::vector<float>& depths, float alpha) {
  FragmentLayers f;
  f.rect = PixelRect::Full(width, 1);
  f.layers = int(depths.size());
  f.depth.assign(std::size_t(width) * depths.size(), FragmentLayers::kNone);
  f.rgba.assign(f.depth.size() * 4, 0.0f);
  for (std::size_t l = 0; l < depths.size(); ++l) {
    const std::size_t q = f.Index(int(l), x, 0);
    f.depth[q] = depths[l];
    f.rgba[4 * q + 1] = alpha;
    f.rgba[4 * q + 3] = alpha;
  }
  return f;
}

struct Acc {
  double r = 0, g = 0, b = 0, a = 0;
  void Over(double ar, double ag, double ab, double aa) {
    r += (1 - a) * ar;
    g += (1 - a) * ag;
    b += (1 - a) * ab;
    a += (1 - a) * aa;
  }
};

void ExpectPixel(const Image& image, int x, const Acc& e, const char* what) {
  const float* p = image.pixel(x, 0);
  EXPECT_NEAR(p[0], e.r, 1e-6) << what;
  EXPECT_NEAR(p[1], e.g, 1e-6) << what;
  EXPECT_NEAR(p[2], e.b, 1e-6) << what;
  EXPECT_NEAR(p[3], e.a, 1e-6) << what;
}

TEST(Merge, ExactSplitsASegmentAtAFragmentPaperPutsItBehind) {
  const SuperZBuffer buffer = MakeBuffer({{{20, 21, 0.5, 0.5f}}});
  const FragmentLayers f = Fragments(1, 0, {20.5f}, 0.5f);
  Merger merger(buffer);
  RenderSettings settings;
  Image image(1, 1);
  settings.merge = MergeMethod::kExact;
  const MergeStats stats = merger.Merge(buffer, RedBlue(), settings, f, {0, 0, 1, 1}, image);
  EXPECT_EQ(stats.fragments, 1u);
  EXPECT_EQ(stats.segments, 1u);
  const double half = 1 - std::sqrt(0.5);  // each half of α 0.5 (DESIGN §5)
  Acc exact;
  exact.Over(half, 0, 0, half);
  exact.Over(0, 0.5, 0, 0.5);
  exact.Over(half, 0, 0, half);
  ExpectPixel(image, 0, exact, "exact");
  settings.merge = MergeMethod::kPaper;
  merger.Merge(buffer, RedBlue(), settings, f, {0, 0, 1, 1}, image);
  Acc paper;
  paper.Over(0.5, 0, 0, 0.5);
  paper.Over(0, 0.5, 0, 0.5);
  ExpectPixel(image, 0, paper, "paper: the segment is a surface at its z_front");
}

// The exact merge walks the lane layout's pieces in float where a pixel's segments do not
// overlap, and falls back to CompositeExactPixel (double) where they do: both agree with the
// double primitive on every case of a fragment against a segment.
TEST(Merge, ExactOnLanesEqualsTheDoublePrimitive) {
  const double inf_alpha = 1.0;  // τ = +inf
  const std::vector<std::vector<Seg>> lists = {
      {{20, 21, 0.5, 0.5f}},                                // a fragment inside
      {{20, 21, 0.5, 0.5f}},                                // at z_front: in front of it
      {{20, 21, 0.5, 0.5f}},                                // at z_back: behind it
      {{20, 21, 0.5, 0.5f}, {22, 24, 0.7, 0.3f, 1}},        // two fragments in two segments
      {{20, 24, 0.9, 0.8f}},                                // two fragments in one segment
      {{20, 21, inf_alpha, 0.9f}, {22, 23, 0.4, 0.2f, 1}},  // inside a fully opaque segment
      {{20, 21, 0.5, 0.5f, 1}, {21, 22, 0.6, 0.4f}},        // hidden material split, touching
      {{20, 22, 0.5, 0.5f}, {21, 23, 0.6, 0.1f, 1}},        // overlapping: the double path
      {{19, 19, 0.3, 0.2f}, {20, 21, 0.5, 0.5f}},           // a point segment at a fragment
      {{30, 31, 0.5, 0.5f}},                                // the fragment in front of all
      {}};                                                  // fragments only
  const std::vector<std::vector<float>> depths = {
      {20.25f}, {20.0f}, {21.0f},         {20.5f, 23.5f}, {21.0f, 22.5f}, {20.5f},
      {20.5f},  {21.5f}, {19.0f, 20.75f}, {10.0f},        {5.0f, 6.0f}};
  const SuperZBuffer buffer = MakeBuffer(lists);
  const int width = buffer.width;
  FragmentLayers f;
  f.rect = PixelRect::Full(width, 1);
  f.layers = 2;
  f.depth.assign(std::size_t(width) * 2, FragmentLayers::kNone);
  f.rgba.assign(f.depth.size() * 4, 0.0f);
  for (int x = 0; x < width; ++x)
    for (std::size_t l = 0; l < depths[x].size(); ++l) {
      const std::size_t q = f.Index(int(l), x, 0);
      f.depth[q] = depths[x][l];
      f.rgba[4 * q + 1] = 0.4f;  // green, α 0.4
      f.rgba[4 * q + 3] = 0.4f;
    }
  std::vector<MaterialLook> looks = RedBlue();
  for (const double t : {1.0, 0.5, 0.0}) {
    looks[1].transparency = t;
    RenderSettings settings;
    Merger merger(buffer);
    Image image(width, 1);
    const MergeStats stats = merger.Merge(buffer, looks, settings, f, f.rect, image);
    EXPECT_EQ(stats.fragments, 15u);
    PixelScratch scratch;
    std::vector<LookedSegment> looked;
    for (int x = 0; x < width; ++x) {
      Compositor::LookSegments(buffer, looks, x, 0, looked);
      std::vector<Fragment> frags;
      for (float d : depths[x]) frags.push_back({d, 0, 0.4f, 0, 0.4f});
      const PixelRgba e = CompositeExactPixel(looked, frags, settings.early_termination, scratch);
      const float* p = image.pixel(x, 0);
      EXPECT_NEAR(p[0], e.r, 2e-6) << "pixel " << x << ", t " << t;
      EXPECT_NEAR(p[1], e.g, 2e-6) << "pixel " << x << ", t " << t;
      EXPECT_NEAR(p[2], e.b, 2e-6) << "pixel " << x << ", t " << t;
      EXPECT_NEAR(p[3], e.a, 2e-6) << "pixel " << x << ", t " << t;
    }
  }
}

TEST(Merge, PaperPlanesAndTheOverlappingHull) {
  // Pixel 0's two segments share one slab of the planes {0, 2, 5, 30, 40, inf}: the paper
  // composites both before a fragment that lies between them (Fig. 26b); exact does not.
  const SuperZBuffer buffer = MakeBuffer({{{10, 10.5f, 0.5, 0.5f}, {12, 13, 0.4, 0.4f, 1}},
                                          {{2, 3, 0.2, 0.2f}, {5, 6, 0.2, 0.2f}},
                                          {{30, 31, 0.2, 0.2f}, {40, 41, 0.2, 0.2f}}});
  Merger merger(buffer);
  EXPECT_THAT(merger.planes(),
              ::testing::ElementsAre(0.0f, 2.0f, 5.0f, 30.0f, 40.0f, FragmentLayers::kNone));
  const FragmentLayers f = Fragments(3, 0, {11.0f}, 0.5f);
  RenderSettings settings;
  Image image(3, 1);
  settings.merge = MergeMethod::kPaper;
  merger.Merge(buffer, RedBlue(), settings, f, {0, 0, 1, 1}, image);
  Acc paper;
  paper.Over(0.5, 0, 0, 0.5);
  paper.Over(0, 0, 0.4, 0.4);
  paper.Over(0, 0.5, 0, 0.5);
  ExpectPixel(image, 0, paper, "paper");
  settings.merge = MergeMethod::kExact;
  merger.Merge(buffer, RedBlue(), settings, f, {0, 0, 1, 1}, image);
  Acc exact;
  exact.Over(0.5, 0, 0, 0.5);
  exact.Over(0, 0.5, 0, 0.5);
  exact.Over(0, 0, 0.4, 0.4);
  ExpectPixel(image, 0, exact, "exact");
  // A fragment in front of the hull of its slab goes first in both.
  const FragmentLayers front = Fragments(3, 0, {7.0f}, 0.5f);
  settings.merge = MergeMethod::kPaper;
  merger.Merge(buffer, RedBlue(), settings, front, {0, 0, 1, 1}, image);
  Acc first;
  first.Over(0, 0.5, 0, 0.5);
  first.Over(0.5, 0, 0, 0.5);
  first.Over(0, 0, 0.4, 0.4);
  ExpectPixel(image, 0, first, "paper, fragment in front");
  // A hidden material sends no hull: with the red segment hidden, the fragment at 11 lies in
  // front of the blue one.
  std::vector<MaterialLook> looks = RedBlue();
  looks[0].transparency = 0;
  merger.Merge(buffer, looks, settings, f, {0, 0, 1, 1}, image);
  Acc hidden;
  hidden.Over(0, 0.5, 0, 0.5);
  hidden.Over(0, 0, 0.4, 0.4);
  ExpectPixel(image, 0, hidden, "paper, hidden material");
}

TEST(Merge, TransparencyFollowsTheCompositeMode) {
  const SuperZBuffer buffer = MakeBuffer({{{20, 21, 0.5, 0.5f}}});
  const FragmentLayers none = Fragments(1, 0, {}, 0.5f);
  std::vector<MaterialLook> looks = RedBlue();
  looks[0].transparency = 0.5;
  Merger merger(buffer);
  Compositor compositor;
  for (CompositeMode mode : {CompositeMode::kPaper, CompositeMode::kExact})
    for (MergeMethod merge : {MergeMethod::kPaper, MergeMethod::kExact}) {
      RenderSettings settings;
      settings.mode = mode;
      settings.merge = merge;
      Image merged(1, 1), composited(1, 1);
      merger.Merge(buffer, looks, settings, none, {0, 0, 1, 1}, merged);
      compositor.Composite(buffer, looks, settings, composited);
      for (int c = 0; c < 4; ++c)
        EXPECT_NEAR(merged.rgba[c], composited.rgba[c], 1e-6)
            << ToString(mode) << " " << ToString(merge) << " " << c;
    }
}

TEST(Merge, LeavesPixelsOutsideTheRectangleAndRejectsBadInput) {
  const SuperZBuffer buffer = MakeBuffer({{{20, 21, 0.5, 0.5f}}, {{20, 21, 0.5, 0.5f}}, {}});
  Merger merger(buffer);
  Image image(3, 1);
  std::fill(image.rgba.begin(), image.rgba.end(), 7.0f);
  const MergeStats stats = merger.Merge(buffer, RedBlue(), RenderSettings{},
                                        Fragments(3, 1, {1.0f}, 1.0f), {1, 0, 2, 1}, image);
  EXPECT_EQ(stats.pixels, 1u);
  for (int c = 0; c < 4; ++c) {
    EXPECT_EQ(image.pixel(0, 0)[c], 7.0f);
    EXPECT_EQ(image.pixel(2, 0)[c], 7.0f);
  }
  EXPECT_FLOAT_EQ(image.pixel(1, 0)[1], 1.0f) << "an opaque fragment in front hides the volume";
  Image wrong(2, 1);
  EXPECT_THAT(
      [&] {
        merger.Merge(buffer, RedBlue(), {}, FragmentLayers{}, {0, 0, 1, 1}, wrong);
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr("image is 2x1, the buffer 3x1")));
  EXPECT_THAT(
      [&] {
        merger.Merge(buffer, {RedBlue().data(), 1}, {}, FragmentLayers{}, {0, 0, 1, 1}, image);
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr("1 material looks for a buffer of 2")));
}

#ifdef SUPERZ_HAS_OSMESA
// A sphere interpenetrating a translucent bone: the merge against the per-sample reference with
// exact ray-mesh hits.
struct SphereInBone {
  Camera camera{testing::FrontSpec(36, 64, 64)};
  RenderSettings settings;
  std::vector<RenderMaterial> materials;
  std::vector<MeshObject> objects;
  Eigen::Isometry3d X_WB{Eigen::Translation3d(2, -4, 3)};

  SphereInBone(double bone_opacity, double sphere_opacity, double delta) {
    settings.delta = delta;
    materials = {testing::BoneMaterial(testing::BoneField({0, 0, 0}, 6, 11, 40, {-20, -20, -20}),
                                       bone_opacity)};
    MeshObject sphere;
    sphere.name = "sphere";
    sphere.mesh = std::make_shared<Mesh>(MakeSphereMesh(6, 1200));
    sphere.material.opacity = sphere_opacity;
    objects = {sphere};
  }

  // Mean absolute error (all channels) and mean opacity error of the merge against the reference.
  int pixels_off = 0;  // pixels of the last Error() whose summed channel error exceeds 1e-4
  std::pair<double, double> Error(MergeMethod merge) {
    settings.merge = merge;
    SuperZBuilder builder(camera, settings, {.threads = 2});
    const SuperZBuffer buffer = builder.Build(materials);
    const std::vector<MaterialLook> looks = LooksOf(materials);
    Rasterizer raster(camera, settings.light_direction, objects);
    FragmentLayers f;
    raster.Rasterize(std::span(&X_WB, 1), PixelRect::Full(64, 64), &f);
    Merger merger(buffer);
    Image merged(64, 64);
    merger.Merge(buffer, looks, settings, f, PixelRect::Full(64, 64), merged);
    MeshReference meshes(camera, settings.light_direction, objects);
    const Image reference = RenderReferenceWithGeometry(
        camera, settings, materials, looks, settings.mode, meshes, std::span(&X_WB, 1),
        {.apply_alpha_min = true, .threads = 2}, PixelRect::Full(64, 64));
    double sum = 0, sum_alpha = 0;
    pixels_off = 0;
    for (std::size_t i = 0; i < merged.rgba.size(); i += 4) {
      double pixel = 0;
      for (std::size_t c = 0; c < 4; ++c) {
        const double e = std::abs(double(merged.rgba[i + c]) - reference.rgba[i + c]);
        pixel += e;
        if (c == 3) sum_alpha += e;
      }
      sum += pixel;
      pixels_off += pixel > 1e-4;
    }
    return {sum / double(merged.rgba.size()), sum_alpha / (64.0 * 64.0)};
  }
};

TEST(Merge, ExactSphereInBoneMatchesTheReference) {
  SphereInBone scene(0.3, 1.0, 1.0);
  const auto [mae, alpha_error] = scene.Error(MergeMethod::kExact);
  EXPECT_LE(mae, 1e-3);
  EXPECT_LE(alpha_error, 1e-3);
  std::cout << "exact MAE " << mae << "\n";
  // δ = 0 keeps every sample: the merge is the reference up to float rounding, except at a
  // few silhouette pixels where the rasterizer's sub-pixel snapping and the exact ray disagree
  // about a grazing ray.
  SphereInBone fine(0.3, 1.0, 0.0);
  EXPECT_LE(fine.Error(MergeMethod::kExact).first, 2e-4);
  EXPECT_LE(fine.pixels_off, 3);
}

TEST(Merge, SphereInPhantomBarMatchesTheReference) {
  // The procedural phantom's bar as bone (48^3 at 1 mm: radius 5.76 mm about the vertical axis
  // through C = 23.5 mm), a sphere mesh centred on its front surface.
  const Phantom phantom = MakePhantom({PhantomKind::kBar, Eigen::Vector3i::Constant(48)});
  ASSERT_EQ(phantom.materials.size(), 1u);
  const Eigen::Vector3d C = Eigen::Vector3d::Constant(23.5);
  SphereInBone scene(0.5, 1.0, 1.0);
  scene.camera = Camera([&] {
    CameraSpec s = scene.camera.spec();
    s.from = C + Eigen::Vector3d(0, -150, 0);
    s.at = C;
    s.view_width = 30;
    return s;
  }());
  scene.materials = {
      testing::BoneMaterial(std::make_shared<ScalarVolume>(phantom.materials[0].occupancy), 0.5)};
  scene.X_WB =
      Eigen::Translation3d(C + Eigen::Vector3d(1, -5.76, 4)) * Eigen::Isometry3d::Identity();
  for (double opacity : {1.0, 0.5}) {
    scene.objects[0].material.opacity = opacity;
    const auto [mae, alpha_error] = scene.Error(MergeMethod::kExact);
    EXPECT_LE(mae, 1e-3) << "probe opacity " << opacity;
    std::cout << "phantom bar, probe opacity " << opacity << ": exact MAE " << mae << "\n";
  }
}

TEST(Merge, TranslucentSphereWithLayersMatchesTheReference) {
  SphereInBone scene(0.3, 0.5, 1.0);
  const auto [mae, alpha_error] = scene.Error(MergeMethod::kExact);
  EXPECT_LE(mae, 1e-3);
  // The paper's merge puts fragments inside a segment behind it: its colours err, much more
  // (opacity alone does not depend on the order).
  const auto [paper_mae, paper_alpha] = scene.Error(MergeMethod::kPaper);
  EXPECT_GT(paper_mae, 1.5 * mae);
  EXPECT_LE(paper_alpha, 1e-3);
  std::cout << "exact MAE " << mae << ", paper MAE " << paper_mae << "\n";
  RecordProperty("exact_mae", std::to_string(mae));
  RecordProperty("paper_mae", std::to_string(paper_mae));
}
#endif

}  // namespace
}  // namespace superz
