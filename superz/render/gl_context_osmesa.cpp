#include <GL/osmesa.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "superz/render/gl_context.h"

namespace superz {
namespace gl_context_internal {
extern std::atomic<int> created;
extern std::atomic<int> alive;
}  // namespace gl_context_internal

struct GlContext::Impl {
  OSMesaContext context = nullptr;
  std::vector<std::uint8_t> buffer;  // the default framebuffer, unused but required by OSMesa
  int width = 0, height = 0;
};

GlContext::GlContext(int width, int height) : impl_(std::make_unique<Impl>()) {
  // llvmpipe hands even a small dirty rectangle to its worker threads; that hand-off costs more
  // than the drawing and makes frame times swing 2x under load. Rasterize on the calling thread
  // unless the user asked otherwise (llvmpipe reads this when its first context is made).
  setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->context)
    throw std::runtime_error(
        "OSMesa: could not create a core-profile 3.3 GL context (Mesa's llvmpipe or softpipe "
        "provides one; check MESA_GL_VERSION_OVERRIDE and GALLIUM_DRIVER); it is needed to "
        "rasterize the scene's probe and surfaces, a scene without them needs none");
  // Drawing goes to framebuffer objects; a 1x1 default framebuffer keeps switching between
  // contexts cheap (OSMesa re-binds the whole default buffer on every switch).
  impl_->width = std::min(width, 1);
  impl_->height = std::min(height, 1);
  impl_->buffer.assign(4, 0);
  ++gl_context_internal::created;
  ++gl_context_internal::alive;
  MakeCurrent();
}

GlContext::~GlContext() {
  if (impl_ && impl_->context) {
    OSMesaDestroyContext(impl_->context);
    --gl_context_internal::alive;
  }
}

void GlContext::MakeCurrent() {
  // Always re-bind: a window's GL (GLFW/GLX) may have been made current on this thread since,
  // and OSMesa would still report its own context as current.
  if (!OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, impl_->width,
                         impl_->height))
    throw std::runtime_error("OSMesa: could not make the context current (" +
                             std::to_string(impl_->width) + "x" + std::to_string(impl_->height) +
                             ")");
}

}  // namespace superz
