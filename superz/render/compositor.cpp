#include "superz/render/compositor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <optional>

#include "superz/base/check.h"
#include "superz/render/internal/lane_composite.h"
#include "superz/render/internal/lane_lists.h"
#include "superz/render/internal/lane_opacities.h"
#include "superz/render/internal/worker_pool.h"

namespace superz {
namespace {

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
        if (acc.T <= t_stop) return;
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
         (laid_out_rows > 0 ? ", " + std::to_string(laid_out_rows) + " rows laid out" : "") +
         (composed_blocks > 0 ? ", " + std::to_string(composed_blocks) + " blocks composed" : "");
}

struct Compositor::State {
  // The mode's layout of `buffer`, its exact-mode opacities at the transparencies of `looks`
  // (none: as they are, composed again on up to `threads` threads); says in `stats` what it made
  // (laid_out_rows, composed_blocks).
  LaneLists& Layout(const SuperZBuffer& buffer, CompositeMode mode,
                    std::span<const MaterialLook> looks, CompositeStats* stats = nullptr,
                    int threads = 1);

  // Layouts of the last buffer per mode, kept while its revision holds, redone only in the rows of
  // its sub-object updates and, in exact mode, recomposed only where a transparency changes.
  // CompositeParallel shares one among its workers; one that is shared is never changed in place.
  std::shared_ptr<LaneLists> layouts_[2];  // [exact, paper]
  std::vector<float> transparency_;        // the looks' transparencies, per material
  LaneLooks looks_;
};

Compositor::Compositor() : state_(std::make_unique<State>()) {}
Compositor::~Compositor() = default;
Compositor::Compositor(const Compositor& other) : state_(std::make_unique<State>(*other.state_)) {}
Compositor::Compositor(Compositor&&) noexcept = default;
Compositor& Compositor::operator=(const Compositor& other) {
  if (this != &other) *state_ = *other.state_;
  return *this;
}
Compositor& Compositor::operator=(Compositor&&) noexcept = default;

LaneLists& Compositor::State::Layout(const SuperZBuffer& buffer, CompositeMode mode,
                                     std::span<const MaterialLook> looks, CompositeStats* stats,
                                     int threads) {
  const bool exact = mode == CompositeMode::kExact;
  std::shared_ptr<LaneLists>& lanes = layouts_[exact ? 0 : 1];
  // Other workers may still read a shared layout (CompositeParallel): it is copied before it
  // changes, never changed in place.
  auto own = [&lanes]() -> LaneLists& {
    if (lanes.use_count() > 1) lanes = std::make_shared<LaneLists>(*lanes);
    return *lanes;
  };
  // The transparencies of the materials known so far (no more, so that Reserve can make room).
  auto take = [&](std::size_t n) {
    for (std::size_t m = transparency_.size(); m < std::min(n, looks.size()); ++m)
      transparency_.push_back(float(looks[m].transparency));
  };
  transparency_.clear();
  take(std::max<std::size_t>(buffer.material_rects.size(), lanes ? lanes->num_materials : 0));
  std::optional<PixelRect> changed;
  if (lanes && lanes->revision != 0 && lanes->width == buffer.width &&
      lanes->height == buffer.height)
    changed = buffer.ChangedSince(lanes->revision);
  int rows = 0;
  std::size_t composed = 0;
  if (!changed) {
    if (!lanes || lanes.use_count() > 1) lanes = std::make_shared<LaneLists>();
    LayOutLanes(buffer, mode, *lanes, transparency_);
    rows = buffer.height;
  } else if (lanes->revision != buffer.revision) {  // sub-object updates since: only their rows
    const int y0 = changed->empty() ? 0 : changed->y0, y1 = changed->empty() ? 0 : changed->y1;
    RelayOutRows(buffer, y0, y1, own());
    rows = y1 - y0;
  }
  if (exact) {
    composed = std::size_t(rows) * lanes->blocks_per_row;
    take(std::size_t(lanes->num_materials));  // materials beyond the buffer's rectangles
    if (!looks.empty() && ChangedTransparencies(*lanes, transparency_))
      composed += SetTransparencies(own(), transparency_, threads);
  }
  if (stats) {
    stats->laid_out_rows = rows;
    stats->composed_blocks = composed;
  }
  return *lanes;
}

const LaneLists& Compositor::exact_lanes() const {
  SUPERZ_CHECK(state_->layouts_[0] != nullptr, "Compositor: no exact-mode layout yet");
  return *state_->layouts_[0];
}

const LaneLooks& Compositor::lane_looks() const { return state_->looks_; }

void Compositor::LookSegments(const SuperZBuffer& buffer, std::span<const MaterialLook> looks,
                              int x, int y, std::vector<LookedSegment>& out,
                              std::span<const MomentWeights> weights) {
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
    // The colour per unit opacity at the look's transparency (as stored at t = 1).
    Eigen::Vector3d k;
    if (buffer.shade_moments && l.transparency < 1.0) {
      const MomentWeights w = m < weights.size() ? weights[m] : MomentWeightsAt(l.transparency);
      const ShadeMoment sm = buffer.MomentOf(i);
      k = ShadedColor(l, ShadeAt(buffer.shade_diffuse[i] / a0, sm.diffuse, w),
                      ShadeAt(buffer.shade_specular[i] / a0, sm.specular, w));
    } else {
      k = ShadedColor(l, buffer.shade_diffuse[i], buffer.shade_specular[i]) / a0;
    }
    LookedSegment s;
    s.z_front = buffer.z_front[i];
    s.z_back = buffer.z_back[i];
    s.tau = l.transparency * tau;
    s.r = float(k.x());
    s.g = float(k.y());
    s.b = float(k.z());
    out.push_back(s);
  }
}

