#include "superz/render/internal/lane_composite.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "superz/render/internal/lane_vector.h"
#include "superz/render/internal/opacity_math.h"
#include "superz/render/material_look.h"

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace superz {
namespace {

using namespace lane_vector;

// The state of eight pixels: colour and transmittance.
struct BlockAccum {
  Float8 r = {}, g = {}, b = {};
  Float8 T = Float8{} + 1.0f;
};

struct Step {  // one step's items, lane by lane
  Float8 value, diffuse, specular;
  Int8 material;
};

[[gnu::always_inline]] inline Step Load(const LaneLists& L, std::size_t item) {
  return {LoadFloats(L.value.data() + item), LoadFloats(L.diffuse.data() + item),
          LoadFloats(L.specular.data() + item), LoadMaterials(L.material.data() + item)};
}

// The colour of a step's items (exact: per unit opacity; paper: premultiplied, times t).
template <bool kOneTable>
[[gnu::always_inline]] inline void ColorOf(const LaneLooks& looks, const Step& s, Int8 idx,
                                           Float8& r, Float8& g, Float8& b) {
  const float *lr = looks.red.data(), *lg = looks.green.data(), *lb = looks.blue.data();
  const float *sr = looks.spec_red.data(), *sg = looks.spec_green.data(),
              *sb = looks.spec_blue.data();
  const int n = looks.tables;
  r = Lookup<kOneTable>(lr, n, idx) * s.diffuse + Lookup<kOneTable>(sr, n, idx) * s.specular;
  g = Lookup<kOneTable>(lg, n, idx) * s.diffuse + Lookup<kOneTable>(sg, n, idx) * s.specular;
  b = Lookup<kOneTable>(lb, n, idx) * s.diffuse + Lookup<kOneTable>(sb, n, idx) * s.specular;
}

// Exact mode (DESIGN.md §5 on tidied pieces): the pieces' opacities composed per group at the
// looks' transparencies (LaneLists::opacity) composite one at a time, C ← C + T·a'·k,
// T ← T·(1 − a'). `grouped` gets the lanes that reached a group (kGroups: the block has some).
template <bool kGroups, bool kOneTable>
[[gnu::always_inline]] inline BlockAccum ExactBlock(const LaneLists& L, const LaneLooks& looks,
                                                    std::size_t s0, std::size_t s1, float t_stop,
                                                    Int8& grouped) {
  BlockAccum px;
  Int8 live = Int8{} - 1;
  for (std::size_t s = s0; s < s1; ++s) {
    const Step st = Load(L, s * kLanes);
    const Int8 idx = st.material & LaneLists::kMaterialMask;
    Float8 kr, kg, kb;
    ColorOf<kOneTable>(looks, st, idx, kr, kg, kb);
    if constexpr (kGroups) grouped |= ((st.material & LaneLists::kGroupContinues) != 0) & live;
    const Float8 a = Zero(live, LoadFloats(L.opacity.data() + s * kLanes));
    const Float8 f = px.T * a;
    px.r += f * kr;
    px.g += f * kg;
    px.b += f * kb;
    px.T *= 1.0f - a;
    live = px.T > t_stop;
    if (!Any(live)) break;
  }
  return px;
}

// Paper mode (Eqs. 9-11): segments in z_front order, a → t·a and c → t·c (the tables hold t·c).
template <bool kOneTable>
[[gnu::always_inline]] inline BlockAccum PaperBlock(const LaneLists& L, const LaneLooks& looks,
                                                    std::size_t s0, std::size_t s1, float t_stop) {
  BlockAccum px;
  Int8 live = Int8{} - 1;
  for (std::size_t s = s0; s < s1; ++s) {
    const Step st = Load(L, s * kLanes);
    const Float8 t = Lookup<kOneTable>(looks.t.data(), looks.tables, st.material);
    Float8 cr, cg, cb;
    ColorOf<kOneTable>(looks, st, st.material, cr, cg, cb);
    const Float8 f = Zero(live, px.T);
    px.r += f * cr;
    px.g += f * cg;
    px.b += f * cb;
    px.T *= 1.0f - Zero(live, t * st.value);
    live = px.T > t_stop;
    if (!Any(live)) break;
  }
  return px;
}

// A block's eight RGBA pixels, in memory order, as four vectors of two pixels.
struct BlockPixels {
  Float8 v[4];
};

// The lanes' colour over the background: rgb = C + T·bg, alpha = 1 − T, transposed from one
// channel a vector to one pixel each four lanes.
[[gnu::always_inline]] inline BlockPixels Over(const BlockAccum& px, const Float8 bg[3]) {
  const Float8 R = px.r + px.T * bg[0], G = px.g + px.T * bg[1], B = px.b + px.T * bg[2];
  const Float8 A = 1.0f - px.T;
  // Constant lane indices (both GCC and Clang): 0..7 the first vector, 8..15 the second.
  const Float8 rg0 = __builtin_shufflevector(R, G, 0, 8, 1, 9, 4, 12, 5, 13);
  const Float8 rg1 = __builtin_shufflevector(R, G, 2, 10, 3, 11, 6, 14, 7, 15);
  const Float8 ba0 = __builtin_shufflevector(B, A, 0, 8, 1, 9, 4, 12, 5, 13);
  const Float8 ba1 = __builtin_shufflevector(B, A, 2, 10, 3, 11, 6, 14, 7, 15);
  const Float8 p04 = __builtin_shufflevector(rg0, ba0, 0, 1, 8, 9, 4, 5, 12, 13);
  const Float8 p15 = __builtin_shufflevector(rg0, ba0, 2, 3, 10, 11, 6, 7, 14, 15);
  const Float8 p26 = __builtin_shufflevector(rg1, ba1, 0, 1, 8, 9, 4, 5, 12, 13);
  const Float8 p37 = __builtin_shufflevector(rg1, ba1, 2, 3, 10, 11, 6, 7, 14, 15);
  return {{__builtin_shufflevector(p04, p15, 0, 1, 2, 3, 8, 9, 10, 11),
           __builtin_shufflevector(p26, p37, 0, 1, 2, 3, 8, 9, 10, 11),
           __builtin_shufflevector(p04, p15, 4, 5, 6, 7, 12, 13, 14, 15),
           __builtin_shufflevector(p26, p37, 4, 5, 6, 7, 12, 13, 14, 15)}};
}

// A whole block with stores that bypass the cache (where the target has them): for images larger
// than the caches, which the store would otherwise first read in.
[[gnu::always_inline]] inline void StoreStreaming(const BlockPixels& p, float* out) {
#if defined(__SSE2__)
  for (int k = 0; k < 4; ++k) {
    Float4 lo, hi;
    std::memcpy(&lo, reinterpret_cast<const float*>(&p.v[k]), sizeof lo);
    std::memcpy(&hi, reinterpret_cast<const float*>(&p.v[k]) + 4, sizeof hi);
    _mm_stream_ps(out + 8 * k, __m128(lo));
    _mm_stream_ps(out + 8 * k + 4, __m128(hi));
  }
#else
  std::memcpy(out, p.v, sizeof p.v);
#endif
}

// Pixels [lo, hi) of a block from `out` on (out points at the block's first pixel).
template <bool kStream>
[[gnu::always_inline]] inline void Store(const BlockPixels& p, float* out, int lo, int hi) {
  if (kStream && lo == 0 && hi == kLanes) {
    StoreStreaming(p, out);
  } else if (lo == 0 && hi == kLanes) {
    std::memcpy(out, p.v, sizeof p.v);
  } else {
    std::memcpy(out + 4 * lo, reinterpret_cast<const float*>(p.v) + 4 * lo,
                std::size_t(hi - lo) * 4 * sizeof(float));
  }
}

// How many of lanes [lo, hi) are set in `mask`.
[[gnu::always_inline]] inline int CountLanes(Int8 mask, int lo, int hi) {
  const Int8 lane = {0, 1, 2, 3, 4, 5, 6, 7};
  const Int8 in = mask & (lane >= lo) & (lane < hi);
  int n = 0;
  for (int k = 0; k < kLanes; ++k) n -= in[k];
  return n;
}

template <bool kExact, bool kOneTable, bool kStream>
[[gnu::always_inline]] inline std::size_t Rows(const LaneLists& L, const LaneLooks& looks,
                                               PixelRect rect, const Float8 bg[3], float t_stop,
                                               Image& image) {
  std::size_t grouped_pixels = 0;
  const BlockPixels empty = Over(BlockAccum{}, bg);
  for (int y = rect.y0; y < rect.y1; ++y) {
    const std::size_t row = std::size_t(y) * L.blocks_per_row;
    for (int bx = rect.x0 / kLanes; bx * kLanes < rect.x1; ++bx) {
      const int x0 = bx * kLanes;
      const int lo = std::max(rect.x0 - x0, 0), hi = std::min(rect.x1 - x0, kLanes);
      float* out = image.pixel(x0, y);
      const std::size_t b = row + bx, s0 = L.block_step[b], s1 = L.block_step[b + 1];
      if (s0 == s1) {
        Store<kStream>(empty, out, lo, hi);
        continue;
      }
      if constexpr (kExact) {
        Int8 grouped = {};
        const BlockAccum px = L.block_kind[b] & LaneLists::kHasGroups
                                  ? ExactBlock<true, kOneTable>(L, looks, s0, s1, t_stop, grouped)
                                  : ExactBlock<false, kOneTable>(L, looks, s0, s1, t_stop, grouped);
        Store<kStream>(Over(px, bg), out, lo, hi);
        grouped_pixels += CountLanes(grouped, lo, hi);
      } else {
        Store<kStream>(Over(PaperBlock<kOneTable>(L, looks, s0, s1, t_stop), bg), out, lo, hi);
      }
    }
  }
  return grouped_pixels;
}

// Rectangles beyond this many bytes of pixels are written with streaming stores: more than half a
// core's L2 (1 MiB on the machines measured), so a full re-composite of a 256² image or more, but
// never the probe's rectangle of a frame.
constexpr std::size_t kStreamBytes = std::size_t(512) << 10;

template <bool kExact>
[[gnu::always_inline]] inline std::size_t AnyRows(const LaneLists& L, const LaneLooks& looks,
                                                  PixelRect rect, const Float8* bg, float t_stop,
                                                  Image& image) {
  const bool one = looks.tables == 1;
  if (std::size_t(rect.area()) * 4 * sizeof(float) > kStreamBytes) {
    const std::size_t n = one ? Rows<kExact, true, true>(L, looks, rect, bg, t_stop, image)
                              : Rows<kExact, false, true>(L, looks, rect, bg, t_stop, image);
#if defined(__SSE2__)
    _mm_sfence();  // streaming stores are weakly ordered: done before the caller reads the image
#endif
    return n;
  }
  return one ? Rows<kExact, true, false>(L, looks, rect, bg, t_stop, image)
             : Rows<kExact, false, false>(L, looks, rect, bg, t_stop, image);
}

SUPERZ_AVX2_CLONE std::size_t ExactRows(const LaneLists& L, const LaneLooks& looks, PixelRect rect,
                                        const Float8* bg, float t_stop, Image& image) {
  return AnyRows<true>(L, looks, rect, bg, t_stop, image);
}

SUPERZ_AVX2_CLONE std::size_t PaperRows(const LaneLists& L, const LaneLooks& looks, PixelRect rect,
                                        const Float8* bg, float t_stop, Image& image) {
  return AnyRows<false>(L, looks, rect, bg, t_stop, image);
}

}  // namespace

void LaneLooks::Set(std::span<const MaterialLook> looks, CompositeMode m, int num_materials) {
  mode = m;
  tables = std::max(1, (num_materials + kLanes - 1) / kLanes);
  for (std::vector<float>* v : {&t, &red, &green, &blue, &spec_red, &spec_green, &spec_blue})
    v->assign(std::size_t(tables) * kLanes, 0.0f);
  const bool paper = m == CompositeMode::kPaper;
  for (int i = 0; i < num_materials && i < int(looks.size()); ++i) {
    const MaterialLook& l = looks[i];
    const float ti = float(l.transparency), scale = paper ? ti : 1.0f;
    t[i] = ti;
    red[i] = scale * l.color.x();
    green[i] = scale * l.color.y();
    blue[i] = scale * l.color.z();
    spec_red[i] = scale * l.specular_color.x();
    spec_green[i] = scale * l.specular_color.y();
    spec_blue[i] = scale * l.specular_color.z();
  }
}

std::size_t CompositeLanes(const LaneLists& lanes, const LaneLooks& looks, PixelRect rect,
                           const Eigen::Vector3f& background, float t_stop, Image& image) {
  rect = rect.Intersect(PixelRect::Full(lanes.width, lanes.height));
  const Float8 bg[3] = {Float8{} + background.x(), Float8{} + background.y(),
                        Float8{} + background.z()};
  return lanes.mode == CompositeMode::kExact ? ExactRows(lanes, looks, rect, bg, t_stop, image)
                                             : PaperRows(lanes, looks, rect, bg, t_stop, image);
}

}  // namespace superz
