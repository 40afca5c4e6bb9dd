#include "superz/devices/waypoint_script.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "superz/base/check.h"

namespace superz {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using ::testing::HasSubstr;

std::string ErrorOf(const std::string& text) {
  try {
    ParseWaypointScript(text, "s.waypoints");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return "";
}

TEST(WaypointScript, ParsesStatementsAndWaypoints) {
  const WaypointScript script = ParseWaypointScript(
      "# a comment\n"
      "preset falcon\n"
      "rate 100   # Hz\n"
      "seed 42\n"
      "tremor 0\n"
      "centre 1 2 3\n"
      "\n"
      "0   0 0 0   0.7071067811865476 0.7071067811865476 0 0\n"
      "1.5 10 0 0\n",
      "s.waypoints");
  EXPECT_EQ(script.preset, "falcon");
  EXPECT_EQ(script.rate, 100);
  EXPECT_EQ(script.seed, 42u);
  EXPECT_EQ(script.tremor, 0);
  EXPECT_EQ(script.WorkspaceCentre(), Vector3d(1, 2, 3));
  ASSERT_EQ(script.waypoints.size(), 2u);
  // A waypoint without a rotation keeps the previous one's.
  EXPECT_NEAR(script.waypoints[1].R_W.angularDistance(
                  Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()))),
              0, 1e-12);
}

TEST(WaypointScript, MinimumJerkBetweenWaypoints) {
  const WaypointScript script = ParseWaypointScript("0 0 0 0\n2 10 -4 0\n3 10 -4 0\n", "s");
  // At rest and exact at each waypoint.
  for (double t : {0.0, 2.0, 3.0}) {
    const HandPose pose = script.PoseAt(t);
    EXPECT_EQ(pose.v_W, Vector3d::Zero()) << t;
  }
  EXPECT_EQ(script.PoseAt(2.0).p_W, Vector3d(10, -4, 0));
  // Symmetric: halfway in time is halfway in space, at the peak speed 1.875 · distance / time.
  const HandPose mid = script.PoseAt(1.0);
  EXPECT_NEAR((mid.p_W - Vector3d(5, -2, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR(mid.v_W.norm(), 1.875 * std::sqrt(116.0) / 2.0, 1e-9);
  // s(0.25) = 10/64 − 15/256 + 6/1024.
  const double s = 10.0 / 64 - 15.0 / 256 + 6.0 / 1024;
  EXPECT_NEAR(script.PoseAt(0.5).p_W.x(), 10 * s, 1e-12);
  // The speed is the derivative of the position.
  const double h = 1e-6;
  const Vector3d numeric = (script.PoseAt(0.7 + h).p_W - script.PoseAt(0.7 - h).p_W) / (2 * h);
  EXPECT_NEAR((numeric - script.PoseAt(0.7).v_W).norm(), 0, 1e-6);
  // Hold, then clamped after the end.
  EXPECT_EQ(script.PoseAt(2.5).p_W, Vector3d(10, -4, 0));
  EXPECT_EQ(script.PoseAt(9.0).p_W, Vector3d(10, -4, 0));
  EXPECT_EQ(script.WorkspaceCentre(), Vector3d(5, -2, 0));
}

TEST(WaypointScript, BadInputNamesLineAndColumn) {
  EXPECT_THAT(ErrorOf("0 0 0 0\nspeed 3\n"),
              HasSubstr("s.waypoints:2:1: unknown statement 'speed'"));
  EXPECT_THAT(ErrorOf("0 0 0\n"),
              HasSubstr("s.waypoints:1:6: waypoint has 3 values; expected 4 (T X Y Z) or 8"));
  EXPECT_THAT(ErrorOf("0 0 0 0 1 0\n"), HasSubstr("s.waypoints:1:11: waypoint has 6 values"));
  EXPECT_THAT(ErrorOf("0 0 0 0 1 0 0 0 9\n"), HasSubstr("s.waypoints:1:17: waypoint has 9 values"));
  EXPECT_THAT(ErrorOf("0 0 nan 0\n"),
              HasSubstr("s.waypoints:1:5: waypoint y: found 'nan', expected a finite number"));
  EXPECT_THAT(ErrorOf("0 0 0 zero\n"),
              HasSubstr("s.waypoints:1:7: waypoint z: expected a number, found 'zero'"));
  EXPECT_THAT(
      ErrorOf("0 0 0 0\n1 1 1 1\n1 2 2 2\n"),
      HasSubstr("s.waypoints:3:1: waypoint time 1 is not after the previous one, 1 (line 2)"));
  EXPECT_THAT(ErrorOf("1 0 0 0\n0.5 1 1 1\n"),
              HasSubstr("s.waypoints:2:1: waypoint time 0.5 is not after the previous one, 1"));
  EXPECT_THAT(ErrorOf("0 0 0 0 2 0 0 0\n"),
              HasSubstr("s.waypoints:1:9: waypoint quaternion has norm 2, expected 1"));
  EXPECT_THAT(ErrorOf("# nothing\n\n"), HasSubstr("s.waypoints:1:1: no waypoints"));
  EXPECT_THAT(ErrorOf("rate 0\n0 0 0 0\n"), HasSubstr("s.waypoints:1:6: rate 0 must be positive"));
  EXPECT_THAT(ErrorOf("rate\n"), HasSubstr("s.waypoints:1:5: 'rate' takes 1 value(s), found 0"));
  EXPECT_THAT(ErrorOf("seed -3\n"),
              HasSubstr("s.waypoints:1:6: seed: expected an unsigned integer"));
  EXPECT_THAT(ErrorOf("tremor -0.1\n"), HasSubstr("s.waypoints:1:8: tremor -0.1 must be >= 0"));
  EXPECT_THAT(ErrorOf("centre 1 2\n"), HasSubstr("s.waypoints:1:11: 'centre' takes 3 value(s)"));
}

TEST(WaypointScript, NearUnitQuaternionIsNormalisedWithWarning) {
  std::vector<std::string> warnings;
  const WaypointScript script = ParseWaypointScript("0 0 0 0 1.002 0 0 0\n", "s", &warnings);
  EXPECT_NEAR(script.waypoints[0].R_W.norm(), 1.0, 1e-15);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("s:1:9: waypoint quaternion has norm 1.002"));
}

TEST(WaypointScript, MissingFile) {
  EXPECT_THROW(ReadWaypointScript("/nonexistent/x.waypoints"), InputError);
}

TEST(WaypointScript, SpansPastTheDurationCapAreRefused) {
  EXPECT_THAT(ErrorOf("0 0 0 0\n1e6 1 0 0\n"),
              HasSubstr("waypoint time 1e6 is 1000000 s after the first; expected a span of at "
                        "most SUPERZ_MAX_DURATION_S = 86400 s"));
  EXPECT_THAT(ErrorOf("0 0 0 0\n1e300 1 0 0\n"), HasSubstr("SUPERZ_MAX_DURATION_S = 86400 s"));
}

}  // namespace
}  // namespace superz
