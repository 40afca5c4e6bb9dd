#include "superz/render/internal/lane_lists.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "superz/base/check.h"
#include "superz/render/internal/csr_splice.h"
#include "superz/render/internal/lane_opacities.h"
#include "superz/render/internal/lane_shades.h"
#include "superz/render/internal/opacity_math.h"

namespace superz {
namespace {

constexpr int kLanes = LaneLists::kLanes;
// Rows tidied at a time in exact mode: enough to amortise the call, few enough to stay small.
constexpr int kTidyBand = 8;

// One row's lists, as CSR ranges `offset[x]..offset[x + 1]` into the item arrays.
struct RowLists {
  const std::uint32_t* offset;  // (width + 1)
  const float* value;
  const float* diffuse;
  const float* specular;
  const std::uint16_t* material;
  const ShadeMoment* moment = nullptr;  // exact mode with moments
};

// Subnormal inputs make every vector operation on them take a slow microcode path (steep specular
// highlights give shades of 1e-40); what they would add is below float's smallest normal number.
inline float FlushSubnormal(float v) {
  return std::fabs(v) < std::numeric_limits<float>::min() ? 0.0f : v;
}
inline std::uint16_t FlushSubnormal(std::uint16_t m) { return m; }  // a material index

void AppendRow(const RowLists& row, bool exact, LaneLists& out) {
  for (int x0 = 0; x0 < out.width; x0 += kLanes) {
    const int n = std::min(kLanes, out.width - x0);
    std::uint32_t steps = 0;
    for (int k = 0; k < n; ++k) {
      const std::uint32_t count = row.offset[x0 + k + 1] - row.offset[x0 + k];
      steps = std::max(steps, count);
      if (count > std::numeric_limits<std::uint32_t>::max() - out.pixel_offset.back())
        throw InputError("lane layout: more than 2^32 items; raise delta or lower the image size");
      out.pixel_offset.push_back(out.pixel_offset.back() + count);
    }
    const std::uint32_t first = out.block_step.back();
    if (steps > std::numeric_limits<std::uint32_t>::max() - first)
      throw InputError("lane layout: more than 2^32 steps; raise delta or lower the image size");
    // Padding items are all zero: no optical depth, no opacity, no colour.
    const std::size_t base = std::size_t(first) * kLanes,
                      items = base + std::size_t(steps) * kLanes;
    ForEachItemField([items](auto& array) { array.resize(items, 0); }, out);
    if (exact) out.opacity.resize(items, 0.0f);
    if (row.moment) {
      out.diffuse_1.resize(items, 0.0f);
      out.specular_1.resize(items, 0.0f);
      out.moment.resize(items, ShadeMoment{});
    }
    std::uint8_t kind = 0;
    std::uint64_t materials = 0;
    for (int k = 0; k < n; ++k) {
      std::size_t dst = base + k;
      for (std::uint32_t i = row.offset[x0 + k]; i < row.offset[x0 + k + 1]; ++i, dst += kLanes) {
        ForEachItemField([&](auto& to, const auto* from) { to[dst] = FlushSubnormal(from[i]); },
                         out, row);
        if (row.moment) {
          out.diffuse_1[dst] = out.diffuse[dst];
          out.specular_1[dst] = out.specular[dst];
          out.moment[dst] = row.moment[i];
        }
        materials |= LaneLists::MaterialBit(row.material[i] & LaneLists::kMaterialMask);
        if (exact && (row.material[i] & LaneLists::kGroupContinues)) kind |= LaneLists::kHasGroups;
        if (exact && row.value[i] < 0.0f) kind |= LaneLists::kHasInfinite;
      }
    }
    out.block_kind.push_back(kind);
    out.block_materials.push_back(materials);
    out.block_step.push_back(first + steps);
  }
}

// Paper mode composites opacities: 1 − e^(−τ) in place, for the items from `first` on.
void TauToOpacity(std::vector<float>& value, std::size_t first) {
  Opacities(value.data() + first, value.size() - first, value.data() + first);
  for (std::size_t i = first; i < value.size(); ++i) value[i] = FlushSubnormal(value[i]);
}

// `out`'s header for `buffer` and `mode` (exact: opacities at `transparency`), its arrays emptied
// (their capacity kept) for `rows` rows.
void Begin(const SuperZBuffer& buffer, CompositeMode mode, int rows,
           std::span<const float> transparency, LaneLists& out) {
  out.revision = 0;  // until complete: a throw below must not leave a valid-looking cache
  if (buffer.offset.size() != buffer.num_pixels() + 1)
    throw InputError("lane layout: buffer offsets hold " + std::to_string(buffer.offset.size()) +
                     " entries, expected " + std::to_string(buffer.num_pixels() + 1));
  out.mode = mode;
  out.width = buffer.width;
  out.height = buffer.height;
  out.blocks_per_row = (buffer.width + kLanes - 1) / kLanes;
  out.overlapping_pixels = 0;
  int largest = int(buffer.material_rects.size()) - 1;
  for (std::uint16_t m : buffer.material) largest = std::max(largest, int(m));
  out.num_materials = largest + 1;
  CheckTransparencies(transparency);
  out.opacity_t.clear();
  if (mode == CompositeMode::kExact)
    for (int m = 0; m < out.num_materials; ++m)
      out.opacity_t.push_back(m < int(transparency.size()) ? transparency[m] : 1.0f);
  const std::size_t blocks = std::size_t(out.blocks_per_row) * rows;
  out.pixel_offset.assign(1, 0);
  out.pixel_offset.reserve(std::size_t(buffer.width) * rows + 1);
  out.block_step.assign(1, 0);
  out.block_step.reserve(blocks + 1);
  out.block_kind.clear();
  out.block_kind.reserve(blocks);
  out.block_materials.clear();
  out.block_materials.reserve(blocks);
  ForEachItemField([](auto& array) { array.clear(); }, out);
  out.opacity.clear();
  out.shade_moments = mode == CompositeMode::kExact && buffer.shade_moments;
  out.diffuse_1.clear();
  out.specular_1.clear();
  out.moment.clear();
}

// Appends rows [y0, y1) of `buffer` (exact mode tidies them a band at a time).
void AppendRows(const SuperZBuffer& buffer, int y0, int y1, LaneLists& out) {
  if (out.mode == CompositeMode::kExact) {
    TidyLists tidy;
    for (int b0 = y0; b0 < y1; b0 += kTidyBand) {
      const int b1 = std::min(y1, b0 + kTidyBand);
      TidyRows(buffer, b0, b1, tidy);
      out.overlapping_pixels += tidy.overlapping_pixels;
      const std::size_t first_block = out.block_kind.size();
      for (int y = b0; y < b1; ++y)
        AppendRow({tidy.offset.data() + std::size_t(y - b0) * buffer.width, tidy.tau.data(),
                   tidy.diffuse.data(), tidy.specular.data(), tidy.material.data(),
                   out.shade_moments ? tidy.moment.data() : nullptr},
                  true, out);
      // While the band is in cache.
      ComposeOpacities(out, first_block, out.block_kind.size());
      ComposeShades(out, first_block, out.block_kind.size());
    }
  } else {
    const std::size_t first = out.value.size();
    for (int y = y0; y < y1; ++y)
      AppendRow({buffer.offset.data() + std::size_t(y) * buffer.width, buffer.tau.data(),
                 buffer.shade_diffuse.data(), buffer.shade_specular.data(), buffer.material.data()},
                false, out);
    TauToOpacity(out.value, first);
  }
}

// Pixels of rows [y0, y1) of `lanes` that hold a group of two or more pieces.
std::size_t OverlappingPixels(const LaneLists& lanes, int y0, int y1) {
  std::size_t n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < lanes.width; ++x) {
      const std::size_t p = std::size_t(y) * lanes.width + x,
                        b = std::size_t(y) * lanes.blocks_per_row + x / kLanes;
      const std::size_t count = lanes.pixel_offset[p + 1] - lanes.pixel_offset[p];
      std::size_t item = std::size_t(lanes.block_step[b]) * kLanes + x % kLanes;
      bool group = false;
      for (std::size_t i = 0; i < count && !group; ++i, item += kLanes)
        group = lanes.material[item] & LaneLists::kGroupContinues;
      n += group;
    }
  return n;
}

}  // namespace

