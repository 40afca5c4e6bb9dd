#include "superz/base/check.h"
#include "superz/render/gl_context.h"

namespace superz {

struct GlContext::Impl {};

GlContext::GlContext(int, int) {
  throw NotCompiledError(
      "superz was built without OSMesa (SUPERZ_WITH_OSMESA=OFF): cannot create a GL context");
}
GlContext::~GlContext() = default;
void GlContext::MakeCurrent() {}

}  // namespace superz
