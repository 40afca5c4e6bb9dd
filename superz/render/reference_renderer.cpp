#include "superz/render/reference_renderer.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "superz/base/check.h"
#include "superz/render/classification.h"
#include "superz/render/internal/material_sampler.h"
#include "superz/render/internal/parallel_rows.h"
#include "superz/render/internal/ray_samples.h"

namespace superz {

ReferenceRenderer::ReferenceRenderer(const Camera& camera, const RenderSettings& settings,
                                     ReferenceOptions options)
    : camera_(camera), settings_(settings), options_(options) {
  ValidateRenderSettings(settings_);
  if (camera_.width() > kMaxImageSide || camera_.height() > kMaxImageSide)
    throw InputError("image size " + std::to_string(camera_.width()) + "x" +
                     std::to_string(camera_.height()) + " exceeds the cap of " +
                     std::to_string(kMaxImageSide) + " pixels a side");
}

Image ReferenceRenderer::Render(const std::vector<RenderMaterial>& materials) {
  const std::vector<MaterialLook> looks = LooksOf(materials);
  return Render(materials, looks, settings_.mode);
}

Image ReferenceRenderer::Render(const std::vector<RenderMaterial>& materials,
                                std::span<const MaterialLook> looks, CompositeMode mode) {
  const auto start = std::chrono::steady_clock::now();
  ValidateLooks(looks);
  if (looks.size() < materials.size())
    throw InputError("reference: got " + std::to_string(looks.size()) + " looks for " +
                     std::to_string(materials.size()) + " materials");
  const double alpha_min = options_.apply_alpha_min ? settings_.alpha_min : 0.0;
  struct Active {
    std::unique_ptr<MaterialSampler> sampler;
    MaterialLook look;
  };
  std::vector<std::size_t> visible;
  for (std::size_t m = 0; m < materials.size(); ++m) {
    ValidateMaterial(materials[m], int(m));
    if (materials[m].shown() && looks[m].transparency > 0) visible.push_back(m);
  }
  // Each sampler builds its empty-space grid from a pass over its field: on both cores.
  std::vector<Active> act(visible.size());
  ParallelRows(0, int(visible.size()), ResolveThreads(options_.threads), [&](int i) {
    const std::size_t m = visible[std::size_t(i)];
    act[std::size_t(i)] = {std::make_unique<MaterialSampler>(materials[m], settings_, alpha_min),
                           looks[m]};
  });
  const int W = camera_.width(), H = camera_.height();
  Image image(W, H);
  const double et = settings_.early_termination, step = settings_.step;
  std::atomic<std::size_t> samples{0};

  ParallelRows(0, H, ResolveThreads(options_.threads), [&](int y) {
    std::vector<MaterialRayCursor> cursors;
    cursors.reserve(act.size());
    std::vector<RayDirectionTerms> terms(act.size());
    std::size_t n_samples = 0;
    for (int x = 0; x < W; ++x) {
      const Ray ray = camera_.PixelCentreRay(x, y);
      const double s_max = RayFarDistance(camera_, ray);
      long k_lo = std::numeric_limits<long>::max(), k_hi = -1;
      cursors.clear();
      for (std::size_t i = 0; i < act.size(); ++i) {
        const SampleRange& r =
            cursors.emplace_back(*act[i].sampler, ray, step, s_max, terms[i]).range();
        if (r.empty()) continue;
        k_lo = std::min(k_lo, r.k0);
        k_hi = std::max(k_hi, r.k1);
      }
      double A = 0, R = 0, G = 0, B = 0;
      auto over = [&](double a, double r, double g, double b) {
        const double w = 1.0 - A;
        R += w * r;
        G += w * g;
        B += w * b;
        A += w * a;
      };
      for (long k = k_lo; k <= k_hi && A < et; ++k) {
        // Exact mode: coincident materials merged by optical depth.
        double sum_tau = 0, tr = 0, tg = 0, tb = 0, inf_n = 0, ir = 0, ig = 0, ib = 0;
        for (std::size_t i = 0; i < act.size(); ++i) {
          MaterialRayCursor& cursor = cursors[i];
          if (k < cursor.range().k0 || k > cursor.range().k1) continue;
          if (cursor.NextCandidate(k) != k) continue;  // in an empty macro cell
          const double a = cursor.OpacityAt(k).alpha;
          ++n_samples;
          if (a <= 0.0 || a < alpha_min) continue;
          SampleClass s;
          s.alpha = a;
          cursor.Shade(k, s);
          const MaterialLook& L = act[i].look;
          const double t = L.transparency;
          const Eigen::Vector3d c = ShadedColor(L, s.diffuse, s.specular);
          const double cr = c.x(), cg = c.y(), cb = c.z();
          if (mode == CompositeMode::kPaper) {
            const double ta = t * a;
            over(ta, ta * cr, ta * cg, ta * cb);
          } else if (a >= 1.0) {
            inf_n += 1;
            ir += cr;
            ig += cg;
            ib += cb;
          } else {
            const double u = -t * std::log1p(-a);  // optical depth of α' = 1 − (1 − α)^t
            sum_tau += u;
            tr += u * cr;
            tg += u * cg;
            tb += u * cb;
          }
        }
        if (mode == CompositeMode::kExact) {
          if (inf_n > 0) {
            over(1.0, ir / inf_n, ig / inf_n, ib / inf_n);
          } else if (sum_tau > 0) {
            const double a = -std::expm1(-sum_tau), f = a / sum_tau;
            over(a, tr * f, tg * f, tb * f);
          }
        }
      }
      float* out = image.pixel(x, y);
      const double w = 1.0 - A;
      out[0] = float(R + w * settings_.background.x());
      out[1] = float(G + w * settings_.background.y());
      out[2] = float(B + w * settings_.background.z());
      out[3] = float(A);
    }
    samples += n_samples;
  });
  stats_.samples = samples;
  stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return image;
}

}  // namespace superz
