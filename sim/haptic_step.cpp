#include "sim/haptic_step.h"

#include <chrono>

namespace superz {

Eigen::Vector3d PenaltyForce(const Contact& c, const std::vector<SceneMaterial>& materials,
                             double max_force) {
  if (!c.inside || c.material < 0 || std::size_t(c.material) >= materials.size())
    return Eigen::Vector3d::Zero();
  const double k = materials[std::size_t(c.material)].haptics.stiffness;
  Eigen::Vector3d f = k * c.penetration * c.normal_W;
  if (!f.allFinite()) return Eigen::Vector3d::Zero();
  const double n = f.norm();
  if (max_force > 0 && n > max_force) f *= max_force / n;
  return f;
}

HapticStepper::HapticStepper(const std::vector<SceneMaterial>& scene_materials,
                             const std::vector<RenderMaterial>& materials, const Camera& camera,
                             const SuperZBuffer& buffer)
    : scene_materials_(scene_materials), materials_(materials), camera_(camera), buffer_(buffer) {}

HapticRecord HapticStepper::Step(HapticDevice& device, double t, double T) const {
  using Clock = std::chrono::steady_clock;
  HapticRecord r;
  r.t = t;
  const auto start = Clock::now();
  r.p_WT = device.position();  // the probe frame's origin is its tip
  r.superz = QuerySuperZ(buffer_, camera_, r.p_WT);
  r.volume = QueryVolume(materials_, camera_, r.p_WT);
  r.f_W = PenaltyForce(r.superz, scene_materials_, device.spec().max_force);
  r.query_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  device.CommandForce(r.f_W);
  device.Step(T);
  r.f_out_W = device.output_force();
  return r;
}

}  // namespace superz
