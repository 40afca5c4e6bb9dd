#include "render/compositor.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <thread>

#include "geometry/check.h"

namespace superz {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Opacity of optical depth τ, stable for small τ and exact (1) for τ = +inf.
inline double AlphaOf(double tau) { return -std::expm1(-tau); }

// 1 − e^(−x) and e^(−x) for x >= 0 in float, each to ~1.2e-7 relative (e^(−x) = 2^n·e^f with
// a Cody-Waite reduction; 1 − e^(−x) from e^f − 1 without cancellation). Branch-free (the clamp
// is an integer min on the bits of a non-negative float) so a loop of it vectorises. x >= 87,
// +inf included, gives a = 1, e = e^-87 ≈ 1.6e-38.
inline void OpacityTransmittance(float x, float& a, float& e) {
  std::int32_t xi = std::bit_cast<std::int32_t>(x);
  constexpr std::int32_t kCap = std::bit_cast<std::int32_t>(87.0f);
  xi = xi < kCap ? xi : kCap;
  const float xc = std::bit_cast<float>(xi);
  const float n = (-xc * 1.44269504089f + 12582912.0f) - 12582912.0f;  // round(−x / ln 2)
  const float f = (-xc - n * 0.693359375f) - n * -2.12194440e-4f;      // in [−0.35, 0.35]
  float p = 1.0f / 5040;
  p = p * f + 1.0f / 720;
  p = p * f + 1.0f / 120;
  p = p * f + 1.0f / 24;
  p = p * f + 1.0f / 6;
  p = p * f + 0.5f;
  p = p * f + 1.0f;
  const float em1 = p * f;  // e^f − 1
  const float scale = std::bit_cast<float>((std::int32_t(n) + 127) << 23);
  e = scale + scale * em1;
  a = -(scale * em1 + (scale - 1.0f));
}

// 1 − e^(−x) and e^(−x) in double, each accurate relative to itself (the tidy path).
inline void OpacityTransmittanceD(double x, double& a, double& e) {
  a = -std::expm1(-x);
  e = a < 0.5 ? 1.0 - a : std::exp(-x);
}

// kFast: the float evaluation (each of a and e to ~1e-7 relative: the image is float anyway);
// else libm in double (the public per-pixel primitive).
template <bool kFast>
inline void Exp(double x, double& a, double& e) {
  if constexpr (kFast) {
    float af, ef;
    OpacityTransmittance(float(x), af, ef);
    e = ef;
    a = x < 0.25 ? double(af) : 1.0 - double(ef);
  } else {
    OpacityTransmittanceD(x, a, e);
  }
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
template <bool kFast>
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
        Exp<kFast>(segs[s].tau, a, e);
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
      Exp<kFast>(sum_tau, a, e);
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
  ExactCore<false>(segs, frags, 1.0 - early_termination, sc, acc);
  return {acc.r, acc.g, acc.b, 1.0 - acc.T};
}

std::string CompositeStats::ToString() const {
  return superz::ToString(mode) + " composite of " + rect.ToString() + ": " +
         std::to_string(segments) + " segments, " + std::to_string(tidied_pixels) +
         " pixels tidied";
}

void Compositor::Prepare(const SuperZBuffer& buffer, std::span<const MaterialLook> looks) {
  ValidateLooks(looks);
  if (looks.size() < buffer.material_rects.size())
    throw InputError("compositor: got " + std::to_string(looks.size()) +
                     " material looks, the buffer has " +
                     std::to_string(buffer.material_rects.size()) + " materials");
  if (pre_.size() < looks.size()) pre_.resize(looks.size());
  if (t_.size() < looks.size()) t_.resize(looks.size());
  for (std::size_t i = 0; i < looks.size(); ++i) {
    const MaterialLook& l = looks[i];
    pre_[i] = {l.transparency,       l.color.x(),          l.color.y(),         l.color.z(),
               l.specular_color.x(), l.specular_color.y(), l.specular_color.z()};
    t_[i] = float(l.transparency);
  }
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

void Compositor::Reserve(const SuperZBuffer& buffer, std::size_t max_fragments) {
  std::size_t longest = 0, row = 0;
  for (std::size_t p = 0; p + 1 < buffer.offset.size(); ++p)
    longest = std::max<std::size_t>(longest, buffer.offset[p + 1] - buffer.offset[p]);
  for (int y = 0; y < buffer.height; ++y)
    row = std::max<std::size_t>(row, buffer.offset[std::size_t(y + 1) * buffer.width] -
                                         buffer.offset[std::size_t(y) * buffer.width]);
  if (looked_.capacity() < longest) looked_.reserve(longest);
  scratch_.Reserve(longest, max_fragments);
  Grow(alpha_, row);
  Grow(trans_, row);
  Grow(factor_, row);
  if (pre_.size() < buffer.material_rects.size()) pre_.resize(buffer.material_rects.size());
  if (t_.size() < buffer.material_rects.size()) t_.resize(buffer.material_rects.size());
}

// Per segment of [s0, s1): opacity a' and transmittance 1 − a' after the look, and the factor
// that scales the stored premultiplied colour (exact: a'/a; paper: t).
void Compositor::PrepareSegments(const SuperZBuffer& buf, std::uint32_t s0, std::uint32_t s1,
                                 bool exact) {
  const std::size_t n = s1 - s0;
  Grow(alpha_, n);
  Grow(trans_, n);
  Grow(factor_, n);
  const float* tau = buf.tau.data() + s0;
  const std::uint16_t* mat = buf.material.data() + s0;
  const float* t = t_.data();
  float* al = alpha_.data();
  float* tr = trans_.data();
  float* fa = factor_.data();
  // The look's transparency per segment first (a gather), then branch-free math that vectorises.
  for (std::size_t i = 0; i < n; ++i) fa[i] = t[mat[i]];
  if (exact) {
    for (std::size_t i = 0; i < n; ++i) {
      float a, e, a0, e0;
      OpacityTransmittance(fa[i] * tau[i], a, e);
      OpacityTransmittance(tau[i], a0, e0);
      al[i] = a;
      tr[i] = e;
      fa[i] = a / (a0 + 1e-30f);  // c' = c·a'/a (a0 > 0 for every stored segment)
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      float a0, e0;
      OpacityTransmittance(tau[i], a0, e0);
      al[i] = fa[i] * a0;
      tr[i] = 1.0f - fa[i] * a0;
    }
  }
}

// One pixel front to back in transmittance form (T ← T·(1 − a), C ← C + T·c): T in double keeps
// the light left behind near-opaque segments. Exact mode composites runs of overlapping segments
// ("clusters") through the tidy primitive; single segments directly.
PixelRgba Compositor::ExactPixel(const SuperZBuffer& buf, std::size_t p, std::uint32_t s0,
                                 double et, CompositeStats& stats) {
  double T = 1.0, R = 0, G = 0, B = 0;
  const double t_stop = 1.0 - et;
  const std::uint32_t b0 = buf.offset[p], b1 = buf.offset[p + 1];
  bool tidied = false;
  for (std::uint32_t i = b0; i < b1;) {
    const LookPre& L = pre_[buf.material[i]];
    if (!(L.t > 0.0)) {
      ++i;
      continue;
    }
    // Extend over the segments that overlap this one (directly or through each other).
    float back = buf.z_back[i];
    std::uint32_t j = i + 1;
    int visible = 1;
    for (; j < b1 && buf.z_front[j] < back; ++j)
      if (pre_[buf.material[j]].t > 0.0) {
        back = std::max(back, buf.z_back[j]);
        ++visible;
      }
    if (visible == 1) {
      const std::size_t k = i - s0;
      const double sd = buf.shade_diffuse[i], ss = buf.shade_specular[i];
      const double w = T * factor_[k];
      R += w * (L.r * sd + L.sr * ss);
      G += w * (L.g * sd + L.sg * ss);
      B += w * (L.b * sd + L.sb * ss);
      T *= trans_[k];
      stats.segments += j - i;
    } else {
      tidied = true;
      looked_.clear();
      for (std::uint32_t k = i; k < j; ++k) {
        const LookPre& M = pre_[buf.material[k]];
        const std::size_t q = k - s0;
        if (!(M.t > 0.0) || !(alpha_[q] > 0.0f)) continue;
        // k = c'/a' = c·(a'/a)/a'.
        const double sd = buf.shade_diffuse[k], ss = buf.shade_specular[k];
        const double inv = double(factor_[q]) / double(alpha_[q]);
        LookedSegment sg;
        sg.z_front = buf.z_front[k];
        sg.z_back = buf.z_back[k];
        sg.tau = M.t * double(buf.tau[k]);
        sg.r = float((M.r * sd + M.sr * ss) * inv);
        sg.g = float((M.g * sd + M.sg * ss) * inv);
        sg.b = float((M.b * sd + M.sb * ss) * inv);
        looked_.push_back(sg);
      }
      Accum acc{T, R, G, B};
      ExactCore<true>(looked_, {}, t_stop, scratch_, acc);
      T = acc.T;
      R = acc.r;
      G = acc.g;
      B = acc.b;
      stats.segments += j - i;
    }
    i = j;
    if (T <= t_stop) break;
  }
  stats.tidied_pixels += tidied;
  return {R, G, B, 1.0 - T};
}

PixelRgba Compositor::PaperPixel(const SuperZBuffer& buf, std::size_t p, std::uint32_t s0,
                                 double et, CompositeStats& stats) const {
  double T = 1.0, R = 0, G = 0, B = 0;
  const double t_stop = 1.0 - et;
  const std::uint32_t b0 = buf.offset[p], b1 = buf.offset[p + 1];
  for (std::uint32_t i = b0; i < b1; ++i) {
    const LookPre& L = pre_[buf.material[i]];
    if (!(L.t > 0.0)) continue;
    ++stats.segments;
    const std::size_t k = i - s0;
    const double sd = buf.shade_diffuse[i], ss = buf.shade_specular[i];
    const double w = T * factor_[k];
    R += w * (L.r * sd + L.sr * ss);
    G += w * (L.g * sd + L.sg * ss);
    B += w * (L.b * sd + L.sb * ss);
    T *= trans_[k];
    if (T <= t_stop) break;
  }
  return {R, G, B, 1.0 - T};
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

  CompositeStats stats;
  stats.mode = settings.mode;
  stats.rect = rect.Intersect(PixelRect::Full(buffer.width, buffer.height));
  const float bg_r = settings.background.x(), bg_g = settings.background.y(),
              bg_b = settings.background.z();
  const bool exact = settings.mode == CompositeMode::kExact;
  for (int y = stats.rect.y0; y < stats.rect.y1; ++y) {
    const std::size_t row = std::size_t(y) * buffer.width;
    const std::uint32_t s0 = buffer.offset[row + stats.rect.x0];
    const std::uint32_t s1 = buffer.offset[row + stats.rect.x1];
    PrepareSegments(buffer, s0, s1, exact);
    float* out = image.pixel(stats.rect.x0, y);
    for (int x = stats.rect.x0; x < stats.rect.x1; ++x, out += 4) {
      const std::size_t p = row + x;
      if (buffer.offset[p] == buffer.offset[p + 1]) {
        out[0] = bg_r;
        out[1] = bg_g;
        out[2] = bg_b;
        out[3] = 0.0f;
        continue;
      }
      const PixelRgba c =
          exact ? ExactPixel(buffer, p, s0, et, stats) : PaperPixel(buffer, p, s0, et, stats);
      const double w = 1.0 - c.a;
      out[0] = float(c.r + w * bg_r);
      out[1] = float(c.g + w * bg_g);
      out[2] = float(c.b + w * bg_b);
      out[3] = float(c.a);
    }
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
  for (const CompositeStats& s : stats) {
    total.segments += s.segments;
    total.tidied_pixels += s.tidied_pixels;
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