std::size_t LaneLists::bytes() const {
  return pixel_offset.size() * sizeof(std::uint32_t) + block_step.size() * sizeof(std::uint32_t) +
         block_kind.size() + block_materials.size() * sizeof(std::uint64_t) +
         value.size() * (3 * sizeof(float) + sizeof(std::uint16_t)) +
         opacity.size() * sizeof(float) + (diffuse_1.size() + specular_1.size()) * sizeof(float) +
         moment.size() * sizeof(ShadeMoment);
}

void LayOutLanes(const SuperZBuffer& buffer, CompositeMode mode, LaneLists& out,
                 std::span<const float> transparency) {
  Begin(buffer, mode, buffer.height, transparency, out);
  const std::size_t guess = buffer.num_segments() + buffer.num_segments() / 4;
  ForEachItemField([guess](auto& array) { array.reserve(guess); }, out);
  AppendRows(buffer, 0, buffer.height, out);
  out.revision = buffer.revision;
}

void RelayOutRows(const SuperZBuffer& buffer, int y0, int y1, LaneLists& lanes) {
  if (lanes.revision == 0 || lanes.width != buffer.width || lanes.height != buffer.height)
    throw InputError("lane layout: can only redo rows of a complete layout of a " +
                     std::to_string(buffer.width) + "x" + std::to_string(buffer.height) +
                     " buffer, got one of " + std::to_string(lanes.width) + "x" +
                     std::to_string(lanes.height) + (lanes.revision == 0 ? " (incomplete)" : ""));
  if (!(0 <= y0 && y0 <= y1 && y1 <= buffer.height))
    throw InputError("lane layout: rows [" + std::to_string(y0) + ", " + std::to_string(y1) +
                     ") are outside [0, " + std::to_string(buffer.height) + "]");
  // The rows on their own first: a throw there leaves `lanes` as it was.
  LaneLists rows;
  Begin(buffer, lanes.mode, y1 - y0, lanes.opacity_t, rows);
  if (rows.shade_moments != lanes.shade_moments)
    throw InputError(std::string("lane layout: the buffer ") +
                     (buffer.shade_moments ? "has" : "has no") +
                     " shade moments, the layout to redo rows of the other way");
  AppendRows(buffer, y0, y1, rows);
  const std::size_t b0 = std::size_t(lanes.blocks_per_row) * y0,
                    b1 = std::size_t(lanes.blocks_per_row) * y1;
  const std::size_t p0 = std::size_t(lanes.width) * y0, p1 = std::size_t(lanes.width) * y1;
  const std::uint64_t steps = std::uint64_t(lanes.num_steps()) -
                              (lanes.block_step[b1] - lanes.block_step[b0]) + rows.num_steps();
  const std::uint64_t items = std::uint64_t(lanes.pixel_offset.back()) -
                              (lanes.pixel_offset[p1] - lanes.pixel_offset[p0]) +
                              rows.pixel_offset.back();
  if (steps > std::numeric_limits<std::uint32_t>::max() ||
      items > std::numeric_limits<std::uint32_t>::max())
    throw InputError("lane layout: more than 2^32 steps; raise delta or lower the image size");
  const std::size_t overlapping =  // exact mode only: paper mode's materials carry no group flag
      lanes.mode == CompositeMode::kExact
          ? lanes.overlapping_pixels - OverlappingPixels(lanes, y0, y1)
          : 0;

  const std::size_t i0 = std::size_t(lanes.block_step[b0]) * kLanes,
                    i1 = std::size_t(lanes.block_step[b1]) * kLanes;
  // Room first, so that the splices cannot fail half-way.
  const bool exact = lanes.mode == CompositeMode::kExact;
  auto reserve = [&](auto& array, const auto& with) { ReserveSplice(array, i0, i1, with.size()); };
  auto splice = [&](auto& array, const auto& with) { Splice(array, i0, i1, with); };
  ForEachItemField(reserve, lanes, rows);
  if (exact) reserve(lanes.opacity, rows.opacity);
  if (lanes.shade_moments) {
    reserve(lanes.diffuse_1, rows.diffuse_1);
    reserve(lanes.specular_1, rows.specular_1);
    reserve(lanes.moment, rows.moment);
  }
  ForEachItemField(splice, lanes, rows);
  if (exact) splice(lanes.opacity, rows.opacity);
  if (lanes.shade_moments) {
    splice(lanes.diffuse_1, rows.diffuse_1);
    splice(lanes.specular_1, rows.specular_1);
    splice(lanes.moment, rows.moment);
  }
  SpliceOffsets(lanes.block_step, b0, b1, rows.block_step);
  SpliceOffsets(lanes.pixel_offset, p0, p1, rows.pixel_offset);
  // The same blocks: their per-block entries are overwritten.
  std::copy(rows.block_kind.begin(), rows.block_kind.end(), lanes.block_kind.begin() + b0);
  std::copy(rows.block_materials.begin(), rows.block_materials.end(),
            lanes.block_materials.begin() + b0);
  lanes.num_materials = rows.num_materials;
  lanes.opacity_t = rows.opacity_t;
  lanes.overlapping_pixels = overlapping + rows.overlapping_pixels;
  lanes.revision = buffer.revision;
}

}  // namespace superz
