#include "superz/render/deep_exr.h"

#include <ImfChannelList.h>
#include <ImfDeepFrameBuffer.h>
#include <ImfDeepScanLineInputFile.h>
#include <ImfDeepScanLineOutputFile.h>
#include <ImfFloatAttribute.h>
#include <ImfHeader.h>
#include <ImfIntAttribute.h>
#include <ImfPartType.h>
#include <ImfStdIO.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "superz/base/check.h"
#include "superz/base/input_file.h"
#include "superz/base/input_limits.h"
#include "superz/base/output_file.h"
#include "superz/render/internal/exr_header_check.h"
#include "superz/render/superz_builder.h"

namespace superz {
namespace {

// One deep sample, all channels side by side.
struct DeepRec {
  float z, zback, r, g, b, a, tau, diffuse, specular;
  unsigned material, count;
  float moment[6];  // the shade moment's differences, diffuse then specular (decoded)
};

struct ChannelDef {
  const char* name;
  Imf::PixelType type;
  std::size_t offset;
};

const ChannelDef kChannels[] = {
    {"Z", Imf::FLOAT, offsetof(DeepRec, z)},
    {"ZBack", Imf::FLOAT, offsetof(DeepRec, zback)},
    {"R", Imf::FLOAT, offsetof(DeepRec, r)},
    {"G", Imf::FLOAT, offsetof(DeepRec, g)},
    {"B", Imf::FLOAT, offsetof(DeepRec, b)},
    {"A", Imf::FLOAT, offsetof(DeepRec, a)},
    {"superz.tau", Imf::FLOAT, offsetof(DeepRec, tau)},
    {"superz.diffuse", Imf::FLOAT, offsetof(DeepRec, diffuse)},
    {"superz.specular", Imf::FLOAT, offsetof(DeepRec, specular)},
    {"superz.material", Imf::UINT, offsetof(DeepRec, material)},
    {"superz.count", Imf::UINT, offsetof(DeepRec, count)},
    // The shade moment (shade_moment.h): shades per unit opacity at t = 1/2, 1/4, 1/8 minus at 1.
    {"superz.diffuse_t2", Imf::FLOAT, offsetof(DeepRec, moment) + 0 * sizeof(float)},
    {"superz.diffuse_t4", Imf::FLOAT, offsetof(DeepRec, moment) + 1 * sizeof(float)},
    {"superz.diffuse_t8", Imf::FLOAT, offsetof(DeepRec, moment) + 2 * sizeof(float)},
    {"superz.specular_t2", Imf::FLOAT, offsetof(DeepRec, moment) + 3 * sizeof(float)},
    {"superz.specular_t4", Imf::FLOAT, offsetof(DeepRec, moment) + 4 * sizeof(float)},
    {"superz.specular_t8", Imf::FLOAT, offsetof(DeepRec, moment) + 5 * sizeof(float)},
};

constexpr std::size_t kStandardChannels = 6;  // Z .. A
constexpr std::size_t kMomentChannels = 11;   // superz.diffuse_t2 .. specular_t8

// Per-channel tables of per-pixel sample pointers, as OpenEXR's deep slices want them. The
// tables are allocated first (the frame buffer holds their addresses) and filled once the sample
// counts are known.
struct PointerTables {
  std::vector<std::vector<char*>> table;  // (channel) × (pixel)
  explicit PointerTables(std::size_t pixels)
      : table(std::size(kChannels), std::vector<char*>(pixels, nullptr)) {}
  void Fill(const std::vector<unsigned>& counts, std::vector<DeepRec>& recs) {
    std::size_t i = 0;
    for (std::size_t p = 0; p < counts.size(); ++p) {
      if (counts[p] > 0)
        for (std::size_t c = 0; c < std::size(kChannels); ++c)
          table[c][p] = reinterpret_cast<char*>(&recs[i]) + kChannels[c].offset;
      i += counts[p];
    }
  }
};

void Frame(Imf::DeepFrameBuffer& fb, int width, std::vector<unsigned>& counts, PointerTables& ptrs,
           const Imf::ChannelList* only) {
  fb.insertSampleCountSlice(Imf::Slice(Imf::UINT, reinterpret_cast<char*>(counts.data()),
                                       sizeof(unsigned), sizeof(unsigned) * width));
  for (std::size_t c = 0; c < std::size(kChannels); ++c) {
    if (only && !only->findChannel(kChannels[c].name)) continue;
    fb.insert(kChannels[c].name,
              Imf::DeepSlice(kChannels[c].type, reinterpret_cast<char*>(ptrs.table[c].data()),
                             sizeof(char*), sizeof(char*) * width, sizeof(DeepRec)));
  }
}

}  // namespace

void WriteDeepExr(const std::filesystem::path& path, const SuperZBuffer& buffer,
                  std::span<const MaterialLook> looks, const DeepExrOptions& options) {
  ValidateLooks(looks);
  if (looks.size() < buffer.material_rects.size())
    throw InputError(path.string() + ": got " + std::to_string(looks.size()) + " looks for " +
                     std::to_string(buffer.material_rects.size()) + " materials");
  if (buffer.width <= 0 || buffer.height <= 0)
    throw InputError(path.string() + ": cannot write an empty " + std::to_string(buffer.width) +
                     "x" + std::to_string(buffer.height) + " buffer");
  const std::size_t n = buffer.num_segments(), pixels = buffer.num_pixels();
  std::vector<DeepRec> recs(n);
  std::vector<MomentWeights> weights(looks.size());
  if (buffer.shade_moments)
    for (std::size_t m = 0; m < looks.size(); ++m)
      weights[m] = MomentWeightsAt(looks[m].transparency);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint16_t m = buffer.material[i];
    if (m >= looks.size())
      throw InputError(path.string() + ": segment of material " + std::to_string(m) +
                       " has no look");
    // Exact-mode looks: A = 1 − e^(−tτ), premultiplied colour c' = c(t)·A/a.
    const ShadeMoment sm = buffer.MomentOf(i);
    const Eigen::Vector4d c =
        LookedSegmentRgba(looks[m], CompositeMode::kExact, buffer.tau[i], buffer.shade_diffuse[i],
                          buffer.shade_specular[i], sm, weights[m]);
    DeepRec& r = recs[i];
    r.z = buffer.z_front[i];
    r.zback = buffer.z_back[i];
    r.r = float(c.x());
    r.g = float(c.y());
    r.b = float(c.z());
    r.a = float(c.w());
    r.tau = buffer.tau[i];
    r.diffuse = buffer.shade_diffuse[i];
    r.specular = buffer.shade_specular[i];
    r.material = m;
    r.count = buffer.count[i];
    for (int j = 0; j < 3; ++j) {
      r.moment[j] = float(ShadeMoment::Decode(sm.diffuse[j]));
      r.moment[3 + j] = float(ShadeMoment::Decode(sm.specular[j]));
    }
  }
  std::vector<unsigned> counts(pixels);
  for (std::size_t p = 0; p < pixels; ++p) counts[p] = buffer.offset[p + 1] - buffer.offset[p];
  PointerTables ptrs(pixels);
  ptrs.Fill(counts, recs);
  Imf::StdOSStream stream;
  try {
    Imf::Header header(buffer.width, buffer.height);
    for (std::size_t c = 0; c < std::size(kChannels); ++c)
      if (c < kStandardChannels ||
          (options.superz_channels && (c < kMomentChannels || buffer.shade_moments)))
        header.channels().insert(kChannels[c].name, Imf::Channel(kChannels[c].type));
    header.setType(Imf::DEEPSCANLINE);
    header.compression() = Imf::ZIPS_COMPRESSION;
    if (options.superz_channels) {
      header.insert("superz.step", Imf::FloatAttribute(float(buffer.step)));
      header.insert("superz.materials", Imf::IntAttribute(int(buffer.material_rects.size())));
    }
    // Encoded in memory (the file finishes the stream when it goes), then written in one checked
    // piece under a temporary name.
    Imf::DeepScanLineOutputFile file(stream, header);
    Imf::DeepFrameBuffer fb;
    Frame(fb, buffer.width, counts, ptrs, &header.channels());
    file.setFrameBuffer(fb);
    file.writePixels(buffer.height);
  } catch (const std::exception& e) {
    throw InputError(path.string() + ": OpenEXR could not encode the deep image: " + e.what());
  }
  WriteFileAtomically(path, stream.str());
}

