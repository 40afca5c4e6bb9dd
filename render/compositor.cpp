#include "render/compositor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <thread>

#include "geometry/check.h"
#include "render/opacity_math.h"

// The 32-byte vectors of the AVX2 clone pass through inline helpers only (see opacity_math.h).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace superz {
namespace {

constexpr float kInfF = std::numeric_limits<float>::infinity();
// Pieces prepared at a time: their opacity and transmittance (8 bytes each) stay in L1.
constexpr std::uint32_t kPreparedRun = 2048;

// Opacity of optical depth τ, stable for small τ and exact (1) for τ = +inf.
inline double AlphaOf(double tau) { return -std::expm1(-tau); }

// 1 − e^(−x) and e^(−x) in double, each accurate relative to itself (CompositeExactPixel).
inline void OpacityTransmittanceD(double x, double& a, double& e) {
  a = -std::expm1(-x);
  e = a < 0.5 ? 1.0 - a : std::exp(-x);
}

// Front-to-back state in transmittance form: C ← C + T·c, T ← T·(1 − a).
struct Accum {
  double T = 1, r = 0, g = 0, b = 0;
  void Add(double e, double cr, double cg, double cb) {
    r += T * cr;
    g += T * cg;
    b += T * cb;
    T *= e;
  }
};

template <typename T>
void Grow(std::vector<T>& v, std::size_t n) {
  if (v.size() < n) v.resize(n);
}

}  // namespace

MaterialLook LookOf(const RenderMaterial& material) {
  MaterialLook look;
  look.color = material.color;
  look.transparency = material.transparency;
  return look;
}

std::vector<MaterialLook> LooksOf(const std::vector<RenderMaterial>& materials) {
  std::vector<MaterialLook> looks;
  looks.reserve(materials.size());
  for (const RenderMaterial& m : materials) looks.push_back(LookOf(m));
  return looks;
}

void ValidateLooks(std::span<const MaterialLook> looks) {
  for (std::size_t i = 0; i < looks.size(); ++i) {
    const double t = looks[i].transparency;
    if (!(t >= 0.0 && t <= 1.0)) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "material %zu: transparency got %g, expected a value in [0, 1]", i, t);
      throw InputError(buf);
    }
  }
}

void PixelScratch::Reserve(std::size_t n_segments, std::size_t n_fragments) {
  Grow(fragments, n_fragments);
  Grow(bounds, 2 * n_segments + n_fragments);
  Grow(active, n_segments);
  Grow(order, n_segments);
}

