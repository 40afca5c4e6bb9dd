#include "superz/sim/puncture_holes.h"

#include <algorithm>

namespace superz {

int PunctureHoles::Open(int material, const Eigen::Vector3d& entry_W, double radius) {
  Hole& h = holes_[std::size_t(count_ % kCapacity)];
  h.material = material;
  h.entry = h.exit = entry_W;
  h.radius = radius;
  return count_++;
}

void PunctureHoles::Extend(int handle, const Eigen::Vector3d& exit_W) {
  if (handle < 0 || handle >= count_ || count_ - handle > kCapacity) return;
  holes_[std::size_t(handle % kCapacity)].exit = exit_W;
}

bool PunctureHoles::Covers(int material, const Eigen::Vector3d& centre_W) const {
  for (int i = 0; i < size(); ++i) {
    const Hole& h = holes_[std::size_t(i)];
    if (h.material != material) continue;
    const Eigen::Vector3d axis = h.exit - h.entry;
    const double length2 = axis.squaredNorm();
    const double s =
        length2 > 0 ? std::clamp((centre_W - h.entry).dot(axis) / length2, 0.0, 1.0) : 0.0;
    if ((centre_W - (h.entry + s * axis)).squaredNorm() <= h.radius * h.radius) return true;
  }
  return false;
}

}  // namespace superz
