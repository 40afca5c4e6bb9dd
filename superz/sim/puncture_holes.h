#pragma once
// The holes that punctures leave in penetrable materials (DESIGN.md §7): a sphere that yields
// through a material opens a tunnel, a capsule from where it entered to where it left, as wide as
// the sphere. Any of the probe's spheres that later meets that material inside a tunnel passes
// through it without a new puncture: the shaft follows the tip into the skin, and the tip leaves
// by the way it came. Shared by the probe's proxies; fixed capacity, no allocation.

#include <Eigen/Core>
#include <array>

namespace superz {

class PunctureHoles {
 public:
  static constexpr int kCapacity = 32;  // the oldest hole is forgotten beyond it

  /** A puncture of `material` by a sphere of `radius` (mm) centred at entry_W (mm); its tunnel
   * ends there until Extend moves its end. Returns the hole's handle. */
  int Open(int material, const Eigen::Vector3d& entry_W, double radius);

  /** The tunnel of hole `handle` reaches on to exit_W (mm): where its sphere's centre is now. A
   * handle whose hole was forgotten is ignored. */
  void Extend(int handle, const Eigen::Vector3d& exit_W);

  /** Whether a sphere centred at centre_W (mm) that meets `material` is in one of its tunnels:
   * its centre within the tunnel's radius of the tunnel's axis (the path of the centre of the
   * sphere that made it), so that most of it passes through the hole. */
  bool Covers(int material, const Eigen::Vector3d& centre_W) const;

  void Clear() { count_ = 0; }
  int size() const { return count_ < kCapacity ? count_ : kCapacity; }

 private:
  struct Hole {
    int material = -1;
    Eigen::Vector3d entry = Eigen::Vector3d::Zero(), exit = Eigen::Vector3d::Zero();
    double radius = 0;
  };
  std::array<Hole, kCapacity> holes_{};
  int count_ = 0;  // holes ever opened; hole i sits at i % kCapacity
};

}  // namespace superz
