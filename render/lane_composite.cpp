#include "render/lane_composite.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>

#include "render/compositor.h"
#include "render/opacity_math.h"

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace superz {
namespace {

constexpr int kLanes = LaneLists::kLanes;
constexpr float kInfF = std::numeric_limits<float>::infinity();
using U16x8 = std::uint16_t __attribute__((vector_size(16)));
using U64x4 = std::uint64_t __attribute__((vector_size(32)));

// The state of eight pixels: colour and transmittance.
struct Lanes {
  Float8 r = {}, g = {}, b = {};
  Float8 T = Float8{} + 1.0f;
};

[[gnu::always_inline]] inline bool Any(Int8 mask) {
#if defined(__SSE2__)  // one movemask instead of a chain of scalar moves
  Int4 lo, hi;
  std::memcpy(&lo, &mask, sizeof lo);
  std::memcpy(&hi, reinterpret_cast<const char*>(&mask) + sizeof lo, sizeof hi);
  return _mm_movemask_ps(__m128(lo | hi)) != 0;
#else
  const U64x4 v = std::bit_cast<U64x4>(mask);
  return (v[0] | v[1] | v[2] | v[3]) != 0;
#endif
}

[[gnu::always_inline]] inline Float8 Select(Int8 mask, Float8 a, Float8 b) { return mask ? a : b; }
[[gnu::always_inline]] inline Float8 Zero(Int8 keep, Float8 a) {  // a where keep, 0 elsewhere
  return opacity_math::FromBits(opacity_math::Bits(a) & keep);
}

[[gnu::always_inline]] inline Float8 Table(const float* table, int k) {
  Float8 v;
  std::memcpy(&v, table + kLanes * k, sizeof v);
  return v;
}

// Lane k gets entry idx[k] of the tables (a permute a table of eight).
template <bool kOneTable>
[[gnu::always_inline]] inline Float8 Lookup(const float* table, int tables, Int8 idx) {
  Float8 v = __builtin_shuffle(Table(table, 0), idx);
  if constexpr (!kOneTable)
    for (int k = 1; k < tables; ++k)
      v = Select(idx >= kLanes * k, __builtin_shuffle(Table(table, k), idx), v);
  return v;
}

struct Step {  // one step's items, lane by lane
  Float8 value, diffuse, specular;
  Int8 material;
};

[[gnu::always_inline]] inline Step Load(const LaneLists& L, std::size_t item) {
  Step s;
  std::memcpy(&s.value, L.value.data() + item, sizeof s.value);
  std::memcpy(&s.diffuse, L.diffuse.data() + item, sizeof s.diffuse);
  std::memcpy(&s.specular, L.specular.data() + item, sizeof s.specular);
  U16x8 m;
  std::memcpy(&m, L.material.data() + item, sizeof m);
  // Zero extension as an interleave with zeros, which GCC makes one vpmovzxwd (a convertvector
  // becomes four instructions).
  static_assert(std::endian::native == std::endian::little);
  s.material = std::bit_cast<Int8>(
      __builtin_shufflevector(m, U16x8{}, 0, 8, 1, 8, 2, 8, 3, 8, 4, 8, 5, 8, 6, 8, 7, 8));
  return s;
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

// Exact mode where every material of the block is at t = 1: the pieces composed per group at
// layout (LaneLists::opacity) composite one at a time, C ← C + T·a·k, T ← T·(1 − a).
// kHidden: some materials of the block are at t = 0 and the others at 1, in a block without
// groups (whose composed opacities would count the hidden pieces): those pieces are skipped.
// `grouped` gets the lanes that reached a group (kGroups: the block has some).
template <bool kGroups, bool kHidden, bool kOneTable>
[[gnu::always_inline]] inline Lanes FullOpacityBlock(const LaneLists& L, const LaneLooks& looks,
                                                     std::size_t s0, std::size_t s1, float t_stop,
                                                     Int8& grouped) {
  static_assert(!(kGroups && kHidden));
  Lanes px;
  Int8 live = Int8{} - 1;
  for (std::size_t s = s0; s < s1; ++s) {
    const Step st = Load(L, s * kLanes);
    const Int8 idx = st.material & LaneLists::kMaterialMask;
    Float8 a, kr, kg, kb;
    std::memcpy(&a, L.opacity.data() + s * kLanes, sizeof a);
    ColorOf<kOneTable>(looks, st, idx, kr, kg, kb);
    if constexpr (kGroups) grouped |= ((st.material & LaneLists::kGroupContinues) != 0) & live;
    if constexpr (kHidden) {
      a = Zero(live & (Lookup<kOneTable>(looks.t.data(), looks.tables, idx) > 0.0f), a);
    } else {
      a = Zero(live, a);
    }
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

// Exact mode with any looks (DESIGN.md §5 on tidied pieces): a piece's τ' = t·τ,
// a' = 1 − e^(−τ'), colour a'·k. A group of coincident pieces composites as one piece of
// τ'_g = Σ τ'_j, so one exp a step serves every lane whether its group ends there or not; its
// colour is the τ'-weighted mean of the k's; pieces of infinite τ' (stored as −x) make it opaque
// with their x-weighted mean colour. kGroups and kInfinite say whether the block has such pieces,
// so that a block without them skips that work; in a block with groups, a step where no lane is in
// a group takes the single-piece path too, and a single-piece step whose materials are all at t = 1
// or hidden takes the pieces' opacities at t = 1 instead of the exp. `grouped` gets the lanes that
// reached a group.
template <bool kGroups, bool kInfinite, bool kOneTable>
[[gnu::always_inline]] inline Lanes ExactBlock(const LaneLists& L, const LaneLooks& looks,
                                               std::size_t s0, std::size_t s1, float t_stop,
                                               Int8& grouped) {
  Lanes px;
  Int8 live = Int8{} - 1;
  Int8 open = {};  // lanes inside a group: their previous piece continues it
  Float8 sw = {}, wr = {}, wg = {}, wb = {};  // the open group: Σ τ' and Σ τ'·k
  Float8 iw = {}, ir = {}, ig = {}, ib = {};  // its pieces of infinite τ'
  for (std::size_t s = s0; s < s1; ++s) {
    const Step st = Load(L, s * kLanes);
    const Int8 idx = kGroups ? st.material & LaneLists::kMaterialMask : st.material;
    const Float8 t = Lookup<kOneTable>(looks.t.data(), looks.tables, idx);
    Float8 x = t * st.value;
    Int8 infinite = {};
    if constexpr (kInfinite) {
      infinite = st.value < 0.0f;
      x = Select(infinite, Zero(t > 0.0f, Float8{} + kInfF), x);
    }
    Float8 kr, kg, kb;
    ColorOf<kOneTable>(looks, st, idx, kr, kg, kb);
    const Int8 continues = kGroups ? (st.material & LaneLists::kGroupContinues) != 0 : Int8{};
    Float8 a, e;
    if (!kGroups || !Any(continues | open)) {  // every lane composites a single piece
      const Int8 visible = t > 0.0f;
      if (looks.any_partial && Any(visible & (t < 1.0f))) {
        OpacityTransmittance(x, a, e);
      } else {  // a single piece's opacity at t = 1 is its own
        std::memcpy(&a, L.opacity.data() + s * kLanes, sizeof a);
        e = 1.0f - a;
      }
      a = Zero(live & visible, a);
      e = Select(live & visible, e, Float8{} + 1.0f);
      const Float8 f = px.T * a;
      px.r += f * kr;
      px.g += f * kg;
      px.b += f * kb;
      px.T *= e;
    } else {  // the open groups gather their pieces' τ' and τ'-weighted colours
      open = continues;
      Float8 w = x;
      if constexpr (kInfinite) {
        w = Zero(~infinite, x);
        const Float8 wi = Zero(infinite & (t > 0.0f), -st.value);
        iw += wi;
        ir += wi * kr;
        ig += wi * kg;
        ib += wi * kb;
      }
      sw += w;
      wr += w * kr;
      wg += w * kg;
      wb += w * kb;
      grouped |= continues & live;
      // Lanes whose group ends here (a single piece is a group of one) add it; the others add
      // zero and keep T.
      const Int8 ends = ~continues & live;
      OpacityTransmittance(sw, a, e);
      const Float8 f = Zero(ends & (sw > 0.0f), px.T * (a / sw));
      Float8 T = Select(ends, px.T * e, px.T);
      if constexpr (kInfinite) {
        const Int8 opaque = ends & (iw > 0.0f);
        const Float8 fi = Zero(opaque, px.T / iw);
        px.r += Select(opaque, fi * ir, f * wr);
        px.g += Select(opaque, fi * ig, f * wg);
        px.b += Select(opaque, fi * ib, f * wb);
        T = Zero(~opaque, T);
        iw = Zero(continues, iw);
        ir = Zero(continues, ir);
        ig = Zero(continues, ig);
        ib = Zero(continues, ib);
      } else {
        px.r += f * wr;
        px.g += f * wg;
        px.b += f * wb;
      }
      px.T = T;
      sw = Zero(continues, sw);
      wr = Zero(continues, wr);
      wg = Zero(continues, wg);
      wb = Zero(continues, wb);
    }
    live = px.T > t_stop;
    if (!Any(live)) break;
  }
  return px;
}

// Paper mode (Eqs. 9-11): segments in z_front order, a → t·a and c → t·c (the tables hold t·c).
template <bool kOneTable>
[[gnu::always_inline]] inline Lanes PaperBlock(const LaneLists& L, const LaneLooks& looks,
                                               std::size_t s0, std::size_t s1, float t_stop) {
  Lanes px;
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
[[gnu::always_inline]] inline BlockPixels Over(const Lanes& px, const Float8 bg[3]) {
  const Float8 R = px.r + px.T * bg[0], G = px.g + px.T * bg[1], B = px.b + px.T * bg[2];
  const Float8 A = 1.0f - px.T;
  const Int8 lo_pairs = {0, 8, 1, 9, 4, 12, 5, 13}, hi_pairs = {2, 10, 3, 11, 6, 14, 7, 15};
  const Float8 rg0 = __builtin_shuffle(R, G, lo_pairs), rg1 = __builtin_shuffle(R, G, hi_pairs);
  const Float8 ba0 = __builtin_shuffle(B, A, lo_pairs), ba1 = __builtin_shuffle(B, A, hi_pairs);
  const Int8 lo_quads = {0, 1, 8, 9, 4, 5, 12, 13}, hi_quads = {2, 3, 10, 11, 6, 7, 14, 15};
  const Float8 p04 = __builtin_shuffle(rg0, ba0, lo_quads);
  const Float8 p15 = __builtin_shuffle(rg0, ba0, hi_quads);
  const Float8 p26 = __builtin_shuffle(rg1, ba1, lo_quads);
  const Float8 p37 = __builtin_shuffle(rg1, ba1, hi_quads);
  const Int8 low = {0, 1, 2, 3, 8, 9, 10, 11}, high = {4, 5, 6, 7, 12, 13, 14, 15};
  return {{__builtin_shuffle(p04, p15, low), __builtin_shuffle(p26, p37, low),
           __builtin_shuffle(p04, p15, high), __builtin_shuffle(p26, p37, high)}};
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
  const BlockPixels empty = Over(Lanes{}, bg);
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
        Lanes px;
        const std::uint64_t materials = L.block_materials[b];
        const bool groups = L.block_kind[b] & LaneLists::kHasGroups;
        if (!(materials & looks.not_full)) {
          px = groups
                   ? FullOpacityBlock<true, false, kOneTable>(L, looks, s0, s1, t_stop, grouped)
                   : FullOpacityBlock<false, false, kOneTable>(L, looks, s0, s1, t_stop, grouped);
        } else if (!groups && !(materials & looks.partial)) {
          px = FullOpacityBlock<false, true, kOneTable>(L, looks, s0, s1, t_stop, grouped);
        } else {
          switch (L.block_kind[b]) {
            case 0:
              px = ExactBlock<false, false, kOneTable>(L, looks, s0, s1, t_stop, grouped);
              break;
            case LaneLists::kHasGroups:
              px = ExactBlock<true, false, kOneTable>(L, looks, s0, s1, t_stop, grouped);
              break;
            case LaneLists::kHasInfinite:
              px = ExactBlock<false, true, kOneTable>(L, looks, s0, s1, t_stop, grouped);
              break;
            default:
              px = ExactBlock<true, true, kOneTable>(L, looks, s0, s1, t_stop, grouped);
              break;
          }
        }
        Store<kStream>(Over(px, bg), out, lo, hi);
        grouped_pixels += CountLanes(grouped, lo, hi);
      } else {
        Store<kStream>(Over(PaperBlock<kOneTable>(L, looks, s0, s1, t_stop), bg), out, lo, hi);
      }
    }
  }
  return grouped_pixels;
}

// x86-64-v3 is AVX2 with FMA; this file is compiled with -ffp-contract=fast, so that clone fuses
// its multiply-adds (a fifth fewer instructions in the exact kernel at partial t).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SUPERZ_AVX2_CLONE __attribute__((target_clones("arch=x86-64-v3", "default")))
#elif defined(__x86_64__) && defined(__clang__)
#define SUPERZ_AVX2_CLONE __attribute__((target_clones("avx2", "default")))
#else
#define SUPERZ_AVX2_CLONE
#endif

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
  not_full = 0;
  partial = 0;
  any_partial = false;
  for (int i = 0; i < num_materials && i < int(looks.size()); ++i) {
    const MaterialLook& l = looks[i];
    const float ti = float(l.transparency), scale = paper ? ti : 1.0f;
    t[i] = ti;
    if (ti != 1.0f) not_full |= LaneLists::MaterialBit(i);
    if (ti > 0.0f && ti < 1.0f) partial |= LaneLists::MaterialBit(i);
    red[i] = scale * l.color.x();
    green[i] = scale * l.color.y();
    blue[i] = scale * l.color.z();
    spec_red[i] = scale * l.specular_color.x();
    spec_green[i] = scale * l.specular_color.y();
    spec_blue[i] = scale * l.specular_color.z();
  }
  for (int i = int(looks.size()); i < num_materials; ++i) not_full |= LaneLists::MaterialBit(i);
  any_partial = partial != 0;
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
