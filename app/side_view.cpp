#include "app/side_view.h"

namespace superz {

SideView::SideView(const SceneRuntime& runtime, const CameraSpec& spec) : camera_(spec) {
  SuperZBuilder builder(camera_, runtime.settings(),
                        {.progress = CastProgress("casting the side view")});
  buffer_ = builder.Build(runtime.materials());
  build_stats_ = builder.last_stats();
  renderer_ = std::make_unique<FrameRenderer>(camera_, runtime.settings(), buffer_, runtime.looks(),
                                              runtime.objects());
}

SideView::~SideView() = default;

const Image& SideView::Render(const Eigen::Isometry3d& X_WP) {
  if (renderer_->num_moving() > 0)
    renderer_->RenderFrame(X_WP);
  else
    renderer_->RenderFrame();
  return renderer_->image();
}

}  // namespace superz