void Compositor::Reserve(const SuperZBuffer& buffer, CompositeMode mode) {
  const int materials = state_->Layout(buffer, mode, {}).num_materials;
  state_->transparency_.reserve(std::max<std::size_t>(buffer.material_rects.size(), materials));
  state_->looks_.Set({}, mode, materials);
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
  ValidateLooks(looks);
  CompositeStats stats;
  const LaneLists& lanes = state_->Layout(buffer, settings.mode, looks, &stats);
  if (looks.size() < std::size_t(lanes.num_materials))
    throw InputError("compositor: got " + std::to_string(looks.size()) +
                     " material looks, the buffer has " + std::to_string(lanes.num_materials) +
                     " materials");
  state_->looks_.Set(looks, settings.mode, lanes.num_materials);

  stats.mode = settings.mode;
  stats.tidied_buffer = stats.laid_out_rows > 0 && settings.mode == CompositeMode::kExact;
  stats.rect = rect.Intersect(PixelRect::Full(buffer.width, buffer.height));
  for (int y = stats.rect.y0; y < stats.rect.y1; ++y) {
    const std::size_t row = std::size_t(y) * buffer.width;
    const std::size_t p0 = row + stats.rect.x0, p1 = row + stats.rect.x1;
    stats.segments += buffer.offset[p1] - buffer.offset[p0];
    if (settings.mode == CompositeMode::kExact)
      stats.pieces += lanes.pixel_offset[p1] - lanes.pixel_offset[p0];
  }
  // Rounded down so that et > 0 never stops at T = 1 (nothing composited yet).
  const float t_stop = std::min(float(1.0 - et), et > 0.0 ? std::nextafter(1.0f, 0.0f) : 1.0f);
  stats.tidied_pixels =
      CompositeLanes(lanes, state_->looks_, stats.rect, settings.background, t_stop, image);
  return stats;
}

CompositeStats Compositor::Composite(const SuperZBuffer& buffer,
                                     std::span<const MaterialLook> looks,
                                     const RenderSettings& settings, Image& image) {
  return Composite(buffer, looks, settings, PixelRect::Full(buffer.width, buffer.height), image);
}

CompositeStats CompositeParallel(const SuperZBuffer& buffer, std::span<const MaterialLook> looks,
                                 const RenderSettings& settings, PixelRect rect, Image& image,
                                 std::span<Compositor> workers, std::size_t min_items_per_worker) {
  if (workers.empty()) throw InputError("compositor: CompositeParallel needs at least one worker");
  if (image.width == 0 && image.height == 0 && image.rgba.empty())
    image = Image(buffer.width, buffer.height);
  rect = rect.Intersect(PixelRect::Full(buffer.width, buffer.height));
  WorkerPool& pool = WorkerPool::Shared();
  int n = std::max(1, std::min({int(workers.size()), rect.height(), pool.size()}));
  // The others let go of the first one's layout, so that it changes in place; for a buffer of
  // revision 0, which each worker lays out for itself, of every layout they may share.
  const int m = settings.mode == CompositeMode::kExact ? 0 : 1;
  for (std::size_t i = 1; i < workers.size(); ++i)
    if (buffer.revision == 0 || workers[i].state_->layouts_[m] == workers[0].state_->layouts_[m])
      workers[i].state_->layouts_[m].reset();
  CompositeStats first;        // what the first worker made for all of them
  if (buffer.revision != 0) {  // laid out and composed once, then shared: the workers only read it
    ValidateLooks(looks);
    const LaneLists& lanes = workers[0].state_->Layout(buffer, settings.mode, looks, &first, n);
    // A worker is worth its start only with enough items of the rectangle's block rows.
    std::size_t items = 0;
    for (int y = rect.y0; y < rect.y1; ++y) {
      const std::size_t row = std::size_t(y) * lanes.blocks_per_row;
      items += std::size_t(lanes.block_step[row + lanes.blocks_per_row] - lanes.block_step[row]) *
               LaneLists::kLanes;
    }
    if (min_items_per_worker > 0)
      n = int(std::clamp<std::size_t>(items / min_items_per_worker, 1, std::size_t(n)));
    for (int i = 1; i < n; ++i) workers[i].state_->layouts_[m] = workers[0].state_->layouts_[m];
  }
  std::vector<CompositeStats> stats(n);
  std::vector<std::exception_ptr> errors(n);
  auto band = [&](int i) {
    try {
      PixelRect r = rect;
      r.y0 = rect.y0 + int(long(rect.height()) * i / n);
      r.y1 = rect.y0 + int(long(rect.height()) * (i + 1) / n);
      stats[i] = workers[i].Composite(buffer, looks, settings, r, image);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  pool.Run(n, band);
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  CompositeStats total;
  total.mode = settings.mode;
  total.rect = rect;
  total.laid_out_rows = first.laid_out_rows;
  total.composed_blocks = first.composed_blocks;
  total.threads = n;
  for (const CompositeStats& s : stats) {
    total.segments += s.segments;
    total.pieces += s.pieces;
    total.tidied_pixels += s.tidied_pixels;
    total.laid_out_rows = std::max(total.laid_out_rows, s.laid_out_rows);
    total.composed_blocks += s.composed_blocks;
  }
  total.tidied_buffer = total.laid_out_rows > 0 && settings.mode == CompositeMode::kExact;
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
