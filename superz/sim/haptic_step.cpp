#include "superz/sim/haptic_step.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "superz/base/warnings.h"

namespace superz {
namespace {

// Half the smallest voxel of the shown materials' fields: the longest move between two surface
// queries (DESIGN.md §7); the ray step where no field says.
double HalfVoxel(const std::vector<RenderMaterial>& materials, double fallback) {
  double spacing = INFINITY;
  for (const RenderMaterial& m : materials)
    if (m.field) spacing = std::min(spacing, m.field->geometry().spacing.minCoeff());
  return std::isfinite(spacing) ? 0.5 * spacing : fallback;
}

}  // namespace

HapticStepper::HapticStepper(const SceneModel& scene, const std::vector<RenderMaterial>& materials,
                             const Camera& camera, const SuperZBuffer& buffer,
                             const DeviceSpec& device, const HapticOptions& options)
    : HapticStepper(scene, std::make_shared<const ListContact>(buffer, camera, materials),
                    materials, buffer, device, options) {}

HapticStepper::HapticStepper(const SceneModel& scene, std::shared_ptr<const ListContact> contact,
                             const std::vector<RenderMaterial>& materials,
                             const SuperZBuffer& buffer, const DeviceSpec& device,
                             const HapticOptions& options)
    : contact_(std::move(contact)),
      options_(options),
      device_(device),
      passivity_(device.max_virtual_damping, device.position_resolution) {
  passivity_.set_enabled(options.passivity_control);
  const double k_c = device.max_stiffness;
  for (const SceneMaterial& m : scene.materials) {
    const MaterialHaptics& h = m.haptics;
    ProxyMaterial p;
    p.stiffness =
        options.coupling && k_c > 0 ? h.stiffness * k_c / (h.stiffness + k_c) : h.stiffness;
    p.friction = h.friction;
    p.yield_force = h.yield_force;
    p.rigid = h.rigid();
    proxy_materials_.push_back(p);
    // Virtual damping beyond what the device can render would destabilise it.
    damping_.push_back(device.max_virtual_damping > 0
                           ? std::min(h.damping, device.max_virtual_damping)
                           : h.damping);
    if (k_c > 0 && h.stiffness > k_c) {
      stiffness_warnings_.push_back("material " + m.look.name + ": stiffness " +
                                    std::to_string(h.stiffness) +
                                    " N/mm is above the device's max stiffness " +
                                    std::to_string(k_c) + " N/mm (" + device.name + ")");
      Warn("sim.stiffness_above_device:" + m.look.name + ":" + device.name,
           stiffness_warnings_.back());
    }
  }
  proxy_materials_.resize(std::max<std::size_t>(proxy_materials_.size(),
                                                std::size_t(contact_->runs().num_materials())));
  damping_.resize(proxy_materials_.size(), 0.0);
  if (scene.probe_mesh)
    spheres_ = ContactSpheresAlongAxis(
        *scene.probe_mesh, options.contact_spheres > 0 ? options.contact_spheres
                           : scene.description.probe   ? scene.description.probe->contact_spheres
                                                       : ProbeSpec{}.contact_spheres);
  else
    spheres_ = {ContactSphere{}};
  const double substep = HalfVoxel(materials, 0.5 * buffer.step);
  for (const ContactSphere& s : spheres_)
    proxies_.emplace_back(*contact_, proxy_materials_, s.radius, substep, &holes_);
  previous_proxy_.assign(spheres_.size(), Eigen::Vector3d::Zero());
  drag_.assign(spheres_.size(), 0.0);
}

void HapticStepper::Reset(const HapticDevice& device) {
  const Eigen::Quaterniond R = device.rotation().normalized();
  holes_.Clear();
  for (std::size_t i = 0; i < spheres_.size(); ++i) {
    proxies_[i].Reset(device.position() + R * spheres_[i].centre_P);
    previous_proxy_[i] = proxies_[i].position();
  }
  passivity_.Reset();
  started_ = true;
}

HapticRecord HapticStepper::Step(HapticDevice& device, double t, double T, double stall) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  if (!started_) Reset(device);
  HapticRecord r;
  r.t = t;
  r.p_WT = device.position();
  const Eigen::Quaterniond R = device.rotation().normalized();
  const Eigen::Vector3d v = device.linear_velocity();
  const Eigen::Vector3d w = device.angular_velocity();
  const bool pose_ok = r.p_WT.allFinite() && R.coeffs().allFinite() && T > 0;

  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  if (pose_ok) {
    for (std::size_t i = 0; i < spheres_.size(); ++i) {
      const Eigen::Vector3d arm = R * spheres_[i].centre_P;
      const Eigen::Vector3d goal = r.p_WT + arm;
      const ProxyContact c = proxies_[i].Update(goal);
      r.queries += c.queries;
      r.runs_visited += c.work;
      if (c.yielded_material >= 0) ++r.yields;
      if (i == 0) r.tip_contact = c;
      const Eigen::Vector3d proxy = proxies_[i].position();
      // Inside a material it has punctured, the sphere is dragged by that material's damping.
      drag_[i] = 0;
      for (std::size_t m = 0; m < damping_.size(); ++m)
        if (proxies_[i].punctured(int(m))) drag_[i] += damping_[m];
      if (drag_[i] > 0) ++r.spheres_inside;
      if (c.in_contact) {
        ++r.spheres_in_contact;
        const std::size_t m = std::size_t(c.material);
        // F = k(x_proxy − x_device) − b(v_device − v_proxy), the damping along the normal only
        // (tangential damping would add friction) and never pulling the probe in.
        const Eigen::Vector3d v_goal = v.allFinite() ? Eigen::Vector3d(v + w.cross(arm)) : v;
        const Eigen::Vector3d v_proxy = (proxy - previous_proxy_[i]) / T;
        Eigen::Vector3d f = proxy_materials_[m].stiffness * (proxy - goal);
        const double closing = (v_goal - v_proxy).dot(c.normal_W);
        if (std::isfinite(closing)) f -= damping_[m] * closing * c.normal_W;
        const double normal = f.dot(c.normal_W);
        if (normal < 0) f -= normal * c.normal_W;
        force += f;
        torque += arm.cross(f);
      }
      previous_proxy_[i] = proxy;
    }
    r.proxy_WT = proxies_[0].position();
    // Tissue resists motion through it: F = −b·v per sphere inside, all of it together no more
    // than the device can render (16 spheres in the skin would be 16 times the skin's damping).
    double total = 0;
    for (double b : drag_) total += b;
    const double scale = device_.max_virtual_damping > 0 && total > device_.max_virtual_damping
                             ? device_.max_virtual_damping / total
                             : 1.0;
    if (total > 0 && v.allFinite() && w.allFinite())
      for (std::size_t i = 0; i < spheres_.size(); ++i) {
        if (drag_[i] == 0) continue;
        const Eigen::Vector3d arm = R * spheres_[i].centre_P;
        const Eigen::Vector3d f = -scale * drag_[i] * (v + w.cross(arm));
        r.drag_W += f;
        force += f;
        torque += arm.cross(f);
      }
  }
  r.query_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  // A non-finite force goes to the device as it is, which zeroes and counts it.
  r.f_W = force.allFinite()
              ? passivity_.Apply(force, device.tick_velocity(), T, &device.linear_velocity())
              : force;
  r.passivity_damping = passivity_.damping();
  r.tau_W = torque;
  totals_.yields += std::uint64_t(r.yields);

  // Replays judge deadlines by the injected stall alone, so that they stay bit-reproducible; the
  // measured times are counted either way.
  const double elapsed = options_.wall_clock_deadlines
                             ? std::chrono::duration<double>(Clock::now() - start).count()
                             : 0.0;
  if (elapsed + stall >= T) {  // a step held up for all of T has no time left to compute
    device.MissedDeadline();
    r.missed_deadline = true;
  }
  device.CommandForce(r.f_W, device_.max_torque > 0 ? r.tau_W : Eigen::Vector3d::Zero());
  device.Step(T);
  r.f_out_W = device.output_force();
  r.step_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (r.step_seconds > T) ++totals_.steps_over_period;
  if (r.step_seconds > 0.5 * T) ++totals_.steps_over_half_period;
  return r;
}

}  // namespace superz
