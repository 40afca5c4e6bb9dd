#pragma once
// A run's heads-up display for its preview and contact sheet, and `view`'s window: the frame as
// rendered (and a side camera's view beside it, when the scene has one), an arrow at the probe's
// tip along the force (projected on each image), and a strip below them with the time, the force
// and its magnitude, the material in contact and the events (yield, saturation).

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>

#include "app/picture_canvas.h"
#include "superz/render/camera.h"
#include "superz/render/image.h"

namespace superz {

/** What a frame's display says: the haptic state after the frame's last step. */
struct FrameHud {
  double t = 0;                                       // s
  bool has_device = false;                            // false: no forces to show
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();  // N, the force the device output
  Eigen::Vector3d tip_W = Eigen::Vector3d::Zero();    // mm, the probe's tip as the frame drew it
  std::string contact;         // the material the tip's proxy presses on; empty: none
  int spheres_in_contact = 0;  // of the probe's contact spheres, those whose proxy presses
  int spheres_inside = 0;      // those inside tissue they punctured (its drag)
  bool yielded = false;        // a puncture within the last kHudEventHold s
  bool saturated = false;      // the device scaled a force down to its maximum, same window
};

/** How long an event stays on the display after it happened, s (a frame alone is too brief). */
constexpr double kHudEventHold = 0.5;
/** Height of the strip below the frame, pixels. */
constexpr int kHudHeight = 50;
/** Arrow length per newton of force across the image, pixels (capped at kHudArrowMax). */
constexpr double kHudArrowPixelsPerNewton = 40.0, kHudArrowMax = 80.0;

/** Between views side by side, pixels. */
constexpr int kHudViewGap = 4;

/** A frame as one camera saw it. */
struct HudView {
  const Image* frame = nullptr;
  const Camera* camera = nullptr;  // projects the arrow onto the frame
};

/** The width of `views` side by side, kHudViewGap apart, pixels. */
int HudViewsWidth(std::span<const HudView> views);

/** What the probe touches: "contact: skin (2 spheres)" (the tip's proxy presses on skin), "contact:
 * shaft (1 sphere)" (only other spheres press), "inside punctured tissue (3 spheres)" (their drag),
 * both joined by "; ", or "no contact". */
std::string ContactLine(const FrameHud& hud);

/** "t 1.234 s   |F| 0.423 N": the contact sheet's label of a frame. */
std::string HudSummary(const FrameHud& hud);

/** Draws the views left to right from (0, 0), each with its arrow, and the strip below them
 * across their width, onto `canvas` (at least HudViewsWidth × (tallest + kHudHeight)). */
void DrawFramesWithHud(PictureCanvas& canvas, std::span<const HudView> views, const FrameHud& hud);
/** One view: `frame` seen by `camera`. */
void DrawFrameWithHud(PictureCanvas& canvas, const Image& frame, const FrameHud& hud,
                      const Camera& camera);

}  // namespace superz
