#include "superz/render/merge.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "superz/base/check.h"
#include "superz/render/internal/lane_merge.h"

namespace superz {
namespace {

inline void Over(PixelRgba& acc, double a, double r, double g, double b) {
  const double w = 1.0 - acc.a;
  acc.r += w * r;
  acc.g += w * g;
  acc.b += w * b;
  acc.a += w * a;
}

}  // namespace

std::string MergeStats::ToString() const {
  return std::string("merge ") + superz::ToString(merge) + " (segments " + superz::ToString(mode) +
         ") " + rect.ToString() + ": " + std::to_string(pixels) + " pixels, " +
         std::to_string(segments) + " segments, " + std::to_string(fragments) + " fragments";
}

std::vector<float> PaperDepthPlanes(const SuperZBuffer& buffer) {
  std::vector<float> lo, hi;  // Min(s[k]), Max(s[k])
  for (std::size_t p = 0; p < buffer.num_pixels(); ++p) {
    const std::uint32_t b0 = buffer.offset[p], n = buffer.offset[p + 1] - b0;
    if (n > lo.size()) {
      lo.resize(n, std::numeric_limits<float>::infinity());
      hi.resize(n, -std::numeric_limits<float>::infinity());
    }
    for (std::uint32_t k = 0; k < n; ++k) {
      lo[k] = std::min(lo[k], buffer.z_front[b0 + k]);
      hi[k] = std::max(hi[k], buffer.z_front[b0 + k]);
    }
  }
  std::vector<float> z{0.0f, std::numeric_limits<float>::infinity()};
  z.insert(z.end(), lo.begin(), lo.end());
  z.insert(z.end(), hi.begin(), hi.end());
  std::sort(z.begin(), z.end());
  z.erase(std::unique(z.begin(), z.end()), z.end());
  // A segment may start before 0 only through rounding; keep 0 the first plane.
  while (z.size() > 1 && z[1] <= 0.0f) z.erase(z.begin() + 1);
  return z;
}

Merger::Merger(const SuperZBuffer& buffer, int max_fragments) {
  SetBuffer(buffer);
  fragments_.reserve(std::size_t(std::max(1, max_fragments)));
  scratch_.Reserve(looked_.capacity(), fragments_.capacity());
}

void Merger::SetBuffer(const SuperZBuffer& buffer) {
  SUPERZ_CHECK(buffer.offset.size() == buffer.num_pixels() + 1, "Merger: buffer offsets");
  planes_ = PaperDepthPlanes(buffer);
  std::size_t longest = 0;
  for (std::size_t p = 0; p < buffer.num_pixels(); ++p)
    longest = std::max<std::size_t>(longest, buffer.offset[p + 1] - buffer.offset[p]);
  looked_.reserve(longest);
  weights_.reserve(buffer.material_rects.size());
  scratch_.Reserve(longest, fragments_.capacity());
}

// Premultiplied colour and opacity of segment i after its material's look, as the compositor
// composites it in `mode` (exact mode's fast merge is on the lanes; this is the paper merge's).
PixelRgba Merger::SegmentRgba(const SuperZBuffer& buf, std::span<const MaterialLook> looks,
                              CompositeMode mode, std::uint32_t i) const {
  const std::uint16_t m = buf.material[i];
  const bool moment = buf.shade_moments && mode == CompositeMode::kExact;
  const Eigen::Vector4d c =
      LookedSegmentRgba(looks[m], mode, buf.tau[i], buf.shade_diffuse[i], buf.shade_specular[i],
                        buf.MomentOf(i), moment ? weights_[m] : MomentWeights{});
  return {c.x(), c.y(), c.z(), c.w()};
}

PixelRgba Merger::PaperPixel(const SuperZBuffer& buf, std::span<const MaterialLook> looks,
                             CompositeMode mode, std::size_t p, int nf, double et) {
  PixelRgba acc;
  std::uint32_t si = buf.offset[p];
  const std::uint32_t s_end = buf.offset[p + 1];
  int fi = 0;
  auto over_fragment = [&] {
    const Fragment& f = fragments_[std::size_t(fi++)];
    Over(acc, f.a, f.r, f.g, f.b);
  };
  while ((si < s_end || fi < nf) && acc.a < et) {
    const float next = std::min(
        si < s_end ? buf.z_front[si] : std::numeric_limits<float>::infinity(),
        fi < nf ? fragments_[std::size_t(fi)].depth : std::numeric_limits<float>::infinity());
    // Slab [z_p, z_p+1) holding `next`.
    const auto upper = std::upper_bound(planes_.begin(), planes_.end(), next);
    const float back = upper == planes_.end() ? std::numeric_limits<float>::infinity() : *upper;
    // The hull: the slab's first shown segment (hidden materials are not sent).
    std::uint32_t h = si;
    while (h < s_end && buf.z_front[h] < back && !(looks[buf.material[h]].transparency > 0)) ++h;
    const float hull = h < s_end && buf.z_front[h] < back ? buf.z_front[h] : back;
    // (b) geometry in front of the depth hull.
    while (fi < nf && fragments_[std::size_t(fi)].depth < hull) over_fragment();
    // (c) the slab's segment-pixels, each whole.
    for (; si < s_end && buf.z_front[si] < back; ++si) {
      if (!(looks[buf.material[si]].transparency > 0)) continue;
      const PixelRgba s = SegmentRgba(buf, looks, mode, si);
      Over(acc, s.a, s.r, s.g, s.b);
    }
    // (d) geometry behind the hull, in front of the back plane.
    while (fi < nf && fragments_[std::size_t(fi)].depth < back) over_fragment();
  }
  return acc;
}

std::size_t Merger::GatherFragments(const FragmentLayers& frags, int x, int y) {
  // Peeled layers are in depth order, and a pixel covered in a layer is in all before it.
  fragments_.clear();
  if (!frags.rect.Contains(x, y)) return 0;
  for (int l = 0; l < frags.layers; ++l) {
    const std::size_t q = frags.Index(l, x, y);
    const float d = frags.depth[q];
    if (!(d < FragmentLayers::kNone)) break;
    const float* c = &frags.rgba[4 * q];
    fragments_.push_back({d, c[0], c[1], c[2], c[3]});
  }
  return fragments_.size();
}

void Merger::MergeExactOnLanes(const SuperZBuffer& buffer, std::span<const MaterialLook> looks,
                               const RenderSettings& settings, const FragmentLayers& frags,
                               MergeStats& stats, Image& image) {
  compositor_.Composite(buffer, looks, settings, stats.rect, image);
  const LaneLists& lanes = compositor_.exact_lanes();
  const LaneLooks& lane_looks = compositor_.lane_looks();
  const double et = settings.early_termination;
  // The compositor's stopping point, so that both stop alike.
  const float t_stop = std::min(float(1.0 - et), et > 0.0 ? std::nextafter(1.0f, 0.0f) : 1.0f);
  const PixelRect r = frags.layers > 0 ? frags.rect.Intersect(stats.rect) : PixelRect{};
  for (int y = r.y0; y < r.y1; ++y) {
    const float* first_depth = &frags.depth[frags.Index(0, r.x0, y)];
    for (int x = r.x0; x < r.x1; ++x) {
      if (!(first_depth[x - r.x0] < FragmentLayers::kNone)) continue;  // composited already
      stats.fragments += GatherFragments(frags, x, y);
      float* out = image.pixel(x, y);
      if (MergeLanePixel(buffer, lanes, lane_looks, x, y, fragments_, settings.background, t_stop,
                         out))
        continue;
      Compositor::LookSegments(buffer, looks, x, y, looked_, weights_);
      const PixelRgba acc = CompositeExactPixel(looked_, fragments_, et, scratch_);
      const double w = 1.0 - acc.a;
      out[0] = float(acc.r + w * settings.background.x());
      out[1] = float(acc.g + w * settings.background.y());
      out[2] = float(acc.b + w * settings.background.z());
      out[3] = float(acc.a);
    }
  }
}

MergeStats Merger::Merge(const SuperZBuffer& buffer, std::span<const MaterialLook> looks,
                         const RenderSettings& settings, const FragmentLayers& frags,
                         PixelRect rect, Image& image) {
  if (image.width != buffer.width || image.height != buffer.height ||
      image.rgba.size() != buffer.num_pixels() * 4)
    throw InputError("merge: image is " + std::to_string(image.width) + "x" +
                     std::to_string(image.height) + ", the buffer " + std::to_string(buffer.width) +
                     "x" + std::to_string(buffer.height));
  const std::size_t n_materials = buffer.material_rects.size();
  if (looks.size() < n_materials)
    throw InputError("merge: " + std::to_string(looks.size()) + " material looks for a buffer of " +
                     std::to_string(n_materials) + " materials");
  ValidateLooks(looks);
  weights_.resize(looks.size());
  for (std::size_t m = 0; m < looks.size(); ++m)
    weights_[m] = MomentWeightsAt(looks[m].transparency);
  MergeStats stats;
  stats.merge = settings.merge;
  stats.mode = settings.mode;
  stats.rect = rect.Intersect(PixelRect::Full(buffer.width, buffer.height));
  stats.pixels = std::size_t(stats.rect.area());
  const double et = settings.early_termination;
  const std::size_t max_fragments = std::size_t(frags.layers);
  if (fragments_.capacity() < max_fragments) {
    fragments_.reserve(max_fragments);
    scratch_.Reserve(looked_.capacity(), max_fragments);
  }
  for (int y = stats.rect.y0; y < stats.rect.y1; ++y) {
    const std::size_t row = std::size_t(y) * buffer.width;
    stats.segments += buffer.offset[row + stats.rect.x1] - buffer.offset[row + stats.rect.x0];
  }
  if (settings.merge == MergeMethod::kExact && settings.mode == CompositeMode::kExact) {
    MergeExactOnLanes(buffer, looks, settings, frags, stats, image);
    return stats;
  }
  for (int y = stats.rect.y0; y < stats.rect.y1; ++y) {
    for (int x = stats.rect.x0; x < stats.rect.x1; ++x) {
      const std::size_t p = std::size_t(y) * buffer.width + x;
      stats.fragments += GatherFragments(frags, x, y);
      PixelRgba acc;
      if (settings.merge == MergeMethod::kPaper) {
        acc = PaperPixel(buffer, looks, settings.mode, p, int(fragments_.size()), et);
      } else {
        // Exact merge of paper-mode segments: the paper's transparency a → t·a as an optical
        // depth, colour k = c/a unchanged (exact mode's segments are merged above).
        looked_.clear();
        for (std::uint32_t i = buffer.offset[p]; i < buffer.offset[p + 1]; ++i) {
          const PixelRgba s = SegmentRgba(buffer, looks, CompositeMode::kPaper, i);
          if (!(s.a > 0)) continue;
          LookedSegment ls;
          ls.z_front = buffer.z_front[i];
          ls.z_back = buffer.z_back[i];
          ls.tau = s.a >= 1.0 ? std::numeric_limits<double>::infinity() : -std::log1p(-s.a);
          ls.r = float(s.r / s.a);
          ls.g = float(s.g / s.a);
          ls.b = float(s.b / s.a);
          looked_.push_back(ls);
        }
        acc = CompositeExactPixel(looked_, fragments_, et, scratch_);
      }
      float* out = image.pixel(x, y);
      const double w = 1.0 - acc.a;
      out[0] = float(acc.r + w * settings.background.x());
      out[1] = float(acc.g + w * settings.background.y());
      out[2] = float(acc.b + w * settings.background.z());
      out[3] = float(acc.a);
    }
  }
  return stats;
}

}  // namespace superz
