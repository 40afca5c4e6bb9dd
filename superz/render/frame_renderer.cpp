#include "superz/render/frame_renderer.h"

#include <chrono>

#include "superz/base/check.h"

namespace superz {
namespace {

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::string FrameStats::ToString() const {
  return "frame " + std::to_string(frame) + " (" + superz::ToString(merge) + " merge) " +
         rect.ToString() + ": " + std::to_string(pixels) + " pixels, " + std::to_string(segments) +
         " segments, " + std::to_string(fragments) + " fragments, " + std::to_string(layers) +
         " layers; rasterize " + std::to_string(rasterize_seconds * 1e3) + " ms, merge " +
         std::to_string(merge_seconds * 1e3) + " ms, total " + std::to_string(total_seconds * 1e3) +
         " ms";
}

FrameRenderer::FrameRenderer(const Camera& camera, const RenderSettings& settings,
                             const SuperZBuffer& buffer, std::vector<MaterialLook> looks,
                             std::vector<MeshObject> objects, const FrameRendererOptions& options)
    : camera_(camera),
      settings_(settings),
      buffer_(buffer),
      looks_(std::move(looks)),
      objects_(std::move(objects)),
      merger_(buffer, options.rasterizer.max_layers),
      image_(camera.width(), camera.height()) {
  if (buffer.width != camera.width() || buffer.height != camera.height())
    throw InputError("frame renderer: buffer is " + std::to_string(buffer.width) + "x" +
                     std::to_string(buffer.height) + ", the camera " +
                     std::to_string(camera.width()) + "x" + std::to_string(camera.height()));
  if (looks_.size() < buffer.material_rects.size())
    throw InputError("frame renderer: " + std::to_string(looks_.size()) +
                     " material looks for a buffer of " +
                     std::to_string(buffer.material_rects.size()) + " materials");
  ValidateLooks(looks_);
  for (const MeshObject& o : objects_) {
    poses_.push_back(o.X_WB);
    num_moving_ += o.moving;
  }
  // The scene decides: no geometry, no GL context (DESIGN.md §9).
  if (!objects_.empty())
    rasterizer_ = std::make_unique<Rasterizer>(camera, settings.light_direction, objects_,
                                               options.rasterizer);
  // With geometry the merger composites (its own compositor): one layout of the buffer, not two.
  if (!rasterizer_) compositor_.Reserve(buffer, settings.mode);
}

FrameRenderer::~FrameRenderer() = default;

PixelRect FrameRenderer::MovingRect() const {
  PixelRect r;
  for (std::size_t i = 0; i < objects_.size(); ++i)
    if (objects_[i].moving) r = r.Union(ScreenRect(camera_, *objects_[i].mesh, poses_[i]));
  return r;
}

const FrameStats& FrameRenderer::RenderFrame(std::span<const Eigen::Isometry3d> X_WB_moving) {
  const auto t0 = std::chrono::steady_clock::now();
  if (X_WB_moving.size() != std::size_t(num_moving_))
    throw InputError("frame renderer: " + std::to_string(X_WB_moving.size()) + " poses for " +
                     std::to_string(num_moving_) + " moving objects");
  for (std::size_t i = 0, m = 0; i < objects_.size(); ++i)
    if (objects_[i].moving) poses_[i] = X_WB_moving[m++];
  const PixelRect full = PixelRect::Full(camera_.width(), camera_.height());
  const PixelRect now = MovingRect();
  const PixelRect dirty = first_ ? full : now.Union(last_rect_).Union(pending_).Intersect(full);

  stats_ = FrameStats{};
  stats_.frame = frame_;
  stats_.merge = settings_.merge;
  if (rasterizer_) {
    const auto t_raster = std::chrono::steady_clock::now();
    rasterizer_->Rasterize(poses_, dirty, &fragments_);
    stats_.rasterize_seconds = Since(t_raster);
    stats_.layers = fragments_.layers;
    const auto t_merge = std::chrono::steady_clock::now();
    const MergeStats m = merger_.Merge(buffer_, looks_, settings_, fragments_, dirty, image_);
    stats_.merge_seconds = Since(t_merge);
    stats_.rect = m.rect;
    stats_.pixels = m.pixels;
    stats_.segments = m.segments;
    stats_.fragments = m.fragments;
  } else {
    const auto t_merge = std::chrono::steady_clock::now();
    const CompositeStats c = compositor_.Composite(buffer_, looks_, settings_, dirty, image_);
    stats_.merge_seconds = Since(t_merge);
    stats_.rect = c.rect;
    stats_.pixels = std::size_t(c.rect.area());
    // The compositor stops early per pixel; count the lists it was given.
    for (int y = c.rect.y0; y < c.rect.y1; ++y)
      stats_.segments += buffer_.offset[std::size_t(y) * buffer_.width + c.rect.x1] -
                         buffer_.offset[std::size_t(y) * buffer_.width + c.rect.x0];
  }
  last_rect_ = now;
  pending_ = {};
  first_ = false;
  ++frame_;
  stats_.total_seconds = Since(t0);
  return stats_;
}

const FrameStats& FrameRenderer::RenderFrame(const Eigen::Isometry3d& X_WP) {
  return RenderFrame(std::span(&X_WP, 1));
}

const FrameStats& FrameRenderer::RenderFrame() {
  return RenderFrame(std::span<const Eigen::Isometry3d>());
}

void FrameRenderer::SetLooks(std::vector<MaterialLook> looks) {
  ValidateLooks(looks);
  if (looks.size() < buffer_.material_rects.size())
    throw InputError("frame renderer: " + std::to_string(looks.size()) +
                     " material looks for a buffer of " +
                     std::to_string(buffer_.material_rects.size()) + " materials");
  Invalidate(ChangedRect(buffer_, looks_, looks));
  looks_ = std::move(looks);
}

void FrameRenderer::SetObjectMaterial(int i, const MeshMaterial& material) {
  objects_.at(std::size_t(i)).material = material;
  if (rasterizer_) rasterizer_->SetMaterial(i, material);
  Invalidate(PixelRect::Full(camera_.width(), camera_.height()));
}

void FrameRenderer::BufferChanged(const PixelRect& rect) {
  merger_.SetBuffer(buffer_);
  if (!rasterizer_) compositor_.Reserve(buffer_, settings_.mode);
  // The paper planes may have moved: its merge must redo the whole image.
  Invalidate(settings_.merge == MergeMethod::kPaper && rasterizer_
                 ? PixelRect::Full(camera_.width(), camera_.height())
                 : rect);
}

void FrameRenderer::Invalidate(const PixelRect& rect) { pending_ = pending_.Union(rect); }

}  // namespace superz