namespace {

// The tidy sweep of CompositeExactPixel, continuing from `acc`; stops once acc.T <= t_stop.
void ExactCore(std::span<const LookedSegment> segs, std::span<const Fragment> frags, double t_stop,
               PixelScratch& sc, Accum& acc) {
  const int ns = int(segs.size()), nf = int(frags.size());
  sc.Reserve(segs.size(), frags.size());
  // Segments by z_front and fragments by depth, both stable (insertion sorts: lists are short).
  for (int i = 0; i < ns; ++i) {
    int j = i;
    while (j > 0 && segs[sc.order[j - 1]].z_front > segs[i].z_front) {
      sc.order[j] = sc.order[j - 1];
      --j;
    }
    sc.order[j] = i;
  }
  for (int i = 0; i < nf; ++i) {
    int j = i;
    while (j > 0 && sc.fragments[j - 1].depth > frags[i].depth) {
      sc.fragments[j] = sc.fragments[j - 1];
      --j;
    }
    sc.fragments[j] = frags[i];
  }
  // Every segment end and fragment depth is a boundary of the tidied list.
  int nb = 0;
  for (const LookedSegment& s : segs) {
    sc.bounds[nb++] = s.z_front;
    sc.bounds[nb++] = s.z_back;
  }
  for (int i = 0; i < nf; ++i) sc.bounds[nb++] = sc.fragments[i].depth;
  if (nb <= 24) {  // typical clusters: a few segments
    for (int i = 1; i < nb; ++i) {
      const float v = sc.bounds[i];
      int j = i;
      for (; j > 0 && sc.bounds[j - 1] > v; --j) sc.bounds[j] = sc.bounds[j - 1];
      sc.bounds[j] = v;
    }
  } else {
    std::sort(sc.bounds.begin(), sc.bounds.begin() + nb);
  }
  nb = int(std::unique(sc.bounds.begin(), sc.bounds.begin() + nb) - sc.bounds.begin());

  auto fragment = [&](const Fragment& f) { acc.Add(1.0 - double(f.a), f.r, f.g, f.b); };
  int fi = 0, si = 0, na = 0;
  for (int bi = 0; bi < nb; ++bi) {
    const float lo = sc.bounds[bi];
    for (; fi < nf && sc.fragments[fi].depth <= lo; ++fi) {
      fragment(sc.fragments[fi]);
      if (acc.T <= t_stop) return;
    }
    for (; si < ns && segs[sc.order[si]].z_front <= lo; ++si) {
      const int s = sc.order[si];
      if (segs[s].z_back > segs[s].z_front) {
        sc.active[na++] = s;
      } else if (segs[s].tau > 0) {  // zero length: a point sample
        double a, e;
        OpacityTransmittanceD(segs[s].tau, a, e);
        acc.Add(e, a * segs[s].r, a * segs[s].g, a * segs[s].b);
      }
    }
    int keep = 0;
    for (int i = 0; i < na; ++i)
      if (segs[sc.active[i]].z_back > lo) sc.active[keep++] = sc.active[i];
    na = keep;
    if (bi + 1 == nb || na == 0) continue;
    const double span = double(sc.bounds[bi + 1]) - double(lo);
    // Merge the coincident pieces: τ adds, colour is the τ-weighted mean of the k's.
    double sum_tau = 0, r = 0, g = 0, b = 0, inf_w = 0, ir = 0, ig = 0, ib = 0;
    for (int i = 0; i < na; ++i) {
      const LookedSegment& s = segs[sc.active[i]];
      const double x = span / (double(s.z_back) - double(s.z_front));
      if (std::isinf(s.tau)) {
        inf_w += x;
        ir += x * s.r;
        ig += x * s.g;
        ib += x * s.b;
      } else {
        const double tp = x * s.tau;
        sum_tau += tp;
        r += tp * s.r;
        g += tp * s.g;
        b += tp * s.b;
      }
    }
    if (inf_w > 0) {
      acc.Add(0.0, ir / inf_w, ig / inf_w, ib / inf_w);
    } else if (sum_tau > 0) {
      double a, e;
      OpacityTransmittanceD(sum_tau, a, e);
      const double f = a / sum_tau;
      acc.Add(e, r * f, g * f, b * f);
    }
    if (acc.T <= t_stop) return;
  }
  for (; fi < nf; ++fi) {
    fragment(sc.fragments[fi]);
    if (acc.T <= t_stop) return;
  }
}

}  // namespace

PixelRgba CompositeExactPixel(std::span<const LookedSegment> segs, std::span<const Fragment> frags,
                              double early_termination, PixelScratch& sc) {
  Accum acc;
  ExactCore(segs, frags, 1.0 - early_termination, sc, acc);
  return {acc.r, acc.g, acc.b, 1.0 - acc.T};
}

std::string CompositeStats::ToString() const {
  return superz::ToString(mode) + " composite of " + rect.ToString() + ": " +
         std::to_string(segments) + " segments, " + std::to_string(pieces) + " pieces, " +
         std::to_string(tidied_pixels) + " pixels tidied" +
         (tidied_buffer ? " (buffer tidied in this call)" : "");
}

void Compositor::Prepare(const SuperZBuffer& buffer, std::span<const MaterialLook> looks) {
  ValidateLooks(looks);
  if (looks.size() < buffer.material_rects.size())
    throw InputError("compositor: got " + std::to_string(looks.size()) +
                     " material looks, the buffer has " +
                     std::to_string(buffer.material_rects.size()) + " materials");
  Grow(pre_, looks.size());
  Grow(t_, looks.size());
  for (std::size_t i = 0; i < looks.size(); ++i) {
    const MaterialLook& l = looks[i];
    pre_[i].color = Float4{l.color.x(), l.color.y(), l.color.z(), 0};
    pre_[i].specular = Float4{l.specular_color.x(), l.specular_color.y(), l.specular_color.z(), 0};
    t_[i] = float(l.transparency);
    pre_[i].t = t_[i];
  }
}

