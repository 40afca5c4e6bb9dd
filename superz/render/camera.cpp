#include "superz/render/camera.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "superz/base/check.h"

namespace superz {
namespace {

std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

}  // namespace

std::string ToString(Projection projection) {
  return projection == Projection::kOrthographic ? "orthographic" : "perspective";
}

Camera::Camera(const CameraSpec& spec) : spec_(spec) {
  const Eigen::Vector3d view = spec.at - spec.from;
  if (!view.allFinite() || view.norm() < 1e-9)
    throw InputError("camera: 'from' " + Vec(spec.from) + " and 'at' " + Vec(spec.at) +
                     " must be distinct finite points");
  forward_ = view.normalized();
  const Eigen::Vector3d side = forward_.cross(spec.up);
  if (!side.allFinite() || side.norm() < 1e-9)
    throw InputError("camera: 'up' " + Vec(spec.up) + " must not be parallel to the view " +
                     Vec(forward_));
  right_ = side.normalized();
  up_ = right_.cross(forward_);
  if (spec.width <= 0 || spec.height <= 0)
    throw InputError("camera: image size " + std::to_string(spec.width) + "x" +
                     std::to_string(spec.height) + " must be positive");
  if (!(spec.far > spec.near))
    throw InputError("camera: far must be greater than near; got near = " +
                     std::to_string(spec.near) + " and far = " + std::to_string(spec.far));
  const double aspect = double(spec.height) / double(spec.width);
  if (spec.projection == Projection::kOrthographic) {
    if (!(spec.view_width > 0) || !std::isfinite(spec.view_width))
      throw InputError("camera: view_width must be a positive number of mm; got " +
                       std::to_string(spec.view_width));
    half_width_ = 0.5 * spec.view_width;
  } else {
    if (!(spec.fov_deg > 0 && spec.fov_deg < 179))
      throw InputError("camera: fov_deg must be in (0, 179); got " + std::to_string(spec.fov_deg));
    if (!(spec.near > 0))
      throw InputError("camera: a perspective camera needs near > 0 mm; got " +
                       std::to_string(spec.near));
    half_width_ = std::tan(0.5 * spec.fov_deg * std::numbers::pi / 180.0);
  }
  half_height_ = half_width_ * aspect;
}

Ray Camera::PixelRay(double px, double py) const {
  // Image-plane coordinates in [-1, 1] across the image, +v up.
  const double u = 2.0 * px / spec_.width - 1.0;
  const double v = 1.0 - 2.0 * py / spec_.height;
  Ray ray;
  if (spec_.projection == Projection::kOrthographic) {
    ray.direction = forward_;
    ray.origin =
        spec_.from + spec_.near * forward_ + u * half_width_ * right_ + v * half_height_ * up_;
    ray.depth_per_unit_length = 1.0;
  } else {
    const Eigen::Vector3d d = forward_ + u * half_width_ * right_ + v * half_height_ * up_;
    ray.direction = d.normalized();
    ray.depth_per_unit_length = ray.direction.dot(forward_);
    ray.origin = spec_.from + ray.direction * (spec_.near / ray.depth_per_unit_length);
  }
  return ray;
}

Eigen::Vector3d Camera::Project(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d e = p_W - spec_.from;
  const double z = e.dot(forward_);
  double u = e.dot(right_), v = e.dot(up_);
  if (spec_.projection == Projection::kOrthographic) {
    u /= half_width_;
    v /= half_height_;
  } else {
    u /= z * half_width_;
    v /= z * half_height_;
  }
  return {0.5 * (u + 1.0) * spec_.width, 0.5 * (1.0 - v) * spec_.height, z - spec_.near};
}

Eigen::Vector3d Camera::Unproject(double px, double py, double depth) const {
  const Ray ray = PixelRay(px, py);
  return ray.origin + ray.direction * (depth / ray.depth_per_unit_length);
}

Eigen::Matrix4d Camera::ViewMatrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = right_.transpose();
  m.block<1, 3>(1, 0) = up_.transpose();
  m.block<1, 3>(2, 0) = -forward_.transpose();
  m(0, 3) = -right_.dot(spec_.from);
  m(1, 3) = -up_.dot(spec_.from);
  m(2, 3) = forward_.dot(spec_.from);
  return m;
}

Eigen::Matrix4d Camera::ProjectionMatrix() const {
  const double n = spec_.near, f = spec_.far;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  if (spec_.projection == Projection::kOrthographic) {
    p(0, 0) = 1.0 / half_width_;
    p(1, 1) = 1.0 / half_height_;
    p(2, 2) = -2.0 / (f - n);
    p(2, 3) = -(f + n) / (f - n);
    p(3, 3) = 1.0;
  } else {
    p(0, 0) = 1.0 / half_width_;
    p(1, 1) = 1.0 / half_height_;
    p(2, 2) = -(f + n) / (f - n);
    p(2, 3) = -2.0 * f * n / (f - n);
    p(3, 2) = -1.0;
  }
  return p;
}

double Camera::DepthFromWindowDepth(double window_depth) const {
  const double n = spec_.near, f = spec_.far;
  const double z_ndc = 2.0 * window_depth - 1.0;
  double z_eye;  // distance from the eye along the view, mm
  if (spec_.projection == Projection::kOrthographic)
    z_eye = 0.5 * (z_ndc * (f - n) + (f + n));
  else
    z_eye = 2.0 * f * n / ((f + n) - z_ndc * (f - n));
  return z_eye - n;
}

std::string Camera::ToString() const {
  std::ostringstream s;
  s << superz::ToString(spec_.projection) << " camera from " << Vec(spec_.from) << " at "
    << Vec(spec_.at) << ", " << spec_.width << "x" << spec_.height << " px";
  return s.str();
}

}  // namespace superz
