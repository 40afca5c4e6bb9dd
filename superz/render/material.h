#pragma once
// How a material looks: its classification (label occupancy or a transfer function over a scalar
// volume), colour, opacity and shading. Haptic properties live with the simulation.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "superz/geometry/volume.h"

namespace superz {

struct Shading {
  double ambient = 0.2;
  double diffuse = 0.7;
  double specular = 0.3;
  double shininess = 20.0;
};

/** Piecewise-linear opacity per mm as a function of intensity; constant beyond the ends. */
struct TransferFunction {
  std::vector<std::pair<float, float>> points;  // (intensity, opacity per mm), sorted by intensity
  float Opacity(float intensity) const;
};

struct RenderMaterial {
  std::string name;
  Eigen::Vector3f color{0.8f, 0.8f, 0.8f};  // linear RGB
  double opacity = 0.8;       // opacity over 1 mm of fully occupied material, in [0, 1]
  double transparency = 1.0;  // t[m] in [0, 1]: 0 hides, 1 as classified
  Shading shading;
  /** Occupancy in [0, 1] for a label material, or intensity for a transfer-function material. */
  std::shared_ptr<const ScalarVolume> field;
  /** Non-empty: a transfer-function material; field holds intensities. */
  TransferFunction transfer;

  bool is_transfer() const { return !transfer.points.empty(); }
  bool shown() const { return transparency > 0.0; }
};

}  // namespace superz
