// The fast cast (index-space walk, macro cells, closed-form runs of uniform samples) against the
// cast as DESIGN.md §4 defines it: every sample classified at its world point through
// MaterialClassifier, one by one. The segments must be the same: the same samples in each (exact
// depths and counts) and the same accumulated terms.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "superz/render/classification.h"
#include "superz/render/internal/ray_samples.h"
#include "superz/render/superz_builder.h"
#include "tests/support/analytic_volumes.h"
#include "tests/support/test_cameras.h"

namespace superz {
namespace {

bool Similar(double a, double b, const RenderSettings& st) {
  if (st.criterion == SegmentCriterion::kLinear) return std::abs(b - a) < st.delta;
  const double la = std::log1p(-a), lb = std::log1p(-b);
  if (std::isinf(la) && std::isinf(lb)) return true;
  return std::abs(lb - la) < st.delta;
}

// One pixel's segments, sample by sample.
std::vector<SuperZSegment> NaiveCast(const std::vector<RenderMaterial>& mats, const Camera& camera,
                                     const RenderSettings& st, int x, int y) {
  const Ray ray = camera.PixelCentreRay(x, y);
  const double s_max = RayFarDistance(camera, ray);
  std::vector<SuperZSegment> out;
  for (std::size_t m = 0; m < mats.size(); ++m) {
    const MaterialClassifier cls(mats[m], st);
    const SampleRange range = RaySampleRange(ray, cls.bounds(), st.step, s_max);
    bool open = false;
    double prev = 0, acc = 0, tau = 0, sd = 0, ss = 0;
    long first = 0, n = 0;
    auto close = [&](long end) {
      if (open)
        out.push_back({SampleDepth(first, st.step, ray), SampleDepth(end, st.step, ray), float(tau),
                       float(sd), float(ss), std::uint16_t(m), std::uint16_t(n)});
      open = false;
    };
    for (long k = range.k0; k <= range.k1; ++k) {
      const Eigen::Vector3d p = ray.origin + (double(k) * st.step) * ray.direction;
      const SampleClass s = cls.Classify(p, ray.direction);
      const double a = s.alpha;
      if (a <= 0.0 || a < st.alpha_min) {
        close(k);
        continue;
      }
      if (open && (!Similar(prev, a, st) || n == 65535)) close(k);
      if (!open) {
        open = true;
        first = k;
        n = 0;
        acc = tau = sd = ss = 0;
      }
      const double w = (1.0 - acc) * a;
      sd += w * s.diffuse;
      ss += w * s.specular;
      acc += w;
      tau += a >= 1.0 ? std::numeric_limits<double>::infinity() : -std::log1p(-a);
      ++n;
      prev = a;
    }
    close(range.k1 + 1);
  }
  std::stable_sort(out.begin(), out.end(), [](const SuperZSegment& a, const SuperZSegment& b) {
    return a.z_front < b.z_front || (a.z_front == b.z_front && a.material < b.material);
  });
  return out;
}

void ExpectSameAsNaive(const std::vector<RenderMaterial>& mats, const Camera& camera,
                       const RenderSettings& st, const std::string& what,
                       bool expect_skipping = true) {
  SuperZBuilder builder(camera, st, {.threads = 2});
  const SuperZBuffer b = builder.Build(mats);
  std::size_t segments = 0;
  for (int y = 0; y < camera.height(); ++y)
    for (int x = 0; x < camera.width(); ++x) {
      const std::vector<SuperZSegment> want = NaiveCast(mats, camera, st, x, y);
      const std::size_t p = std::size_t(y) * camera.width() + x;
      const std::size_t i0 = b.offset[p];
      ASSERT_EQ(b.offset[p + 1] - i0, want.size()) << what << " pixel " << x << "," << y;
      for (std::size_t i = 0; i < want.size(); ++i) {
        const SuperZSegment got = b.segment(i0 + i), w = want[i];
        const std::string at = what + " pixel " + std::to_string(x) + "," + std::to_string(y) +
                               " segment " + std::to_string(i);
        ASSERT_EQ(got.material, w.material) << at;
        ASSERT_EQ(got.z_front, w.z_front) << at;
        ASSERT_EQ(got.z_back, w.z_back) << at;
        ASSERT_EQ(got.count, w.count) << at;
        if (std::isinf(w.tau)) {
          ASSERT_TRUE(std::isinf(got.tau)) << at;
        } else {
          ASSERT_NEAR(got.tau, w.tau, 1e-5 * std::max(1.0f, w.tau)) << at;
        }
        ASSERT_NEAR(got.shade_diffuse, w.shade_diffuse, 1e-5) << at;
        ASSERT_NEAR(got.shade_specular, w.shade_specular, 1e-5) << at;
      }
      segments += want.size();
    }
  EXPECT_GT(segments, std::size_t(camera.width()));  // the scene is seen
  // The shortcuts were taken: the test would not see them otherwise.
  if (expect_skipping) {
    EXPECT_GT(builder.last_stats().skipped_samples, 0u) << what;
  }
  EXPECT_GT(builder.last_stats().uniform_samples, 0u) << what;
}

// A bone (uniform interior, anti-aliased surface), a thin soft shell, an opaque ball and a
// transfer-function material over a smooth intensity ball.
std::vector<RenderMaterial> Scene() {
  std::vector<RenderMaterial> mats;
  mats.push_back(testing::BoneMaterial(
      testing::BoneField({16, 16, 15}, 7.5, 8.0, 32, Eigen::Vector3d::Zero()), 0.8));
  mats.push_back(testing::Material(
      "shell",
      testing::Sampled(testing::Cube(32, 1.0, {0, 0, 0}),
                       [](const Eigen::Vector3d& p) {
                         return std::clamp(
                             1.5 - std::abs((p - Eigen::Vector3d(15, 16, 17)).norm() - 12.0), 0.0,
                             1.0);
                       }),
      {0.9f, 0.6f, 0.5f}, 0.1));
  mats.push_back(testing::Material("opaque", testing::Ball(32, 1.0, {22, 10, 22}, 4.0),
                                   {0.2f, 0.3f, 0.9f}, 1.0));
  RenderMaterial tf = testing::Material(
      "intensity",
      testing::Sampled(testing::Cube(32, 1.0, {0, 0, 0}),
                       [](const Eigen::Vector3d& p) {
                         return 100.0 *
                                std::exp(-(p - Eigen::Vector3d(9, 20, 9)).squaredNorm() / 30.0);
                       }),
      {0.3f, 0.9f, 0.3f}, 1.0);
  tf.transfer.points = {{20.0f, 0.0f}, {40.0f, 0.3f}, {70.0f, 0.3f}, {90.0f, 0.0f}};
  mats.push_back(tf);
  return mats;
}

TEST(FastCast, SegmentsEqualTheSampleBySampleCast) {
  const std::vector<RenderMaterial> mats = Scene();
  CameraSpec oblique = testing::CubeCamera(32.0, 24).spec();
  oblique.from = {-20, -40, 50};
  oblique.at = {16, 16, 16};
  oblique.view_width = 44;
  CameraSpec perspective = oblique;
  perspective.projection = Projection::kPerspective;
  perspective.fov_deg = 35;
  perspective.near = 10;
  const std::vector<std::pair<std::string, Camera>> cameras = {
      {"front", testing::CubeCamera(32.0, 24)},
      {"oblique", Camera(oblique)},
      {"perspective", Camera(perspective)}};
  for (const auto& [name, camera] : cameras)
    for (const double delta : {0.0, 0.25, 1.0})
      for (const SegmentCriterion criterion :
           {SegmentCriterion::kLinear, SegmentCriterion::kOptical})
        for (const double alpha_min : {0.0, 0.005}) {
          RenderSettings st;
          st.step = 0.5;
          st.delta = delta;
          st.criterion = criterion;
          st.alpha_min = alpha_min;
          ExpectSameAsNaive(mats, camera, st,
                            name + " delta " + std::to_string(delta) + " " + ToString(criterion) +
                                " alpha_min " + std::to_string(alpha_min));
        }
}

TEST(FastCast, LongUniformRunsSplitAtTheSampleCap) {
  // 24 mm of uniform material at 1/4096 mm steps: about 98000 samples a ray, past the 65535 a
  // segment holds, 16 mm of them in uniform cells summed in closed form.
  const std::vector<RenderMaterial> mats = {
      testing::Material("slab", testing::Box(32, 1.0, {4, 4, 4}, {27, 27, 27}), {1, 1, 1}, 0.001)};
  CameraSpec spec = testing::CubeCamera(32.0, 3).spec();
  spec.view_width = 6;  // all three rays a side through the slab's uniform core
  const Camera camera(spec);
  RenderSettings st;
  st.step = 1.0 / 4096;
  st.alpha_min = 0.0;
  st.delta = 1.0;
  ExpectSameAsNaive(mats, camera, st, "slab", false);  // the slab's box is the whole range
  SuperZBuilder builder(camera, st);
  const SuperZBuffer b = builder.Build(mats);
  EXPECT_GT(builder.last_stats().uniform_samples, 9 * 60000u);
  EXPECT_GE(b.offset[5] - b.offset[4], 2u);  // the centre pixel's run is split
}

TEST(FastCast, DeepSegmentsKeepAFiniteOpticalDepth) {
  // 56 mm at opacity 1 − 1e-10 per mm: an optical depth of ~1300 per ray, whose transmittance
  // (e^−1300) underflows a double: tau must stay the finite sum, which a transparency of 0.001
  // still sees through (e^−1.3).
  const std::vector<RenderMaterial> mats = {testing::Material(
      "dense", testing::Box(64, 1.0, {4, 4, 4}, {59, 59, 59}), {1, 1, 1}, 1.0 - 1e-10)};
  CameraSpec spec = testing::CubeCamera(64.0, 3).spec();
  spec.view_width = 6;
  const Camera camera(spec);
  RenderSettings st;
  st.delta = 1.0;
  ExpectSameAsNaive(mats, camera, st, "dense", false);
  const SuperZBuffer b = SuperZBuilder(camera, st).Build(mats);
  const float tau = b.tau[b.offset[4]];
  EXPECT_TRUE(std::isfinite(tau));
  EXPECT_GT(tau, 1000.0f);
}

}  // namespace
}  // namespace superz