const std::vector<float>& Compositor::Opacities(const SuperZBuffer& buffer) {
  if (opacity_ && buffer.revision != 0 && opacity_->revision == buffer.revision &&
      opacity_->alpha.size() == buffer.num_segments())
    return opacity_->alpha;
  if (!opacity_ || opacity_shared_) {  // never rebuild what other lanes may still read
    opacity_ = std::make_shared<SegmentOpacity>();
    opacity_shared_ = false;
  }
  opacity_->revision = 0;
  const std::size_t n = buffer.num_segments();
  const float* tau = buffer.tau.data();
  std::vector<float>& alpha = opacity_->alpha;
  alpha.resize(n);
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    Float4 x, a, e;
    std::memcpy(&x, tau + i, sizeof x);
    OpacityTransmittance(x, a, e);
    std::memcpy(alpha.data() + i, &a, sizeof a);
  }
  for (; i < n; ++i) {
    float e;
    OpacityTransmittance(tau[i], alpha[i], e);
  }
  opacity_->revision = buffer.revision;
  return alpha;
}

const TidyLists& Compositor::Tidied(const SuperZBuffer& buffer, bool* rebuilt) {
  const bool valid = tidy_ && buffer.revision != 0 && tidy_->revision == buffer.revision &&
                     tidy_->width == buffer.width && tidy_->height == buffer.height;
  if (rebuilt) *rebuilt = !valid;
  if (valid) return *tidy_;
  if (!tidy_ || tidy_shared_) {  // never rebuild what other lanes may still read
    tidy_ = std::make_shared<TidyLists>();
    tidy_shared_ = false;
  }
  TidyBuffer(buffer, *tidy_);
  return *tidy_;
}

void Compositor::LookSegments(const SuperZBuffer& buffer, std::span<const MaterialLook> looks,
                              int x, int y, std::vector<LookedSegment>& out) {
  out.clear();
  const std::size_t p = std::size_t(y) * buffer.width + x;
  for (std::uint32_t i = buffer.offset[p]; i < buffer.offset[p + 1]; ++i) {
    const std::uint16_t m = buffer.material[i];
    if (m >= looks.size())
      throw InputError("compositor: segment of material " + std::to_string(m) + " but only " +
                       std::to_string(looks.size()) + " looks");
    const MaterialLook& l = looks[m];
    if (!(l.transparency > 0.0)) continue;
    const double tau = buffer.tau[i], a0 = AlphaOf(tau);
    if (!(a0 > 0)) continue;
    const double sd = buffer.shade_diffuse[i], ss = buffer.shade_specular[i];
    LookedSegment s;
    s.z_front = buffer.z_front[i];
    s.z_back = buffer.z_back[i];
    s.tau = l.transparency * tau;
    s.r = float((l.color.x() * sd + l.specular_color.x() * ss) / a0);
    s.g = float((l.color.y() * sd + l.specular_color.y() * ss) / a0);
    s.b = float((l.color.z() * sd + l.specular_color.z() * ss) / a0);
    out.push_back(s);
  }
}

void Compositor::Reserve(const SuperZBuffer& buffer, CompositeMode mode,
                         std::size_t max_fragments) {
  std::size_t longest = 0;
  for (std::size_t p = 0; p + 1 < buffer.offset.size(); ++p)
    longest = std::max<std::size_t>(longest, buffer.offset[p + 1] - buffer.offset[p]);
  if (looked_.capacity() < longest) looked_.reserve(longest);
  scratch_.Reserve(longest, max_fragments);
  Grow(pre_, buffer.material_rects.size());
  Grow(t_, buffer.material_rects.size());
  if (mode == CompositeMode::kPaper) {
    Opacities(buffer);
    return;
  }
  const TidyLists& tidy = Tidied(buffer);
  std::size_t run = 0;
  for (int y = 0; y < buffer.height; ++y) {
    const std::size_t p0 = std::size_t(y) * buffer.width, p1 = p0 + buffer.width;
    run = std::max<std::size_t>(run, tidy.offset[p1] - tidy.offset[p0]);
  }
  Grow(factor_, run);
  Grow(trans_, run);
}

