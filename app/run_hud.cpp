#include "app/run_hud.h"

#include <algorithm>
#include <cstdio>

namespace superz {
namespace {

const Eigen::Vector3f kStrip{0.008f, 0.008f, 0.008f};
const Eigen::Vector3f kInk{0.9f, 0.9f, 0.9f};
const Eigen::Vector3f kArrow{1.0f, 0.85f, 0.0f};  // yellow: none of the scenes' tissue colours
const Eigen::Vector3f kYield{1.0f, 0.45f, 0.0f};
const Eigen::Vector3f kSaturated{1.0f, 0.05f, 0.05f};
constexpr double kTextSize = 11;

// The force across the image from the tip: image +x is the camera's right, image +y its down.
// The view's left edge is at x0; the arrow stays on the view.
void DrawForceArrow(PictureCanvas& canvas, int x0, const FrameHud& hud, const Camera& camera) {
  if (!hud.has_device || hud.force_W.norm() <= 1e-4) return;
  const Eigen::Vector3d tip = camera.Project(hud.tip_W) + Eigen::Vector3d(x0, 0, 0);
  const Eigen::Vector2d across(hud.force_W.dot(camera.right()), -hud.force_W.dot(camera.up()));
  const double length = std::min(kHudArrowMax, kHudArrowPixelsPerNewton * across.norm());
  if (across.norm() <= 1e-9 || length < 3) return;
  const Eigen::Vector2d end = tip.head<2>() + across.normalized() * length;
  canvas.PushClip(x0, 0, camera.width(), camera.height());
  canvas.Line(tip.x(), tip.y(), end.x(), end.y(), kStrip, 4.0, 10.0);
  canvas.Line(tip.x(), tip.y(), end.x(), end.y(), kArrow, 2.0, 8.0);
  canvas.PopClip();
}

}  // namespace

std::string HudSummary(const FrameHud& hud) {
  char text[96];
  if (hud.has_device)
    std::snprintf(text, sizeof text, "t %.3f s   |F| %.3f N", hud.t, hud.force_W.norm());
  else
    std::snprintf(text, sizeof text, "t %.3f s", hud.t);
  return text;
}

std::string ContactLine(const FrameHud& hud) {
  auto spheres = [](int n) { return std::to_string(n) + (n == 1 ? " sphere" : " spheres"); };
  std::string line;
  if (!hud.contact.empty())
    line = "contact: " + hud.contact + " (" + spheres(hud.spheres_in_contact) + ")";
  else if (hud.spheres_in_contact > 0)  // the shaft presses, the tip is free
    line = "contact: shaft (" + spheres(hud.spheres_in_contact) + ")";
  if (hud.spheres_inside > 0)
    line += (line.empty() ? "" : "; ") + std::string("inside punctured tissue (") +
            spheres(hud.spheres_inside) + ")";
  return line.empty() ? "no contact" : line;
}

int HudViewsWidth(std::span<const HudView> views) {
  int width = 0;
  for (const HudView& v : views) width += v.frame->width;
  return width + kHudViewGap * std::max(0, int(views.size()) - 1);
}

void DrawFrameWithHud(PictureCanvas& canvas, const Image& frame, const FrameHud& hud,
                      const Camera& camera) {
  const HudView view{&frame, &camera};
  DrawFramesWithHud(canvas, {&view, 1}, hud);
}

void DrawFramesWithHud(PictureCanvas& canvas, std::span<const HudView> views, const FrameHud& hud) {
  int x0 = 0, y0 = 0;
  for (const HudView& v : views) {
    if (x0 > 0) canvas.FillRect(x0 - kHudViewGap, 0, kHudViewGap, v.frame->height, kStrip);
    canvas.DrawImage(*v.frame, x0, 0);
    DrawForceArrow(canvas, x0, hud, *v.camera);
    x0 += v.frame->width + kHudViewGap;
    y0 = std::max(y0, v.frame->height);
  }
  const int width = HudViewsWidth(views);
  canvas.FillRect(0, y0, width, kHudHeight, kStrip);
  canvas.Text(6, y0 + 14, HudSummary(hud), kTextSize, kInk);
  if (!hud.has_device) {
    canvas.Text(6, y0 + 29, "no device: no forces", kTextSize, kInk);
    return;
  }
  char force[96];
  std::snprintf(force, sizeof force, "F (%.3f, %.3f, %.3f) N", hud.force_W.x(), hud.force_W.y(),
                hud.force_W.z());
  canvas.Text(6, y0 + 29, force, kTextSize, kInk);
  canvas.Text(6, y0 + 44, ContactLine(hud), kTextSize, kInk);
  double right = width - 6;
  if (hud.saturated) {
    canvas.Text(right, y0 + 14, "SATURATED", kTextSize, kSaturated, TextAlign::kRight);
    right -= canvas.TextWidth("SATURATED ", kTextSize);
  }
  if (hud.yielded) canvas.Text(right, y0 + 14, "YIELD", kTextSize, kYield, TextAlign::kRight);
}

}  // namespace superz