SuperZBuffer ReadDeepExr(const std::filesystem::path& path) {
  RequireRegularFile(path, "a deep EXR file");
  CheckExrHeaders(path, kMaxImageSide);
  SuperZBuffer b;
  try {
    Imf::DeepScanLineInputFile file(path.c_str());
    const Imf::Header& h = file.header();
    const Imath::Box2i dw = h.dataWindow();
    const std::int64_t w64 = std::int64_t(dw.max.x) - dw.min.x + 1,
                       h64 = std::int64_t(dw.max.y) - dw.min.y + 1;
    if (w64 < 1 || h64 < 1 || w64 > kMaxImageSide || h64 > kMaxImageSide)
      throw InputError(path.string() + ": dataWindow: found " + std::to_string(w64) + "x" +
                       std::to_string(h64) + " pixels, expected sides in 1.." +
                       std::to_string(kMaxImageSide));
    const int W = int(w64), H = int(h64);
    const Imf::ChannelList& ch = h.channels();
    for (const char* need : {"Z", "A"})
      if (!ch.findChannel(need))
        throw InputError(path.string() + ": deep image has no channel \"" + need + "\"");
    const bool ours = ch.findChannel("superz.tau") && ch.findChannel("superz.diffuse") &&
                      ch.findChannel("superz.specular") && ch.findChannel("superz.material") &&
                      ch.findChannel("superz.count");
    bool moments = ours;
    for (std::size_t c = kMomentChannels; c < std::size(kChannels); ++c)
      moments = moments && ch.findChannel(kChannels[c].name);
    const std::size_t pixels = std::size_t(W) * H;
    std::vector<unsigned> counts(pixels);
    PointerTables ptrs(pixels);
    // Slices addressed with the data window's origin at (0, 0).
    const std::size_t shift = std::size_t(dw.min.x) + std::size_t(dw.min.y) * W;
    Imf::DeepFrameBuffer fb;
    fb.insertSampleCountSlice(Imf::Slice(Imf::UINT, reinterpret_cast<char*>(counts.data() - shift),
                                         sizeof(unsigned), sizeof(unsigned) * W));
    for (std::size_t c = 0; c < std::size(kChannels); ++c) {
      if (!ch.findChannel(kChannels[c].name)) continue;
      fb.insert(
          kChannels[c].name,
          Imf::DeepSlice(kChannels[c].type, reinterpret_cast<char*>(ptrs.table[c].data() - shift),
                         sizeof(char*), sizeof(char*) * W, sizeof(DeepRec)));
    }
    file.setFrameBuffer(fb);
    file.readPixelSampleCounts(dw.min.y, dw.max.y);
    std::size_t total = 0;
    for (unsigned c : counts) total += c;
    if (total >= std::numeric_limits<std::uint32_t>::max())
      throw InputError(path.string() + ": " + std::to_string(total) + " deep samples exceed 2^32");
    // The samples decompress from the file: held to the cap on inflated bytes before allocating.
    const std::uint64_t max_bytes = DefaultInputLimits().max_decompressed_bytes;
    if (std::uint64_t(total) * sizeof(DeepRec) > max_bytes)
      throw InputError(path.string() + ": found " + std::to_string(total) +
                       " deep samples, expected at most " +
                       CapText("SUPERZ_MAX_DECOMPRESSED_BYTES", max_bytes) + " bytes of them");
    std::vector<DeepRec> recs(total);
    for (DeepRec& r : recs) r = DeepRec{0, std::nanf(""), 0, 0, 0, 0, 0, 0, 0, 0, 1, {}};
    ptrs.Fill(counts, recs);
    file.readPixels(dw.min.y, dw.max.y);

    b.width = W;
    b.height = H;
    int materials = 1;
    if (const auto* a = h.findTypedAttribute<Imf::FloatAttribute>("superz.step"))
      b.step = a->value();
    if (const auto* a = h.findTypedAttribute<Imf::IntAttribute>("superz.materials")) {
      // Material ids are 16-bit: more is a hostile count (2^31 of them took 17 GB of rectangles).
      if (a->value() < 0 || a->value() > 65536)
        throw InputError(path.string() + ": superz.materials: found " + std::to_string(a->value()) +
                         ", expected 0..65536");
      materials = a->value();
    }
    if (!ours) {
      for (DeepRec& r : recs) {
        if (std::isnan(r.zback)) r.zback = r.z;
        r.tau = r.a >= 1.0f ? std::numeric_limits<float>::infinity() : float(-std::log1p(-r.a));
        r.diffuse = (r.r + r.g + r.b) / 3.0f;
        r.specular = 0;
        r.material = 0;
        r.count = 1;
      }
    }
    b.offset.resize(pixels + 1);
    b.offset[0] = 0;
    std::size_t i = 0;
    for (std::size_t p = 0; p < pixels; ++p) {
      auto first = recs.begin() + std::ptrdiff_t(i);
      std::stable_sort(first, first + counts[p],
                       [](const DeepRec& x, const DeepRec& y) { return x.z < y.z; });
      i += counts[p];
      b.offset[p + 1] = std::uint32_t(i);
    }
    for (const DeepRec& r : recs) {
      if (r.material > 65535)
        throw InputError(path.string() + ": superz.material " + std::to_string(r.material) +
                         " exceeds 65535");
      materials = std::max(materials, int(r.material) + 1);
    }
    b.material_rects.assign(materials, PixelRect{});
    b.shade_moments = moments;
    b.ReserveSegments(total);
    for (std::size_t p = 0; p < pixels; ++p) {
      const int x = int(p % W), y = int(p / W);
      for (std::uint32_t k = b.offset[p]; k < b.offset[p + 1]; ++k) {
        const DeepRec& r = recs[k];
        SuperZSegment s{r.z,
                        r.zback,
                        r.tau,
                        r.diffuse,
                        r.specular,
                        std::uint16_t(r.material),
                        std::uint16_t(std::min(r.count, 65535u))};
        for (int j = 0; j < 3; ++j) {
          s.moment.diffuse[j] = ShadeMoment::Encode(r.moment[j]);
          s.moment.specular[j] = ShadeMoment::Encode(r.moment[3 + j]);
        }
        b.AppendSegment(s);
        PixelRect& rect = b.material_rects[r.material];
        rect = rect.Union({x, y, x + 1, y + 1});
      }
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path.string() + ": deep OpenEXR read failed: " + e.what());
  }
  b.revision = NewBufferRevision();
  return b;
}

}  // namespace superz
