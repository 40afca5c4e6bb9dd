#include "superz/sim/god_object.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/sim/phantom_lists.h"

namespace superz {
namespace {

using testing::AngleDegrees;
using testing::PhantomLists;

const Eigen::Vector3d& kCentre = testing::kSphereCentre;
constexpr double kRadius = testing::kSphereRadius;
constexpr double kProbe = 1.5;  // contact sphere radius, mm

const PhantomLists& Sphere() {
  static const PhantomLists lists("sphere", "[[material]]\nname = \"bone\"\nlabel = 1\n");
  return lists;
}

// The Fig. 28 concentric shells; the outer one (25.6 mm down to 17.9 mm from the centre) is
// nearly transparent, like skin.
const PhantomLists& Shells() {
  static const PhantomLists lists(
      "spheres",
      "[[material]]\nname = \"inner\"\nlabel = 1\n[[material]]\nname = \"middle\"\nlabel = 2\n"
      "[[material]]\nname = \"outer\"\nlabel = 3\nopacity = 0.04\n");
  return lists;
}

// Drives the goal from `from` to `to` in `steps` equal steps and returns the last contact.
ProxyContact Drive(GodObject* proxy, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                   int steps) {
  ProxyContact c;
  for (int i = 1; i <= steps; ++i) c = proxy->Update(from + (to - from) * (double(i) / steps));
  return c;
}

// The device sphere pressed `depth` mm below the surface along −n, from outside along n: the
// proxy rests on the surface and the spring (proxy − device) points out along n with length
// `depth`, from the front, obliquely, from the side and from behind the bone.
TEST(GodObject, PushesOutOfTheSurfaceFromEverySide) {
  const std::vector<ProxyMaterial> materials = {ProxyMaterial{}};
  for (const Eigen::Vector3d& n :
       {Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0.5, -0.866, 0),
        Eigen::Vector3d(0.643, -0.766, 0.0), Eigen::Vector3d(0, 0.766, -0.643),
        Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(-0.5, 0.866, 0)}) {
    for (double depth : {1.0, 2.0}) {
      SCOPED_TRACE(::testing::Message() << "normal " << n.transpose() << " depth " << depth);
      GodObject proxy(*Sphere().contact, materials, kProbe, 0.5);
      const Eigen::Vector3d outside = kCentre + (kRadius + kProbe + 3) * n;
      const Eigen::Vector3d pressed = kCentre + (kRadius + kProbe - depth) * n;
      proxy.Reset(outside);
      const ProxyContact c = Drive(&proxy, outside, pressed, 40);
      ASSERT_TRUE(c.in_contact);
      const Eigen::Vector3d spring = proxy.position() - pressed;
      EXPECT_GT(spring.dot(n), 0) << "the force points into the bone";
      // Within 5° and 10 % of k·depth, the targets for surfaces up to 60° from the view,
      // but for the volume's own error: the box-filtered occupancy's trilinear 0.5-isosurface,
      // which the lists follow, lies up to 0.09 mm inside the sphere (0.088 at the poles, where
      // its surface falls 0.3 voxel past a voxel centre).
      EXPECT_LT(AngleDegrees(spring, n), 5.0);
      EXPECT_NEAR(spring.norm(), depth, std::max(0.1 * depth, 0.11));
    }
  }
}

// A goal 10 mm past the surface in one step (5 m/s at 2 kHz) stops on the surface it crossed.
TEST(GodObject, AFastMoveStopsAtTheFirstSurface) {
  const PhantomLists& shells = Shells();
  // Only the outer shell (25.6 mm down to 17.9 mm from the centre) blocks.
  ProxyMaterial open, skin;
  open.rigid = false;
  open.yield_force = 0;
  const std::vector<ProxyMaterial> materials = {open, open, skin};
  GodObject proxy(*shells.contact, materials, kProbe, 0.5);
  const Eigen::Vector3d n(0.6, -0.8, 0);
  const Eigen::Vector3d outside = kCentre + (25.6 + kProbe + 1) * n;
  proxy.Reset(outside);
  const ProxyContact c = proxy.Update(outside - 10.0 * n);
  ASSERT_TRUE(c.in_contact);
  EXPECT_EQ(c.material, 2);
  EXPECT_NEAR((proxy.position() - kCentre).norm(), 25.6 + kProbe, 0.35);
}

// A penetrable material holds until the normal force k·depth passes its yield force, then lets
// the proxy through (counted once); a rigid one never yields.
TEST(GodObject, YieldsAtTheYieldForceAndNotBelow) {
  ProxyMaterial skin;
  skin.stiffness = 0.1;
  skin.yield_force = 0.8;
  skin.rigid = false;
  const std::vector<ProxyMaterial> materials = {skin};
  GodObject proxy(*Sphere().contact, materials, kProbe, 0.5);
  const Eigen::Vector3d n(0.34, -0.94, 0);
  const Eigen::Vector3d touch = kCentre + (kRadius + kProbe) * n.normalized();
  proxy.Reset(touch + 2 * n.normalized());
  double largest = 0;
  int yields = 0;
  for (int i = 0; i < 200; ++i) {  // 0.1 mm a step, 20 mm in all
    const Eigen::Vector3d goal = touch - 0.1 * i * n.normalized();
    const ProxyContact c = proxy.Update(goal);
    if (c.yielded_material == 0) {
      ++yields;
      EXPECT_GT(skin.stiffness * c.penetration, skin.yield_force);
      EXPECT_LT(skin.stiffness * c.penetration, skin.yield_force + skin.stiffness * 0.4);
    } else if (c.in_contact) {
      largest = std::max(largest, skin.stiffness * c.penetration);
    }
  }
  EXPECT_EQ(yields, 1);
  EXPECT_LE(largest, skin.yield_force);
  EXPECT_GT(largest, 0.7 * skin.yield_force);
  EXPECT_TRUE(proxy.punctured(0));

  ProxyMaterial bone;
  bone.stiffness = 0.1;
  const std::vector<ProxyMaterial> rigid = {bone};
  GodObject hard(*Sphere().contact, rigid, kProbe, 0.5);
  hard.Reset(touch + 2 * n.normalized());
  const ProxyContact c = Drive(&hard, touch, touch - 15 * n.normalized(), 150);
  EXPECT_TRUE(c.in_contact);
  EXPECT_EQ(c.yielded_material, -1);
  EXPECT_NEAR(c.penetration, 15, 0.5);
}

// A puncture leaves a tunnel: a sphere that follows the first through it, as the shaft follows
// the tip, passes without puncturing again; one beside the tunnel punctures for itself, and so
// does a follower when the proxies keep no holes.
TEST(GodObject, AFollowerPassesThroughTheTunnelOfAPuncture) {
  ProxyMaterial skin;
  skin.stiffness = 0.1;
  skin.yield_force = 0.8;
  skin.rigid = false;
  const std::vector<ProxyMaterial> materials = {skin};
  const Eigen::Vector3d n(0.34, -0.94, 0.0);
  const Eigen::Vector3d beside = Eigen::Vector3d(0.94, 0.34, 0.0) * (3 * kProbe);
  auto press = [&](GodObject* proxy, const Eigen::Vector3d& offset) {
    const Eigen::Vector3d outside = kCentre + (kRadius + kProbe + 2) * n + offset;
    proxy->Reset(outside);
    int yields = 0;
    double largest = 0;
    for (int i = 1; i <= 140; ++i) {  // 0.1 mm a step, 12 mm below the surface at the end
      const ProxyContact c = proxy->Update(outside - 0.1 * i * n);
      yields += c.yielded_material == 0;
      if (c.in_contact) largest = std::max(largest, skin.stiffness * c.penetration);
    }
    return std::pair(yields, largest);
  };
  PunctureHoles holes;
  GodObject tip(*Sphere().contact, materials, kProbe, 0.5, &holes);
  EXPECT_EQ(press(&tip, Eigen::Vector3d::Zero()).first, 1);
  EXPECT_EQ(holes.size(), 1);
  GodObject shaft(*Sphere().contact, materials, kProbe, 0.5, &holes);
  const auto [shaft_yields, shaft_force] = press(&shaft, Eigen::Vector3d::Zero());
  EXPECT_EQ(shaft_yields, 0);
  EXPECT_EQ(shaft_force, 0.0) << "the tunnel offers no resistance";
  GodObject aside(*Sphere().contact, materials, kProbe, 0.5, &holes);
  EXPECT_EQ(press(&aside, beside).first, 1) << "outside the tunnel the skin is whole";
  GodObject alone(*Sphere().contact, materials, kProbe, 0.5);
  EXPECT_EQ(press(&alone, Eigen::Vector3d::Zero()).first, 1) << "no holes kept, no tunnel";
}

// Through a shell and back by the same way: the tunnel reaches through the shell, so the way out
// is open; without it the shell's inner surface would have to be punctured again from inside.
TEST(GodObject, LeavesByTheTunnelItMade) {
  const PhantomLists& shells = Shells();
  ProxyMaterial open, skin;
  open.rigid = false;
  open.yield_force = 0;
  skin.stiffness = 0.1;
  skin.yield_force = 0.8;
  skin.rigid = false;
  const std::vector<ProxyMaterial> materials = {open, open, skin};
  const Eigen::Vector3d n(0.6, -0.8, 0);
  const Eigen::Vector3d outside = kCentre + (25.6 + kProbe + 2) * n;
  const Eigen::Vector3d deep = kCentre + 12.0 * n;  // in the middle shell, past the outer one
  for (const bool keep_holes : {true, false}) {
    SCOPED_TRACE(keep_holes ? "with holes" : "without holes");
    PunctureHoles holes;
    GodObject proxy(*shells.contact, materials, kProbe, 0.5, keep_holes ? &holes : nullptr);
    proxy.Reset(outside);
    int outer_yields = 0;
    const int steps = 200;
    for (int i = 1; i <= 2 * steps; ++i) {  // in, then out along the same line
      const double s = i <= steps ? double(i) / steps : double(2 * steps - i) / steps;
      const ProxyContact c = proxy.Update(outside + s * (deep - outside));
      outer_yields += c.yielded_material == 2;
    }
    EXPECT_EQ(outer_yields, keep_holes ? 1 : 2);
    EXPECT_NEAR((proxy.position() - outside).norm(), 0.0, 1e-9) << "back where it started";
  }
}

// Dragged sideways while pressed 2 mm in, the proxy sticks while the pull is inside μ·depth and
// then slips with a tangential lag of μ·depth.
TEST(GodObject, CoulombFrictionSticksThenSlips) {
  ProxyMaterial bone;
  bone.friction = 0.3;
  const std::vector<ProxyMaterial> materials = {bone};
  GodObject proxy(*Sphere().contact, materials, kProbe, 0.5);
  const Eigen::Vector3d n(0, -1, 0), t(0, 0, 1);
  const Eigen::Vector3d pressed = kCentre + (kRadius + kProbe - 2) * n;
  proxy.Reset(pressed + 4 * n);
  Drive(&proxy, pressed + 4 * n, pressed, 20);
  const Eigen::Vector3d rest = proxy.position();
  const ProxyContact small = proxy.Update(pressed + 0.3 * t);  // pull 0.3 < μ·2 = 0.6 mm
  EXPECT_TRUE(small.sticking);
  EXPECT_LT((proxy.position() - rest).norm(), 1e-9);
  ProxyContact c;
  for (int i = 1; i <= 30; ++i) c = proxy.Update(pressed + (0.3 + 0.1 * i) * t);
  EXPECT_FALSE(c.sticking);
  // The lag in the contact's tangent plane (which tilts as the proxy slides over the sphere).
  const Eigen::Vector3d spring = proxy.position() - (pressed + 3.3 * t);
  const Eigen::Vector3d lag = spring - spring.dot(c.normal_W) * c.normal_W;
  EXPECT_LT(lag.dot(t), 0) << "behind the goal";
  EXPECT_NEAR(lag.norm(), 0.3 * c.penetration, 0.05);
}

// Starting inside the bone, the proxy is put on the surface, so the force is felt at once.
TEST(GodObject, StartsOnTheSurfaceWhenResetInside) {
  const std::vector<ProxyMaterial> materials = {ProxyMaterial{}};
  GodObject proxy(*Sphere().contact, materials, kProbe, 0.5);
  const Eigen::Vector3d n(0.2, -0.98, 0);
  const Eigen::Vector3d inside = kCentre + (kRadius - 2) * n.normalized();
  proxy.Reset(inside);
  // Within the lists' accuracy near the pole (a quarter millimetre, plus the push's tolerance).
  EXPECT_NEAR((proxy.position() - kCentre).norm(), kRadius + kProbe, 0.4);
  const ProxyContact c = proxy.Update(inside);
  EXPECT_TRUE(c.in_contact);
  EXPECT_NEAR(c.penetration, 2 + kProbe, 0.4);
}

TEST(GodObject, NonFiniteGoalLeavesTheProxyWhereItIs) {
  const std::vector<ProxyMaterial> materials = {ProxyMaterial{}};
  GodObject proxy(*Sphere().contact, materials, kProbe, 0.5);
  const Eigen::Vector3d p = kCentre + Eigen::Vector3d(0, -30, 0);
  proxy.Reset(p);
  const ProxyContact c = proxy.Update(Eigen::Vector3d(NAN, 0, 0));
  EXPECT_FALSE(c.in_contact);
  EXPECT_EQ(proxy.position(), p);
}

}  // namespace
}  // namespace superz