namespace {

// Per piece: transparency scales τ, so a' = 1 − e^(−tτ) and the colour factor is a' (the piece
// stores colour per unit opacity); a piece of τ = +inf (stored as −x) stays opaque for any t > 0.
// Eight lanes, branch-free; on x86-64 an AVX2 clone is picked at load time where the CPU has it
// (same IEEE operations lane by lane, so the same bits as the SSE2 default).
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target_clones("avx2", "default")))
#endif
void PrepareExactPieces(const float* tau, const std::uint16_t* mat, const float* t_of, std::size_t n,
                        float* fa, float* tr) {
  constexpr std::uint16_t kMask = TidyLists::kMaterialMask;
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    Float8 t, x, a, e;
    for (int k = 0; k < 8; ++k) t[k] = t_of[mat[i + k] & kMask];
    std::memcpy(&x, tau + i, sizeof x);
    const Float8 opaque = t > 0.0f ? Float8{} + kInfF : Float8{};
    x = x < 0.0f ? opaque : t * x;
    OpacityTransmittance(x, a, e);
    std::memcpy(fa + i, &a, sizeof a);
    std::memcpy(tr + i, &e, sizeof e);
  }
  for (; i < n; ++i) {
    const float t = t_of[mat[i] & kMask];
    const float x = tau[i] < 0.0f ? (t > 0.0f ? kInfF : 0.0f) : t * tau[i];
    OpacityTransmittance(x, fa[i], tr[i]);
  }
}

}  // namespace

void Compositor::PrepareExactRun(const TidyLists& tidy, std::uint32_t s0, std::uint32_t s1) {
  const std::size_t n = s1 - s0;
  Grow(factor_, n);
  Grow(trans_, n);
  PrepareExactPieces(tidy.tau.data() + s0, tidy.material.data() + s0, t_.data(), n, factor_.data(),
                     trans_.data());
}

