#pragma once
// The proxy (god-object, Zilles–Salisbury / Ruspini) of one contact sphere on the super-z lists
// (DESIGN.md §7): it follows the device's sphere through free space, stops on the first surface of
// a material it may not enter, slides along up to three constraint planes (edges, corners), sticks
// or slips in a Coulomb friction cone, and passes through a penetrable material once the normal
// force exceeds its yield force. No allocation after construction, no exceptions.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "superz/sim/list_contact.h"
#include "superz/sim/puncture_holes.h"

namespace superz {

/** How a material resists the proxy, in superz units (N/mm, N·s/mm, -, N). */
struct ProxyMaterial {
  double stiffness = 0.8;
  double damping = 0.0;
  double friction = 0.0;
  double yield_force = 1e9;  // a normal force above it punctures (rigid: never)
  bool rigid = true;
};

/** The proxy's result for one step. */
struct ProxyContact {
  bool in_contact = false;
  int material = -1;                                   // of the plane pressed hardest
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();  // unit, of that plane
  double penetration = 0;                              // mm, device sphere below the surface
  int planes = 0;                                      // active constraint planes, 0..3
  bool sticking = false;                               // inside the friction cone
  int yielded_material = -1;                           // punctured this step, else -1
  long queries = 0;                                    // queries of the lists this step
  long work = 0;                                       // runs looked at this step
};

class GodObject {
 public:
  static constexpr int kMaxPlanes = 3;

  /** `materials` has one entry per material id of the lists; `substep` (mm, > 0) is the longest
   * move between two surface queries (half a voxel). `holes`, shared by a probe's proxies (may
   * be null), gets the tunnel of each puncture and lets the proxy through the tunnels of others. */
  GodObject(const ListContact& contact, const std::vector<ProxyMaterial>& materials, double radius,
            double substep, PunctureHoles* holes = nullptr);

  /** Puts the proxy at p_W with no contact history, pushed out of any material it overlaps. */
  void Reset(const Eigen::Vector3d& p_W);

  /** Moves the proxy towards the device sphere's centre goal_W (mm, W). A goal that is not finite
   * leaves the proxy where it is. */
  ProxyContact Update(const Eigen::Vector3d& goal_W);

  const Eigen::Vector3d& position() const { return proxy_; }  // mm, W
  double radius() const { return radius_; }
  double substep() const { return substep_; }  // mm
  /** Materials this sphere has punctured and not yet left. */
  bool punctured(int m) const {
    return blocking_[std::size_t(m)] == 0 && !materials_[std::size_t(m)].rigid;
  }

 private:
  struct Plane {
    Eigen::Vector3d normal;  // unit, out of the material
    Eigen::Vector3d point;   // a point of the plane the proxy's centre may not cross
    int material;
  };
  // Moves from proxy_ towards `target` in sub-steps; stops at the first position where the sphere
  // touches a blocking material and returns true with that contact's plane.
  bool Sweep(const Eigen::Vector3d& target, Plane* hit, ProxyContact* out);
  // Sweeps towards the goal constrained by the planes and, given the proxy's position at the
  // step's start (`previous`), held back by friction; adds a plane at each surface met.
  void SlideTowards(const Eigen::Vector3d& goal, const Eigen::Vector3d* previous,
                    ProxyContact* out);
  // The goal projected onto the active planes it lies behind (the frictionless proxy position).
  Eigen::Vector3d Constrain(const Eigen::Vector3d& goal) const;
  // Where the proxy may go this step: the frictionless position, or (previous given) the edge
  // of the friction cone around it, or previous itself while it sticks.
  Eigen::Vector3d Target(const Eigen::Vector3d& goal, const Eigen::Vector3d* previous,
                         bool* sticking) const;
  // The active plane the point x lies deepest behind, seen from the goal; *depth, mm.
  int Deepest(const Eigen::Vector3d& x, const Eigen::Vector3d& goal, double* depth) const;
  void PushOut(ProxyContact* out);
  // Moves the held plane of the surface under the proxy to that surface's tangent there.
  void RefreshPlanes(ProxyContact* out);
  // The lists' nearest blocking surface near p; the same point and blocking set as one of the
  // last two queries is answered from them (a proxy at rest or sticking asks again where it
  // asked the step before) and not counted in out->queries.
  ListSurface Query(const Eigen::Vector3d& p, ProxyContact* out);
  ListSurface QueryLists(const Eigen::Vector3d& p, ProxyContact* out) const;
  void ForgetAnswers();  // the blocking set changed

  const ListContact& contact_;
  const std::vector<ProxyMaterial>& materials_;
  double radius_, substep_;
  Eigen::Vector3d proxy_ = Eigen::Vector3d::Zero();
  bool clear_ = false;  // no run lies within radius + substep of proxy_ (MayTouch said so)
  std::array<Plane, kMaxPlanes> planes_{};
  int num_planes_ = 0;
  std::vector<std::uint8_t> blocking_;  // (num_materials) 1: may not enter
  PunctureHoles* holes_;
  std::vector<int> open_hole_;  // (num_materials) the tunnel this proxy is making, else -1
  struct Answer {
    bool valid = false;
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    ListSurface surface;
  };
  std::array<Answer, 2> answers_{};
  int next_answer_ = 0;
};

}  // namespace superz
