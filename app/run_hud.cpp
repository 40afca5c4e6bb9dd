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

}  // namespace

std::string HudSummary(const FrameHud& hud) {
  char text[96];
  if (hud.has_device)
    std::snprintf(text, sizeof text, "t %.3f s   |F| %.3f N", hud.t, hud.force_W.norm());
  else
    std::snprintf(text, sizeof text, "t %.3f s", hud.t);
  return text;
}

void DrawFrameWithHud(PictureCanvas& canvas, const Image& frame, const FrameHud& hud,
                      const Camera& camera) {
  canvas.DrawImage(frame, 0, 0);
  const double newtons = hud.force_W.norm();
  if (hud.has_device && newtons > 1e-4) {
    // The force across the image: image +x is the camera's right, image +y its down.
    const Eigen::Vector3d tip = camera.Project(hud.tip_W);
    const Eigen::Vector2d across(hud.force_W.dot(camera.right()), -hud.force_W.dot(camera.up()));
    const double length = std::min(kHudArrowMax, kHudArrowPixelsPerNewton * across.norm());
    if (across.norm() > 1e-9 && length >= 3) {
      const Eigen::Vector2d end = tip.head<2>() + across.normalized() * length;
      canvas.Line(tip.x(), tip.y(), end.x(), end.y(), kStrip, 4.0, 10.0);
      canvas.Line(tip.x(), tip.y(), end.x(), end.y(), kArrow, 2.0, 8.0);
    }
  }
  const int y0 = frame.height;
  canvas.FillRect(0, y0, frame.width, kHudHeight, kStrip);
  canvas.Text(6, y0 + 14, HudSummary(hud), kTextSize, kInk);
  if (!hud.has_device) {
    canvas.Text(6, y0 + 29, "no device: no forces", kTextSize, kInk);
    return;
  }
  char force[96];
  std::snprintf(force, sizeof force, "F (%.3f, %.3f, %.3f) N", hud.force_W.x(), hud.force_W.y(),
                hud.force_W.z());
  canvas.Text(6, y0 + 29, force, kTextSize, kInk);
  const std::string contact =
      hud.contact.empty()
          ? "no contact"
          : "contact: " + hud.contact + " (" + std::to_string(hud.spheres_in_contact) + " spheres)";
  canvas.Text(6, y0 + 44, contact, kTextSize, kInk);
  double right = frame.width - 6;
  if (hud.saturated) {
    canvas.Text(right, y0 + 14, "SATURATED", kTextSize, kSaturated, TextAlign::kRight);
    right -= canvas.TextWidth("SATURATED ", kTextSize);
  }
  if (hud.yielded) canvas.Text(right, y0 + 14, "YIELD", kTextSize, kYield, TextAlign::kRight);
}

}  // namespace superz
