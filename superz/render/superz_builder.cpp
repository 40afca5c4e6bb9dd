#include "superz/render/superz_builder.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <memory>
#include <string>
#include <thread>

#include "superz/base/check.h"
#include "superz/base/progress_line.h"
#include "superz/render/classification.h"
#include "superz/render/internal/csr_splice.h"
#include "superz/render/internal/material_sampler.h"
#include "superz/render/internal/parallel_rows.h"
#include "superz/render/internal/ray_samples.h"
#include "superz/render/internal/worker_pool.h"

namespace superz {
namespace {

using Clock = std::chrono::steady_clock;

static_assert(sizeof(SuperZSegment) == 36);

bool SegmentBefore(const SuperZSegment& a, const SuperZSegment& b) {
  return a.z_front < b.z_front || (a.z_front == b.z_front && a.material < b.material);
}

// Whether two neighbouring sample opacities stay in one segment (DESIGN.md §4).
bool Similar(double a, double b, double delta, SegmentCriterion criterion) {
  if (criterion == SegmentCriterion::kLinear) return std::abs(b - a) < delta;
  const double la = std::log1p(-a), lb = std::log1p(-b);
  if (std::isinf(la) && std::isinf(lb)) return true;  // both opaque: same optical density
  return std::abs(lb - la) < delta;
}

// What the cast of one row counts.
struct CastCounts {
  std::size_t samples = 0;  // classified one by one
  std::size_t uniform = 0;  // in uniform macro cells: classified once per run
  std::size_t skipped = 0;  // in empty macro cells: jumped over
};

// The segment's composite at kMomentTransparencies while it is cast (shade_moment.h): per level
// its transmittance keep^t (a square root of the level before) and its shade sums.
struct MomentSums {
  std::array<double, 3> keep, diffuse, specular;
  // One sample's transmittance at each level, for the sample transmittance roots_of_ (NaN: none).
  std::array<double, 3> run_keep;
  double roots_of_ = std::numeric_limits<double>::quiet_NaN();
  void Restart() { keep.fill(1.0), diffuse.fill(0.0), specular.fill(0.0); }
  bool Faded() const { return keep[2] == 0; }  // the deepest-reaching level: every level faded
  // `count` samples of transmittance `o_keep` each (log_keep: their count·log) and shades s.
  void Accumulate(double o_keep, double log_keep, long count, const SampleClass& s, double faint) {
    if (count == 1) return AccumulateOne(o_keep, s, faint);
    for (std::size_t j = 0; j < keep.size(); ++j) {
      if (keep[j] == 0) continue;
      const double run_keep = std::exp(kMomentTransparencies[j] * log_keep);
      const double w = keep[j] * (1.0 - run_keep);
      diffuse[j] += w * s.diffuse;
      specular[j] += w * s.specular;
      keep[j] *= run_keep;
      if (keep[j] < faint) keep[j] = 0;
    }
  }
  // One sample, the cast's commonest case, with no branch per level: a faded level (keep 0)
  // takes w = 0 and stays 0, as skipping it would.
  void AccumulateOne(double o_keep, const SampleClass& s, double faint) {
    if (o_keep != roots_of_) {  // a label's interior repeats one transmittance: its roots kept
      run_keep[0] = std::sqrt(o_keep);  // keep^(1/2), ^(1/4), ^(1/8)
      run_keep[1] = std::sqrt(run_keep[0]);
      run_keep[2] = std::sqrt(run_keep[1]);
      roots_of_ = o_keep;
    }
    for (std::size_t j = 0; j < keep.size(); ++j) {
      const double w = keep[j] * (1.0 - run_keep[j]);
      diffuse[j] += w * s.diffuse;
      specular[j] += w * s.specular;
      const double next = keep[j] * run_keep[j];
      keep[j] = next < faint ? 0.0 : next;
    }
  }
  // The differences from the shades per unit opacity at t = 1, k1d and k1s.
  ShadeMoment Moment(double k1d, double k1s) const {
    ShadeMoment m;
    for (std::size_t j = 0; j < keep.size(); ++j) {
      const double a = 1.0 - keep[j];
      if (!(a > 0)) continue;
      m.diffuse[j] = ShadeMoment::Encode(diffuse[j] / a - k1d);
      m.specular[j] = ShadeMoment::Encode(specular[j] / a - k1s);
    }
    return m;
  }
};
static_assert(kMomentTransparencies[0] == 0.5 && kMomentTransparencies[1] == 0.25 &&
              kMomentTransparencies[2] == 0.125);  // MomentSums's square roots

// Casts one material along one ray and appends its segments (sorted by z_front) to `out`, with
// their shade moments if `moments`.
void CastRay(const MaterialSampler& sampler, std::uint16_t m, const Ray& ray, double s_max,
             const RenderSettings& st, bool moments, RayDirectionTerms& terms,
             std::vector<SuperZSegment>& out, CastCounts& counts) {
  MaterialRayCursor cursor(sampler, ray, st.step, s_max, terms);
  const SampleRange& range = cursor.range();
  if (range.empty()) return;
  bool open = false;
  // keep: the segment's transmittance so far. Below kFaint (or 0 past an opaque sample) its
  // optical depth moves to far_depth, summed per sample, so that tau stays finite however deep.
  constexpr double kFaint = 1e-100;
  double prev = 0, keep = 1, far_depth = 0, sd = 0, ss = 0;
  MomentSums sums;
  long first = 0, n = 0;
  auto close = [&](long end) {
    if (!open) return;
    const float tau = float(keep > 0 ? std::max(0.0, -std::log(keep)) : far_depth);
    SuperZSegment seg{SampleDepth(first, st.step, ray),
                      SampleDepth(end, st.step, ray),
                      tau,
                      float(sd),
                      float(ss),
                      m,
                      std::uint16_t(n)};
    if (moments && keep < 1) seg.moment = sums.Moment(sd / (1 - keep), ss / (1 - keep));
    out.push_back(seg);
    open = false;
  };
  // Sample k of opacity a joins the open segment or starts one.
  auto enter = [&](long k, double a) {
    if (open && (!Similar(prev, a, st.delta, st.criterion) || n == 65535)) close(k);
    if (!open) {
      open = true;
      first = k;
      n = 0;
      keep = 1;
      far_depth = sd = ss = 0;
      if (moments) sums.Restart();
    }
  };
  // Front-to-back accumulation within the segment (Eqs. 1-2), restarted at its first sample:
  // `count` samples of one opacity and shade, in closed form.
  auto accumulate = [&](const MaterialClassifier::Opacity& o, const SampleClass& s, long count) {
    n += count;
    prev = o.alpha;
    const double log_keep = count == 1 ? 0.0 : double(count) * std::log(o.keep);
    if (moments && !sums.Faded()) sums.Accumulate(o.keep, log_keep, count, s, kFaint);
    if (keep == 0) {  // what lies behind adds nothing visible at t = 1, only depth
      far_depth -= double(count) * std::log(o.keep);
      return;
    }
    double w, run_keep;
    if (count == 1) {
      w = keep * o.alpha;
      run_keep = o.keep;
    } else {
      w = keep * -std::expm1(log_keep);
      run_keep = std::exp(log_keep);
    }
    sd += w * s.diffuse;
    ss += w * s.specular;
    keep *= run_keep;
    if (keep < kFaint) {
      far_depth = -std::log(keep);
      keep = 0;
    }
  };
  for (long k = range.k0; k <= range.k1;) {
    const long next = cursor.NextCandidate(k);
    if (next != k) {  // [k, next) all below alpha_min: they close a segment as empty samples do
      close(k);
      counts.skipped += std::size_t(next - k);
      k = next;
      continue;
    }
    float v;
    const long run_end = cursor.UniformRun(k, v);
    if (run_end > k) {  // a run of equal samples (the grid marked it so only if a >= alpha_min)
      const MaterialClassifier::Opacity o = sampler.classifier().OpacityOfValue(v);
      SampleClass s;
      s.alpha = o.alpha;
      sampler.classifier().ShadeFromGradient(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), s);
      const bool joins_itself = Similar(o.alpha, o.alpha, st.delta, st.criterion);  // not at δ = 0
      for (long j = k; j < run_end;) {
        enter(j, o.alpha);
        const long count = joins_itself ? std::min(run_end - j, 65535 - n) : 1;
        accumulate(o, s, count);
        j += count;
      }
      counts.uniform += std::size_t(run_end - k);
      k = run_end;
      continue;
    }
    const MaterialClassifier::Opacity o = cursor.OpacityAt(k);
    ++counts.samples;
    if (o.alpha <= 0.0 || o.alpha < st.alpha_min) {
      close(k);
      ++k;
      continue;
    }
    enter(k, o.alpha);
    SampleClass s;
    s.alpha = o.alpha;
    cursor.Shade(k, s);
    accumulate(o, s, 1);
    ++k;
  }
  close(range.k1 + 1);
}

int ThreadCount(const BuildOptions& o) { return ResolveThreads(o.threads); }

void CheckMaterials(const std::vector<RenderMaterial>& materials) {
  if (materials.size() > 65535)
    throw InputError("materials: got " + std::to_string(materials.size()) +
                     ", at most 65535 are supported");
  for (std::size_t i = 0; i < materials.size(); ++i) ValidateMaterial(materials[i], int(i));
}

// Per-row cast output: segments of the row's pixels, pixel by pixel, and each pixel's count.
struct RowOut {
  std::vector<std::uint32_t> counts;  // (row pixels)
  std::vector<SuperZSegment> segs;
  CastCounts cast;
  std::size_t rays = 0;
};

// A sampler for every shown material (null for hidden ones), built on both cores: each builds its
// empty-space grid from a pass over its field.
std::vector<std::unique_ptr<MaterialSampler>> Samplers(const std::vector<RenderMaterial>& materials,
                                                       const RenderSettings& settings,
                                                       int threads) {
  std::vector<std::unique_ptr<MaterialSampler>> samplers(materials.size());
  ParallelRows(0, int(materials.size()), threads, [&](int m) {
    if (materials[m].shown())
      samplers[m] = std::make_unique<MaterialSampler>(materials[m], settings, settings.alpha_min);
  });
  return samplers;
}

// Hands the allocator's free pages back to the system. Rows' segments come from malloc's arenas
// (glibc raises its mmap threshold to the size of blocks it has freed), where freeing them
// alone would leave their pages resident while the buffer's arrays, mapped apart, fill.
void ReleaseFreedMemory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

void CheckSegmentTotal(std::size_t total) {
  if (total >= std::numeric_limits<std::uint32_t>::max())
    throw InputError("super-z buffer: " + std::to_string(total) +
                     " segments exceed the 2^32 limit; raise delta or lower the image size");
}

// One line per build: made at a build's first rows, finished with its last, stopped short when
// the build reports its failure (done < 0: ParallelRows does as a row throws) or, failing that,
// when the next build starts or the callback goes.
class CastLine {
 public:
  using MakeLine = std::function<std::unique_ptr<ProgressLine>(int total)>;
  explicit CastLine(MakeLine make) : make_(std::move(make)) {}
  ~CastLine() { StopOpen(); }
  void Update(int done, int total) {
    if (done < 0) return StopOpen();
    if (!line_ || done == 0) {
      StopOpen();
      line_ = make_(total);
    }
    line_->Update(done);
    if (done >= total) line_.reset();  // finished: the line says its time
  }

