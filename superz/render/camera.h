#pragma once
// The fixed scene camera shared by the ray caster, the rasterizer and the contact queries.
// Pixel (i, j) has its centre at (i + 0.5, j + 0.5); row 0 is the top of the image. Depth z is the
// distance along the view direction from the near plane, in mm, for everything.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace superz {

enum class Projection { kOrthographic, kPerspective };

struct CameraSpec {
  Projection projection = Projection::kOrthographic;
  Eigen::Vector3d from{64.0, -200.0, 64.0};  // eye, mm in W
  Eigen::Vector3d at{64.0, 64.0, 64.0};      // look-at point, mm in W
  Eigen::Vector3d up{0.0, 0.0, 1.0};
  double view_width = 140.0;  // mm across the image (orthographic)
  double fov_deg = 30.0;      // horizontal field of view (perspective)
  double near = 0.0;          // mm from the eye to the near plane (> 0 for perspective)
  double far = 1000.0;        // mm from the eye to the far plane
  int width = 256;            // pixels
  int height = 256;
};

/** A ray from the near plane: p(s) = origin + s·direction, s in mm along the ray, direction unit.
 * Depth grows as s·depth_per_unit_length. */
struct Ray {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;
  double depth_per_unit_length = 1.0;  // cosine of the angle to the view direction
};

class Camera {
 public:
  /** Throws InputError for a degenerate camera (from == at, up parallel to the view, size 0,
   * non-positive view width or field of view, near >= far, perspective with near <= 0). */
  explicit Camera(const CameraSpec& spec);

  const CameraSpec& spec() const { return spec_; }
  int width() const { return spec_.width; }
  int height() const { return spec_.height; }
  const Eigen::Vector3d& forward() const { return forward_; }  // unit, W
  const Eigen::Vector3d& right() const { return right_; }      // unit, image +x, W
  const Eigen::Vector3d& up() const { return up_; }            // unit, image -y, W

  /** Ray through image point (px, py) in pixel units: (i + 0.5, j + 0.5) is pixel (i, j)'s
   * centre. */
  Ray PixelRay(double px, double py) const;
  Ray PixelCentreRay(int i, int j) const { return PixelRay(i + 0.5, j + 0.5); }

  /** (px, py, depth) of a world point; px, py in pixel units as above, depth in mm. */
  Eigen::Vector3d Project(const Eigen::Vector3d& p_W) const;
  /** The world point at image point (px, py) and depth z. */
  Eigen::Vector3d Unproject(double px, double py, double depth) const;
  /** Depth of a world point, mm from the near plane. */
  double Depth(const Eigen::Vector3d& p_W) const {
    return (p_W - spec_.from).dot(forward_) - spec_.near;
  }

  /** OpenGL matrices for the same camera: eye space looks down -z, clip space maps the image so
   * that window pixel (i, row height-1-j) is image pixel (i, j), and near/far are spec near/far. */
  Eigen::Matrix4d ViewMatrix() const;
  Eigen::Matrix4d ProjectionMatrix() const;
  /** Linear depth (mm from the near plane) of an OpenGL window depth in [0, 1]. */
  double DepthFromWindowDepth(double window_depth) const;

  std::string ToString() const;

 private:
  CameraSpec spec_;
  Eigen::Vector3d forward_, right_, up_;
  double half_width_ = 0;  // mm at unit distance (perspective: tan(fov/2)) or mm (ortho)
  double half_height_ = 0;
};

std::string ToString(Projection projection);

}  // namespace superz