// One pixel's tidied pieces front to back. A single piece uses the row's prepared a' and e'; a
// group of coincident pieces is merged first (τ' adds, colour is the τ'-weighted mean of the
// pieces' colours per unit opacity; pieces of infinite τ' make it opaque with their length-weighted
// mean colour).
// Inlined into the pixel loop: at about one segment a pixel the call itself would dominate.
[[gnu::always_inline]] inline Compositor::Pixel Compositor::ExactPixel(
    const TidyLists& tidy, std::size_t p, std::uint32_t s0, float t_stop, bool& overlapped) const {
  // The arrays as local pointers: loads through the vectors would be repeated every piece.
  const std::uint16_t* mat = tidy.material.data();
  const float *diffuse = tidy.diffuse.data(), *specular = tidy.specular.data();
  const float *tau_of = tidy.tau.data(), *t_of = t_.data();
  const float *fa = factor_.data(), *tr = trans_.data();  // indexed by piece − s0
  const LookPre* pre = pre_.data();
  bool grouped = false;
  Pixel px;
  const std::uint32_t b1 = tidy.offset[p + 1];
  for (std::uint32_t i = tidy.offset[p]; i < b1;) {
    const std::uint16_t mi = mat[i];
    if (!(mi & TidyLists::kGroupContinues)) {
      const LookPre& L = pre[mi];
      const Float4 c0 = (L.color * diffuse[i] + L.specular * specular[i]) * fa[i - s0];
      const float e0 = tr[i - s0];
      if (i + 1 < b1 && !(mat[i + 1] & TidyLists::kGroupContinues)) {
        // Two single pieces: their own over (c0 + e0·c1, e0·e1) does not wait on T, which halves
        // the chain through T. Stops after the first where one at a time would.
        const LookPre& M = pre[mat[i + 1]];
        const Float4 c1 =
            (M.color * diffuse[i + 1] + M.specular * specular[i + 1]) * fa[i + 1 - s0];
        const float T0 = px.T * e0;
        if (T0 <= t_stop) {
          px.c += px.T * c0;
          px.T = T0;
          break;
        }
        px.c += px.T * (c0 + e0 * c1);
        px.T *= e0 * tr[i + 1 - s0];
        i += 2;
      } else {
        px.c += px.T * c0;
        px.T *= e0;
        ++i;
      }
    } else {
      // The group's opacity and transmittance from its pieces' (1 − Π(1 − a_j) accumulated
      // without cancellation, so no exp here); its colour weights need τ'_j = t·τ_j.
      grouped = true;
      const std::uint16_t m1 = mat[i + 1];
      if (!(m1 & TidyLists::kGroupContinues) && tau_of[i] >= 0.0f && tau_of[i + 1] >= 0.0f) {
        // The usual group: two finite pieces (an overlap at a material boundary).
        const std::uint16_t m0 = mi & TidyLists::kMaterialMask;
        const float w0 = t_of[m0] * tau_of[i], w1 = t_of[m1] * tau_of[i + 1], sum = w0 + w1;
        const float a0 = fa[i - s0];
        const float ag = a0 + (1.0f - a0) * fa[i + 1 - s0];
        const Float4 c = w0 * (pre[m0].color * diffuse[i] + pre[m0].specular * specular[i]) +
                         w1 * (pre[m1].color * diffuse[i + 1] + pre[m1].specular * specular[i + 1]);
        if (sum > 0.0f) {
          px.c += (px.T * (ag / sum)) * c;
          px.T *= tr[i - s0] * tr[i + 1 - s0];
        }
        i += 2;
        if (px.T <= t_stop) break;
        continue;
      }
      float ag = 0, eg = 1, sum = 0, inf_w = 0;
      Float4 c = {0, 0, 0, 0}, inf_c = {0, 0, 0, 0};
      bool more = true;
      for (; more; ++i) {
        const std::uint16_t m = mat[i];
        more = m & TidyLists::kGroupContinues;
        const std::uint16_t mm = m & TidyLists::kMaterialMask;
        const Float4 k = pre[mm].color * diffuse[i] + pre[mm].specular * specular[i];
        const float a = fa[i - s0], t = t_of[mm], tau = tau_of[i];
        ag += (1.0f - ag) * a;
        eg *= tr[i - s0];
        if (tau >= 0.0f) {
          sum += t * tau;
          c += (t * tau) * k;
        } else if (t > 0.0f) {
          inf_w -= tau;
          inf_c -= tau * k;
        }
      }
      if (inf_w > 0.0f) {
        px.c += (px.T / inf_w) * inf_c;
        px.T = 0;
      } else if (sum > 0.0f) {
        px.c += (px.T * (ag / sum)) * c;
        px.T *= eg;
      }
    }
    if (px.T <= t_stop) break;
  }
  overlapped = grouped;
  return px;
}

// One pixel's segments front to back with a → t·a (Eq. 11), in z_front order.
[[gnu::always_inline]] inline Compositor::Pixel Compositor::PaperPixel(const SuperZBuffer& buf,
                                                                       const float* alpha,
                                                                       std::size_t p,
                                                                       float t_stop) const {
  const std::uint16_t* mat = buf.material.data();
  const float *diffuse = buf.shade_diffuse.data(), *specular = buf.shade_specular.data();
  const LookPre* pre = pre_.data();
  Pixel px;
  const std::uint32_t b1 = buf.offset[p + 1];
  std::uint32_t i = buf.offset[p];
  // Two segments at a time, as in ExactPixel.
  for (; i + 1 < b1; i += 2) {
    const LookPre& L = pre[mat[i]];
    const LookPre& M = pre[mat[i + 1]];
    const Float4 c0 = (L.color * diffuse[i] + L.specular * specular[i]) * L.t;
    const Float4 c1 = (M.color * diffuse[i + 1] + M.specular * specular[i + 1]) * M.t;
    const float e0 = 1.0f - L.t * alpha[i], e1 = 1.0f - M.t * alpha[i + 1];
    const float T0 = px.T * e0;
    if (T0 <= t_stop) {
      px.c += px.T * c0;
      px.T = T0;
      return px;
    }
    px.c += px.T * (c0 + e0 * c1);
    px.T *= e0 * e1;
    if (px.T <= t_stop) return px;
  }
  if (i < b1) {
    const LookPre& L = pre[mat[i]];
    px.c += px.T * ((L.color * diffuse[i] + L.specular * specular[i]) * L.t);
    px.T *= 1.0f - L.t * alpha[i];
  }
  return px;
}