 private:
  void StopOpen() {
    if (line_) line_->Stop("the build failed");
    line_.reset();
  }
  MakeLine make_;
  std::unique_ptr<ProgressLine> line_;
};

std::function<void(int, int)> CastProgressOf(CastLine::MakeLine make) {
  auto line = std::make_shared<CastLine>(std::move(make));
  return [line](int done, int total) { line->Update(done, total); };
}

}  // namespace

std::function<void(int, int)> CastProgress(std::string what) {
  return CastProgressOf([what = std::move(what)](int total) {
    return std::make_unique<ProgressLine>(what, total, "rows");
  });
}

std::function<void(int, int)> CastProgress(std::string what, ProgressOutput output,
                                           ProgressLine::Clock clock) {
  return CastProgressOf([what = std::move(what), output, clock = std::move(clock)](int total) {
    return std::make_unique<ProgressLine>(what, total, "rows", output, clock);
  });
}

SuperZBuilder::SuperZBuilder(const Camera& camera, const RenderSettings& settings,
                             BuildOptions options)
    : camera_(camera), settings_(settings), options_(std::move(options)) {
  ValidateRenderSettings(settings_);
  if (camera_.width() > kMaxImageSide || camera_.height() > kMaxImageSide)
    throw InputError("image size " + std::to_string(camera_.width()) + "x" +
                     std::to_string(camera_.height()) + " exceeds the cap of " +
                     std::to_string(kMaxImageSide) + " pixels a side");
}

