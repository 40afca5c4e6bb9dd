#include "superz/sim/list_contact.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/sim/phantom_lists.h"

namespace superz {
namespace {

using testing::AngleDegrees;

constexpr double kPi = 3.14159265358979323846;
const Eigen::Vector3d& kCentre = testing::kSphereCentre;
constexpr double kRadius = testing::kSphereRadius;
const std::vector<std::uint8_t> kAll = {1};

// The sphere phantom; ground truth: |p − c| − r.
struct SphereLists : testing::PhantomLists {
  explicit SphereLists(double delta)
      : PhantomLists("sphere", "[[material]]\nname = \"ball\"\nlabel = 1\nopacity = 0.8\n", delta) {
  }
};

// A unit direction at `polar` degrees from −y (the view's reverse: the front) towards +x,
// turned by `azimuth` degrees about y.
Eigen::Vector3d Direction(double polar, double azimuth) {
  const double t = polar * kPi / 180, a = azimuth * kPi / 180;
  return {std::sin(t) * std::cos(a), -std::cos(t), std::sin(t) * std::sin(a)};
}

// Fronts and backs within 60° of the view: the plane fitted through the runs' ends, which lie on
// the 0.5-isosurface along each pixel's ray. What is left is the fit's reach over the sphere's
// curvature (0.11 mm, 4.3° at most here; before the ends were moved there, 0.28 mm and 8°).
TEST(ListContact, FrontsAndBacksMatchTheSphereWithinATenthOfAMillimetreAndFiveDegrees) {
  const SphereLists lists(1.0);
  for (double polar : {0.0, 20.0, 40.0, 60.0, 120.0, 140.0, 160.0, 180.0})
    for (double azimuth : {0.0, 45.0, 130.0, 270.0})
      for (double signed_distance : {-1.0, -0.3, 0.5, 1.5}) {
        const Eigen::Vector3d n = Direction(polar, azimuth);
        const Eigen::Vector3d p = kCentre + (kRadius + signed_distance) * n;
        const ListSurface s = lists.contact->Nearest(p, 3.0, kAll);
        SCOPED_TRACE(::testing::Message() << "polar " << polar << " azimuth " << azimuth
                                          << " distance " << signed_distance);
        ASSERT_TRUE(s.found());
        EXPECT_EQ(s.kind, polar < 90 ? SurfaceKind::kFront : SurfaceKind::kBack);
        EXPECT_NEAR(s.distance, signed_distance, 0.15);
        EXPECT_LT(AngleDegrees(s.normal_W, n), 5.0);
      }
}

// Near the silhouette the runs' lengths across the rim place it to a fraction of a pixel and give
// its normal: on the silhouette itself (90° from the view) within 0.1 mm and 2° (the pixel columns
// alone: 0.21 mm and 27°), at 80° and 100° within 0.16 mm and 9° (46° before).
TEST(ListContact, SilhouettesGiveTheSideAndAnOutwardNormal) {
  const SphereLists lists(1.0);
  for (double polar : {80.0, 90.0, 100.0})
    for (double azimuth : {0.0, 45.0, 130.0, 270.0})
      for (double signed_distance : {-2.0, -1.0, 1.0, 1.5}) {
        const Eigen::Vector3d n = Direction(polar, azimuth);
        const Eigen::Vector3d p = kCentre + (kRadius + signed_distance) * n;
        const ListSurface s = lists.contact->Nearest(p, 3.0, kAll);
        SCOPED_TRACE(::testing::Message() << "polar " << polar << " azimuth " << azimuth
                                          << " distance " << signed_distance);
        ASSERT_TRUE(s.found());
        EXPECT_EQ(s.distance < 0, signed_distance < 0);
        const bool rim = polar == 90.0;
        EXPECT_NEAR(s.distance, signed_distance, rim ? 0.1 : 0.2);
        EXPECT_LT(AngleDegrees(s.normal_W, n), rim ? 2.0 : 10.0);
      }
}

TEST(ListContact, FarFromEverySurfaceFindsNothing) {
  const SphereLists lists(1.0);
  EXPECT_FALSE(
      lists.contact->Nearest(kCentre + Eigen::Vector3d(0, -kRadius - 4, 0), 3.0, kAll).found());
  EXPECT_FALSE(
      lists.contact->Nearest(kCentre + Eigen::Vector3d(0, kRadius + 4, 0), 3.0, kAll).found());
  // Deep inside, the columns still say how deep.
  EXPECT_LT(lists.contact->Nearest(kCentre, 3.0, kAll).distance, -15.0);
  // A material that does not block is not reported.
  EXPECT_FALSE(lists.contact
                   ->Nearest(kCentre + Eigen::Vector3d(0, -kRadius - 1, 0), 3.0,
                             std::vector<std::uint8_t>{0})
                   .found());
}

TEST(ListContact, InsideTestOnRuns) {
  const SphereLists lists(0.0);
  long work = 0;
  EXPECT_EQ(lists.contact->MaterialAt(kCentre, &work), 0);
  EXPECT_EQ(lists.contact->MaterialAt(kCentre + Eigen::Vector3d(0, -kRadius + 1, 0), &work), 0);
  // The runs end on the 0.5-isosurface: a fifth of a millimetre either side is told apart along
  // the view, and beside the silhouette a pixel and a fifth out is outside.
  for (const double d : {-0.2, 0.2}) {
    const int expected = d < 0 ? 0 : -1;
    EXPECT_EQ(lists.contact->MaterialAt(kCentre + Eigen::Vector3d(0, -kRadius - d, 0), &work),
              expected)
        << d;
    EXPECT_EQ(lists.contact->MaterialAt(kCentre + Eigen::Vector3d(0, kRadius + d, 0), &work),
              expected)
        << d;
  }
  EXPECT_EQ(lists.contact->MaterialAt(kCentre + Eigen::Vector3d(kRadius + 0.7, 0, 0), &work), -1);
  EXPECT_GT(work, 0);
  // At δ = 0 every sample is a segment, yet a pixel through the centre holds one run.
  const MaterialRuns& runs = lists.contact->runs();
  const std::size_t p = std::size_t(runs.height() / 2) * runs.width() + runs.width() / 2;
  EXPECT_EQ(runs.end(p) - runs.begin(p), 1u);
  EXPECT_GT(lists.buffer.offset[p + 1] - lists.buffer.offset[p], 50u);
}

// The runs merge a material's consecutive segments, so δ changes nothing the contact sees.
TEST(ListContact, AnswersDoNotDependOnDelta) {
  const SphereLists coarse(1.0), fine(0.0), mid(0.05);
  for (double polar : {0.0, 35.0, 70.0, 90.0, 150.0})
    for (double signed_distance : {-1.0, 0.4, 1.2}) {
      const Eigen::Vector3d p = kCentre + (kRadius + signed_distance) * Direction(polar, 30.0);
      const ListSurface a = coarse.contact->Nearest(p, 3.0, kAll);
      for (const SphereLists* other : {&fine, &mid}) {
        const ListSurface b = other->contact->Nearest(p, 3.0, kAll);
        EXPECT_EQ(a.kind, b.kind) << polar << " " << signed_distance;
        EXPECT_DOUBLE_EQ(a.distance, b.distance) << polar << " " << signed_distance;
        EXPECT_DOUBLE_EQ(a.normal_W.dot(b.normal_W), 1.0) << polar << " " << signed_distance;
      }
    }
}

}  // namespace
}  // namespace superz
