#include "superz/render/gl_context.h"

#include <atomic>

namespace superz {
namespace gl_context_internal {
// Shared by the OSMesa and the stub implementations.
std::atomic<int> created{0};
std::atomic<int> alive{0};
}  // namespace gl_context_internal

int GlContext::contexts_created() { return gl_context_internal::created.load(); }
int GlContext::contexts_alive() { return gl_context_internal::alive.load(); }

}  // namespace superz