PixelRect SuperZBuilder::ProjectBox(const Eigen::AlignedBox3d& box) const {
  const PixelRect full = PixelRect::Full(camera_.width(), camera_.height());
  if (box.isEmpty()) return {};
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d q = camera_.Project(box.corner(Eigen::AlignedBox3d::CornerType(c)));
    // A corner at or behind the eye (perspective) projects nowhere sensible: take everything.
    if (camera_.spec().projection == Projection::kPerspective && q.z() + camera_.spec().near <= 0)
      return full;
    if (!q.allFinite()) return full;  // an unbounded box (a hand-written region)
    x0 = std::min(x0, q.x());
    y0 = std::min(y0, q.y());
    x1 = std::max(x1, q.x());
    y1 = std::max(y1, q.y());
  }
  if (!(x0 > -1e9 && x1 < 1e9 && y0 > -1e9 && y1 < 1e9)) return full;  // before the int casts
  // One pixel of margin: a pixel is hit when its centre ray crosses the box.
  const PixelRect r{int(std::floor(x0)) - 1, int(std::floor(y0)) - 1, int(std::ceil(x1)) + 1,
                    int(std::ceil(y1)) + 1};
  return r.Intersect(full);
}

SuperZBuffer SuperZBuilder::Build(const std::vector<RenderMaterial>& materials) {
  const auto start = Clock::now();
  CheckMaterials(materials);
  const int W = camera_.width(), H = camera_.height();
  const std::vector<std::unique_ptr<MaterialSampler>> cls =
      Samplers(materials, settings_, ThreadCount(options_));

  // A pixel outside a material's projected support casts no ray for it: its ray misses the
  // support box, which a ray's set-up would find at some hundred instructions.
  std::vector<PixelRect> reach(cls.size());
  for (std::size_t m = 0; m < cls.size(); ++m)
    if (cls[m]) reach[m] = ProjectBox(cls[m]->bounds());
  std::vector<RowOut> rows(H);
  ParallelRows(
      0, H, ThreadCount(options_),
      [&](int y) {
        RowOut& row = rows[y];
        row.counts.assign(W, 0);
        std::vector<SuperZSegment> pixel;
        std::vector<RayDirectionTerms> terms(cls.size());
        for (int x = 0; x < W; ++x) {
          const Ray ray = camera_.PixelCentreRay(x, y);
          const double s_max = RayFarDistance(camera_, ray);
          pixel.clear();
          for (std::size_t m = 0; m < cls.size(); ++m) {
            if (!cls[m] || !reach[m].Contains(x, y)) continue;
            ++row.rays;
            CastRay(*cls[m], std::uint16_t(m), ray, s_max, settings_, settings_.color_moment,
                    terms[m], pixel, row.cast);
          }
          // Each material's run is sorted; a stable sort keeps ties in material order.
          std::stable_sort(pixel.begin(), pixel.end(), SegmentBefore);
          row.counts[x] = std::uint32_t(pixel.size());
          row.segs.insert(row.segs.end(), pixel.begin(), pixel.end());
        }
      },
      options_.progress);

  SuperZBuffer b;
  b.width = W;
  b.height = H;
  b.step = settings_.step;
  b.material_rects.assign(materials.size(), PixelRect{});
  b.shade_moments = settings_.color_moment;
  std::size_t total = 0;
  stats_ = {};
  for (const RowOut& r : rows) {
    total += r.segs.size();
    stats_.samples += r.cast.samples;
    stats_.uniform_samples += r.cast.uniform;
    stats_.skipped_samples += r.cast.skipped;
    stats_.rays += r.rays;
  }
  CheckSegmentTotal(total);
  b.ReserveSegments(total);
  // The offsets and material rectangles, then each per-segment array, one job each, shared out
  // over the worker threads: on a first build most of the copy's time is the first touch of the
  // buffer's fresh pages, and this way every core takes its part. Band by band of rows, each band's
  // segments freed once copied, so that the copy's peak stays near the buffer's size, not twice it
  // (δ = 0 makes a segment a sample).
  b.offset.resize(b.num_pixels() + 1);
  b.offset[0] = 0;
  auto offsets_and_rects = [&](int y0, int y1) {
    std::size_t p = std::size_t(y0) * std::size_t(W), i = b.offset[p];
    for (int y = y0; y < y1; ++y) {
      const RowOut& r = rows[y];
      std::size_t j = 0;
      for (int x = 0; x < W; ++x, ++p) {
        for (std::uint32_t c = 0; c < r.counts[x]; ++c, ++j) {
          PixelRect& rect = b.material_rects[r.segs[j].material];
          rect = rect.Union({x, y, x + 1, y + 1});
        }
        i += r.counts[x];
        b.offset[p + 1] = std::uint32_t(i);
      }
    }
  };
  auto copy = [&](int job, int y0, int y1) {
    if (job == kSegmentFields) return offsets_and_rects(y0, y1);
    if (job == kSegmentFields + 1) {
      if (b.shade_moments)
        for (int y = y0; y < y1; ++y)
          for (const SuperZSegment& s : rows[y].segs) b.moment.push_back(s.moment);
      return;
    }
    ForEachIndexedSegmentField(
        [&](auto index, auto& array) {
          if (index != job) return;
          for (int y = y0; y < y1; ++y)
            for (const SuperZSegment& s : rows[y].segs)
              ForEachIndexedSegmentField(
                  [&](auto field, const auto& value) {
                    if constexpr (decltype(field)::value == decltype(index)::value)
                      array.push_back(value);  // reserved: no allocation, no throw
                  },
                  s);
        },
        b);
  };
  constexpr int kJobs = kSegmentFields + 2, kBands = 16;
  constexpr std::size_t kReleaseBytes = std::size_t(64) << 20;  // a trim costs ~1 ms
  std::size_t freed = 0;
  int workers = std::min(ThreadCount(options_), kJobs);
  if (workers > 1) workers = std::min(workers, WorkerPool::Shared().size());
  for (int band = 0; band < kBands; ++band) {
    const int y0 = H * band / kBands, y1 = H * (band + 1) / kBands;
    auto share = [&](int w) {
      for (int job = w; job < kJobs; job += workers) copy(job, y0, y1);
    };
    if (workers == 1)
      share(0);
    else
      WorkerPool::Shared().Run(workers, share);
    for (int y = y0; y < y1; ++y) {
      freed += rows[y].segs.capacity() * sizeof(SuperZSegment);
      rows[y].segs = std::vector<SuperZSegment>();
    }
    if (freed >= kReleaseBytes) {
      ReleaseFreedMemory();
      freed = 0;
    }
  }
  stats_.segments = total;
  stats_.recast_rect = PixelRect::Full(W, H);
  stats_.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  b.revision = NewBufferRevision();
  return b;
}

