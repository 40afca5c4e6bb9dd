#include "superz/render/internal/tidy_lists.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "superz/base/check.h"
#include "superz/render/internal/opacity_math.h"

namespace superz {
namespace {

// Far beyond opacity 1 in float, small enough that sums of a few pieces stay finite.
constexpr double kMaxPieceTau = 1e30;

struct Appender {
  const SuperZBuffer& b;
  TidyLists& out;
  const float* opacity;  // of the segments, from the first of the rows: opacity[i − first]
  std::uint32_t first;

  // One piece: the fraction x of segment i.
  void Piece(std::uint32_t i, double x, bool continues) {
    const double tau = b.tau[i];
    double a = opacity[i - first];
    if (!(a > 0.0)) a = -std::expm1(-tau);  // below float's range
    out.tau.push_back(std::isinf(tau) ? float(-x) : float(std::min(x * tau, kMaxPieceTau)));
    out.diffuse.push_back(float(b.shade_diffuse[i] / a));
    out.specular.push_back(float(b.shade_specular[i] / a));
    out.material.push_back(b.material[i] | (continues ? TidyLists::kGroupContinues : 0));
    if (b.shade_moments) out.moment.push_back(b.MomentOf(i));
  }
};

bool Visible(const SuperZBuffer& b, std::uint32_t i) { return b.tau[i] > 0.0f; }

// The OpenEXR tidy of one cluster [i0, i1) (segments sorted by z_front, overlapping directly or
// through each other): every segment end is a boundary; between two boundaries the segments that
// span them give one group of coincident pieces. A zero-length segment is a point piece at its
// depth. Returns whether some group has two or more pieces.
bool TidyCluster(Appender& app, std::uint32_t i0, std::uint32_t i1) {
  const SuperZBuffer& b = app.b;
  const std::size_t n = i1 - i0;
  TidyLists::Scratch& sc = app.out.scratch;
  if (sc.bounds.size() < 2 * n) sc.bounds.resize(2 * n);
  if (sc.active.size() < n) sc.active.resize(n);
  float* bounds = sc.bounds.data();
  std::uint32_t* active = sc.active.data();
  std::size_t nb = 0;
  for (std::uint32_t i = i0; i < i1; ++i) {
    SUPERZ_DCHECK(i == i0 || b.z_front[i - 1] <= b.z_front[i]);  // lists sorted by z_front
    bounds[nb++] = b.z_front[i];
    bounds[nb++] = b.z_back[i];
  }
  std::sort(bounds, bounds + nb);
  nb = std::size_t(std::unique(bounds, bounds + nb) - bounds);

  bool overlapped = false;
  std::uint32_t si = i0;
  std::size_t na = 0;
  for (std::size_t bi = 0; bi < nb; ++bi) {
    const float lo = bounds[bi];
    for (; si < i1 && b.z_front[si] <= lo; ++si) {
      if (!Visible(b, si)) continue;
      if (b.z_back[si] > b.z_front[si]) {
        active[na++] = si;
      } else {
        app.Piece(si, 1.0, false);
      }
    }
    std::size_t keep = 0;
    for (std::size_t k = 0; k < na; ++k)
      if (b.z_back[active[k]] > lo) active[keep++] = active[k];
    na = keep;
    if (bi + 1 == nb || na == 0) continue;
    const double span = double(bounds[bi + 1]) - double(lo);
    for (std::size_t k = 0; k < na; ++k) {
      const std::uint32_t s = active[k];
      app.Piece(s, span / (double(b.z_back[s]) - double(b.z_front[s])), k + 1 < na);
    }
    overlapped |= na > 1;
  }
  return overlapped;
}

}  // namespace

void TidyRows(const SuperZBuffer& b, int y0, int y1, TidyLists& out) {
  if (b.offset.size() != b.num_pixels() + 1)
    throw InputError("tidy: buffer offsets hold " + std::to_string(b.offset.size()) +
                     " entries, expected " + std::to_string(b.num_pixels() + 1));
  y0 = std::clamp(y0, 0, b.height);
  y1 = std::clamp(y1, y0, b.height);
  const std::size_t p0 = std::size_t(y0) * b.width, p1 = std::size_t(y1) * b.width;
  for (std::uint32_t i = b.offset[p0]; i < b.offset[p1]; ++i)
    if (b.material[i] > TidyLists::kMaterialMask)
      throw InputError("tidy: segment of material " + std::to_string(b.material[i]) + ", at most " +
                       std::to_string(TidyLists::kMaterialMask) + " are supported in exact mode");
  out.revision = 0;  // until complete: a throw below must not leave a valid-looking cache
  out.width = b.width;
  out.height = y1 - y0;
  out.overlapping_pixels = 0;
  out.offset.resize(p1 - p0 + 1);
  out.tau.clear();
  out.diffuse.clear();
  out.specular.clear();
  out.material.clear();
  out.moment.clear();
  // Pieces are about as many as segments; more where materials overlap.
  const std::size_t segments = b.offset[p1] - b.offset[p0], guess = segments + segments / 4;
  out.tau.reserve(guess);
  out.diffuse.reserve(guess);
  out.specular.reserve(guess);
  out.material.reserve(guess);
  if (b.shade_moments) out.moment.reserve(guess);
  // The segments' opacities 1 − e^(−τ) (1 for +inf), four at a time: each piece's colour per unit
  // opacity divides by its segment's.
  const std::uint32_t first = b.offset[p0], last = b.offset[p1];
  std::vector<float>& opacity = out.scratch.opacity;
  opacity.resize(last - first);
  Opacities(b.tau.data() + first, last - first, opacity.data());
  Appender app{b, out, opacity.data(), first};
  out.offset[0] = 0;
  for (std::size_t p = p0; p < p1; ++p) {
    const std::uint32_t b1 = b.offset[p + 1];
    bool overlapped = false;
    for (std::uint32_t i = b.offset[p]; i < b1;) {
      // The cluster of segments overlapping segment i, directly or through each other.
      float back = b.z_back[i];
      std::uint32_t j = i + 1;
      for (; j < b1 && b.z_front[j] < back; ++j) back = std::max(back, b.z_back[j]);
      if (j == i + 1) {
        if (Visible(b, i)) app.Piece(i, 1.0, false);
      } else {
        overlapped |= TidyCluster(app, i, j);
      }
      i = j;
    }
    out.overlapping_pixels += overlapped;
    if (out.num_pieces() >= std::numeric_limits<std::uint32_t>::max())
      throw InputError("tidy: more than 2^32 pieces; raise delta or lower the image size");
    out.offset[p - p0 + 1] = std::uint32_t(out.num_pieces());
  }
}

void TidyBuffer(const SuperZBuffer& b, TidyLists& out) {
  TidyRows(b, 0, b.height, out);
  out.revision = b.revision;
}

}  // namespace superz