CompositeStats Compositor::Composite(const SuperZBuffer& buffer,
                                     std::span<const MaterialLook> looks,
                                     const RenderSettings& settings, PixelRect rect, Image& image) {
  if (image.width == 0 && image.height == 0 && image.rgba.empty())
    image = Image(buffer.width, buffer.height);
  if (image.width != buffer.width || image.height != buffer.height ||
      image.rgba.size() != buffer.num_pixels() * 4)
    throw InputError("compositor: image is " + std::to_string(image.width) + "x" +
                     std::to_string(image.height) + ", the buffer " + std::to_string(buffer.width) +
                     "x" + std::to_string(buffer.height));
  if (buffer.offset.size() != buffer.num_pixels() + 1)
    throw InputError("compositor: buffer offsets hold " + std::to_string(buffer.offset.size()) +
                     " entries, expected " + std::to_string(buffer.num_pixels() + 1));
  const double et = settings.early_termination;
  if (!(et >= 0.0 && et <= 1.0))
    throw InputError("render.early_termination: expected a value in [0, 1]");
  Prepare(buffer, looks);
  const bool exact = settings.mode == CompositeMode::kExact;
  bool tidied_buffer = false;
  const TidyLists* tidy = exact ? &Tidied(buffer, &tidied_buffer) : nullptr;
  const float* alpha = exact ? nullptr : Opacities(buffer).data();

  CompositeStats stats;
  stats.mode = settings.mode;
  stats.tidied_buffer = tidied_buffer;
  stats.rect = rect.Intersect(PixelRect::Full(buffer.width, buffer.height));
  // Lane 3 is −1 so that v = C + T·bg + (0, 0, 0, 1) puts A = 1 − T there (colours have 0).
  const Float4 bg = {settings.background.x(), settings.background.y(), settings.background.z(),
                     -1.0f};
  const Float4 empty = bg + Float4{0, 0, 0, 1};  // a pixel without segments: (bg, 0)
  // Rounded down so that et > 0 never stops at T = 1 (nothing composited yet).
  const float t_stop = std::min(float(1.0 - et), et > 0.0 ? std::nextafter(1.0f, 0.0f) : 1.0f);
  // One loop per mode, each with its pixel function inlined.
  auto rows = [&]<bool kExact>() {
    const std::vector<std::uint32_t>& offset = kExact ? tidy->offset : buffer.offset;
    std::size_t tidied_pixels = 0;
    for (int y = stats.rect.y0; y < stats.rect.y1; ++y) {
      const std::size_t row = std::size_t(y) * buffer.width;
      stats.segments += buffer.offset[row + stats.rect.x1] - buffer.offset[row + stats.rect.x0];
      // Exact mode: runs of pixels whose pieces fit the prepared arrays in L1 (at least one
      // pixel). Paper mode prepares nothing: one run a row.
      for (int x = stats.rect.x0, x_end; x < stats.rect.x1; x = x_end) {
        const std::uint32_t s0 = offset[row + x];
        x_end = kExact ? x + 1 : stats.rect.x1;
        if constexpr (kExact) {
          while (x_end < stats.rect.x1 && offset[row + x_end + 1] - s0 <= kPreparedRun) ++x_end;
          PrepareExactRun(*tidy, s0, offset[row + x_end]);
          stats.pieces += offset[row + x_end] - s0;
        }
        float* out = image.pixel(x, y);
        for (int xi = x; xi < x_end; ++xi, out += 4) {
          const std::size_t p = row + xi;
          if (offset[p] == offset[p + 1]) {
            std::memcpy(out, &empty, sizeof empty);
            continue;
          }
          Pixel px;
          if constexpr (kExact) {
            bool overlapped = false;
            px = ExactPixel(*tidy, p, s0, t_stop, overlapped);
            tidied_pixels += overlapped;
          } else {
            px = PaperPixel(buffer, alpha, p, t_stop);
          }
          const Float4 v = px.c + px.T * bg + Float4{0, 0, 0, 1};
          std::memcpy(out, &v, sizeof v);
        }
      }
    }
    stats.tidied_pixels = tidied_pixels;
  };
  if (exact) {
    rows.template operator()<true>();
  } else {
    rows.template operator()<false>();
  }
  return stats;
}