void SuperZBuilder::Update(SuperZBuffer& buffer, const std::vector<RenderMaterial>& materials,
                           int index, const std::optional<Eigen::AlignedBox3d>& region_W) {
  const auto start = Clock::now();
  CheckMaterials(materials);
  const int W = camera_.width(), H = camera_.height();
  if (buffer.width != W || buffer.height != H || buffer.offset.size() != buffer.num_pixels() + 1)
    throw InputError("sub-object update: buffer is " + std::to_string(buffer.width) + "x" +
                     std::to_string(buffer.height) + ", the camera " + std::to_string(W) + "x" +
                     std::to_string(H));
  if (index < 0 || std::size_t(index) >= materials.size())
    throw InputError("sub-object update: material index " + std::to_string(index) +
                     " is outside [0, " + std::to_string(materials.size()) + ")");
  if (buffer.material_rects.size() < materials.size())
    buffer.material_rects.resize(materials.size(), PixelRect{});
  const RenderMaterial& mat = materials[index];
  std::unique_ptr<MaterialSampler> cls;
  if (mat.shown()) cls = std::make_unique<MaterialSampler>(mat, settings_, settings_.alpha_min);

  PixelRect rect;
  if (region_W) {
    rect = ProjectBox(*region_W);
  } else {
    rect = buffer.material_rects[index];
    if (cls) rect = rect.Union(ProjectBox(cls->bounds()));
  }
  rect = rect.Intersect(PixelRect::Full(W, H));  // hand-written rectangles may reach outside
  const std::uint16_t m = std::uint16_t(index);

  // Re-cast the material inside the rectangle, row by row.
  std::vector<RowOut> rows(H);
  stats_ = {};
  if (!rect.empty()) {
    ParallelRows(
        rect.y0, rect.y1, ThreadCount(options_),
        [&](int y) {
          RowOut& row = rows[y];
          row.counts.assign(rect.width(), 0);
          RayDirectionTerms terms;
          for (int x = rect.x0; x < rect.x1; ++x) {
            const std::size_t before = row.segs.size();
            if (cls) {
              const Ray ray = camera_.PixelCentreRay(x, y);
              ++row.rays;
              CastRay(*cls, m, ray, RayFarDistance(camera_, ray), settings_, buffer.shade_moments,
                      terms, row.segs, row.cast);
            }
            row.counts[x - rect.x0] = std::uint32_t(row.segs.size() - before);
          }
        },
        options_.progress);
  }

  // The rectangle's rows on their own: outside it their segments as they were, inside without
  // the old segments of m and with the new ones merged in. They then replace their old entries in
  // place, so that the other rows are moved, not copied into a new buffer.
  const int y0 = rect.empty() ? 0 : rect.y0, y1 = rect.empty() ? 0 : rect.y1;
  const std::size_t p0 = std::size_t(y0) * W, p1 = std::size_t(y1) * W;
  const std::size_t first = buffer.offset[p0], last = buffer.offset[p1];
  std::size_t recast = 0;
  for (const RowOut& r : rows) recast += r.segs.size();
  SuperZBuffer band;
  band.shade_moments = buffer.shade_moments;
  band.ReserveSegments(last - first + recast);
  band.offset.reserve(p1 - p0 + 1);
  band.offset.assign(1, 0);
  PixelRect m_rect;  // where m's segments are afterwards
  auto add = [&](const SuperZSegment& s, int x, int y) {
    band.AppendSegment(s);
    if (s.material == m) m_rect = m_rect.Union({x, y, x + 1, y + 1});
  };
  for (int y = y0; y < y1; ++y) {
    std::size_t j = 0;
    for (int x = 0; x < W; ++x) {
      const std::size_t p = std::size_t(y) * W + x;
      const std::size_t b0 = buffer.offset[p], b1 = buffer.offset[p + 1];
      if (!rect.Contains(x, y)) {
        for (std::size_t i = b0; i < b1; ++i) add(buffer.segment(i), x, y);
      } else {
        const RowOut& r = rows[y];
        const std::size_t n_new = r.counts[x - rect.x0];
        std::size_t i = b0, k = 0;
        while (i < b1 || k < n_new) {
          if (i < b1 && buffer.material[i] == m) {
            ++i;
            continue;
          }
          if (k < n_new && (i >= b1 || SegmentBefore(r.segs[j + k], buffer.segment(i)))) {
            add(r.segs[j + k], x, y);
            ++k;
          } else {
            add(buffer.segment(i), x, y);
            ++i;
          }
        }
        j += n_new;
        stats_.segments += n_new;
      }
      band.offset.push_back(std::uint32_t(band.num_segments()));
    }
  }
  CheckSegmentTotal(buffer.num_segments() - (last - first) + band.num_segments());
  // m's pixels in the other rows are as they were; only the old rectangle can hold them.
  const PixelRect old_m = buffer.material_rects[index].Intersect(PixelRect::Full(W, H));
  for (int y = old_m.y0; y < old_m.y1; ++y) {
    if (y >= y0 && y < y1) continue;
    for (int x = old_m.x0; x < old_m.x1; ++x) {
      const std::size_t p = std::size_t(y) * W + x;
      for (std::size_t i = buffer.offset[p]; i < buffer.offset[p + 1]; ++i)
        if (buffer.material[i] == m) {
          m_rect = m_rect.Union({x, y, x + 1, y + 1});
          break;
        }
    }
  }
  // Room first, so that the splices cannot fail half-way and leave the buffer broken.
  const std::size_t n = band.num_segments();
  ForEachSegmentField([&](auto& array) { ReserveSplice(array, first, last, n); }, buffer);
  if (buffer.shade_moments) ReserveSplice(buffer.moment, first, last, n);
  ForEachSegmentField([&](auto& array, const auto& with) { Splice(array, first, last, with); },
                      buffer, band);
  if (buffer.shade_moments) Splice(buffer.moment, first, last, band.moment);
  SpliceOffsets(buffer.offset, p0, p1, band.offset);
  buffer.material_rects[index] = m_rect;
  for (const RowOut& r : rows) {
    stats_.samples += r.cast.samples;
    stats_.uniform_samples += r.cast.uniform;
    stats_.skipped_samples += r.cast.skipped;
    stats_.rays += r.rays;
  }
  const std::uint64_t from = buffer.revision;
  buffer.revision = NewBufferRevision();
  if (from == 0) {  // an unknown revision starts no chain
    buffer.edits.clear();
  } else {
    if (buffer.edits.size() >= SuperZBuffer::kMaxEdits) buffer.edits.erase(buffer.edits.begin());
    buffer.edits.push_back({from, buffer.revision, rect});
  }
  stats_.recast_rect = rect;
  stats_.seconds = std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace superz
