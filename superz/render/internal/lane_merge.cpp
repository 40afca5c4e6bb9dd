#include "superz/render/internal/lane_merge.h"

#include <cmath>

#include "superz/base/check.h"
#include "superz/render/internal/opacity_math.h"

namespace superz {
namespace {

// Front-to-back state in transmittance form, as the lane kernels keep it.
struct Accum {
  float T = 1, r = 0, g = 0, b = 0;
  void Add(float a, float kr, float kg, float kb) {  // colour per unit opacity k
    const float f = T * a;
    r += f * kr;
    g += f * kg;
    b += f * kb;
    T *= 1.0f - a;
  }
  void Add(const Fragment& f) {  // premultiplied
    r += T * f.r;
    g += T * f.g;
    b += T * f.b;
    T *= 1.0f - f.a;
  }
};

// Opacity of the fraction x of a segment of optical depth tau (+inf: 1 for any x > 0).
inline float PartOpacity(float tau, float x) {
  if (!(x > 0.0f) || !(tau > 0.0f)) return 0.0f;
  float a, e;
  OpacityTransmittance(std::isinf(tau) ? 80.0f : tau * x, a, e);
  return a;
}

}  // namespace

bool MergeLanePixel(const SuperZBuffer& buf, const LaneLists& L, const LaneLooks& looks, int x,
                    int y, std::span<const Fragment> frags, const Eigen::Vector3f& background,
                    float t_stop, float out[4]) {
  const std::size_t p = std::size_t(y) * buf.width + x;
  const std::uint32_t s0 = buf.offset[p], s1 = buf.offset[p + 1];
  // Overlapping segments are tidied into groups: not this path's.
  for (std::uint32_t i = s0 + 1; i < s1; ++i)
    if (buf.z_front[i] < buf.z_back[i - 1]) return false;
  std::size_t item =
      std::size_t(L.block_step[std::size_t(y) * L.blocks_per_row + x / L.kLanes]) * L.kLanes +
      std::size_t(x % L.kLanes);
  SUPERZ_DCHECK(L.pixel_offset[p + 1] - L.pixel_offset[p] <= s1 - s0);
  Accum acc;
  const std::size_t nf = frags.size();
  std::size_t fi = 0;
  auto done = [&] { return acc.T <= t_stop; };
  for (std::uint32_t i = s0; i < s1 && !done(); ++i) {
    if (!(buf.tau[i] > 0.0f)) continue;  // no piece (TidyLists)
    const float zf = buf.z_front[i], zb = buf.z_back[i];
    for (; fi < nf && frags[fi].depth <= zf && !done(); ++fi) acc.Add(frags[fi]);
    if (done()) break;
    const int m = L.material[item] & LaneLists::kMaterialMask;
    const float d = L.diffuse[item], s = L.specular[item];
    const float kr = looks.red[m] * d + looks.spec_red[m] * s;
    const float kg = looks.green[m] * d + looks.spec_green[m] * s;
    const float kb = looks.blue[m] * d + looks.spec_blue[m] * s;
    if (fi < nf && frags[fi].depth < zb) {
      // Split at each fragment inside (§5): the part of length fraction x has τ' = x·t·τ.
      const float tau = looks.t[m] > 0.0f ? looks.t[m] * buf.tau[i] : 0.0f;
      const float length = zb - zf;
      float from = zf;
      for (; fi < nf && frags[fi].depth < zb && !done(); ++fi) {
        acc.Add(PartOpacity(tau, (frags[fi].depth - from) / length), kr, kg, kb);
        if (done()) break;
        acc.Add(frags[fi]);
        from = frags[fi].depth;
      }
      if (!done()) acc.Add(PartOpacity(tau, (zb - from) / length), kr, kg, kb);
    } else {
      acc.Add(L.opacity[item], kr, kg, kb);
    }
    item += L.kLanes;
  }
  for (; fi < nf && !done(); ++fi) acc.Add(frags[fi]);
  out[0] = acc.r + acc.T * background.x();
  out[1] = acc.g + acc.T * background.y();
  out[2] = acc.b + acc.T * background.z();
  out[3] = 1.0f - acc.T;
  return true;
}

}  // namespace superz