CompositeStats Compositor::Composite(const SuperZBuffer& buffer,
                                     std::span<const MaterialLook> looks,
                                     const RenderSettings& settings, Image& image) {
  return Composite(buffer, looks, settings, PixelRect::Full(buffer.width, buffer.height), image);
}

PixelRgba Compositor::CompositePixelWithFragments(const SuperZBuffer& buffer,
                                                  std::span<const MaterialLook> looks,
                                                  const RenderSettings& settings, int x, int y,
                                                  std::span<const Fragment> fragments) {
  if (x < 0 || y < 0 || x >= buffer.width || y >= buffer.height)
    throw InputError("compositor: pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                     ") is outside the " + std::to_string(buffer.width) + "x" +
                     std::to_string(buffer.height) + " buffer");
  ValidateLooks(looks);
  LookSegments(buffer, looks, x, y, looked_);
  return CompositeExactPixel(looked_, fragments, settings.early_termination, scratch_);
}

CompositeStats CompositeParallel(const SuperZBuffer& buffer, std::span<const MaterialLook> looks,
                                 const RenderSettings& settings, PixelRect rect, Image& image,
                                 std::span<Compositor> lanes) {
  if (lanes.empty()) throw InputError("compositor: CompositeParallel needs at least one lane");
  if (image.width == 0 && image.height == 0 && image.rgba.empty())
    image = Image(buffer.width, buffer.height);
  rect = rect.Intersect(PixelRect::Full(buffer.width, buffer.height));
  const int n = std::max(1, std::min(int(lanes.size()), rect.height()));
  bool tidied = false;
  if (buffer.revision != 0) {  // made once, then shared: the lanes only read them
    if (settings.mode == CompositeMode::kExact) {
      lanes[0].Tidied(buffer, &tidied);
      for (int i = 0; i < n; ++i) {
        lanes[i].tidy_ = lanes[0].tidy_;
        lanes[i].tidy_shared_ = n > 1;
      }
    } else {
      lanes[0].Opacities(buffer);
      for (int i = 0; i < n; ++i) {
        lanes[i].opacity_ = lanes[0].opacity_;
        lanes[i].opacity_shared_ = n > 1;
      }
    }
  }
  std::vector<CompositeStats> stats(n);
  std::vector<std::exception_ptr> errors(n);
  auto band = [&](int i) {
    try {
      PixelRect r = rect;
      r.y0 = rect.y0 + int(long(rect.height()) * i / n);
      r.y1 = rect.y0 + int(long(rect.height()) * (i + 1) / n);
      stats[i] = lanes[i].Composite(buffer, looks, settings, r, image);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  for (int i = 1; i < n; ++i) threads.emplace_back(band, i);
  band(0);
  for (auto& t : threads) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  CompositeStats total;
  total.mode = settings.mode;
  total.rect = rect;
  total.tidied_buffer = tidied;
  for (const CompositeStats& s : stats) {
    total.segments += s.segments;
    total.pieces += s.pieces;
    total.tidied_pixels += s.tidied_pixels;
    total.tidied_buffer |= s.tidied_buffer;
  }
  return total;
}

PixelRect ChangedRect(const SuperZBuffer& buffer, std::span<const MaterialLook> before,
                      std::span<const MaterialLook> after) {
  PixelRect r;
  const std::size_t n = std::max(before.size(), after.size());
  for (std::size_t m = 0; m < n && m < buffer.material_rects.size(); ++m) {
    const bool same = m < before.size() && m < after.size() && before[m].color == after[m].color &&
                      before[m].specular_color == after[m].specular_color &&
                      before[m].transparency == after[m].transparency;
    if (!same) r = r.Union(buffer.material_rects[m]);
  }
  return r;
}

}  // namespace superz
