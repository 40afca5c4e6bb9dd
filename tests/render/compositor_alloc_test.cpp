// The per-frame re-composite of a rectangle allocates nothing once the Compositor has warmed up
// (STYLE.md §5). This executable replaces the global operator new to count allocations.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "render/compositor.h"
#include "render/superz_builder.h"
#include "render_test_scenes.h"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace superz {
namespace {

TEST(CompositorAllocation, RectangleRecompositeAllocatesNothing) {
  const std::vector<RenderMaterial> mats = testing::TwoBalls();
  const Camera camera = testing::CubeCamera(24.0, 24);
  RenderSettings st;
  st.delta = 0.0;  // long lists with overlapping (tidied) clusters
  const SuperZBuffer b = SuperZBuilder(camera, st).Build(mats);
  std::vector<MaterialLook> looks = LooksOf(mats);
  Compositor c;
  Image im(24, 24);
  c.Reserve(b);
  const PixelRect rect{3, 4, 20, 22};
  for (CompositeMode mode : {CompositeMode::kExact, CompositeMode::kPaper}) {
    st.mode = mode;
    const long before = g_allocations.load();
    for (int i = 0; i < 3; ++i) {
      looks[0].transparency = 0.3 * (i + 1);
      const CompositeStats s = c.Composite(b, looks, st, rect, im);
      if (mode == CompositeMode::kExact) {
        EXPECT_GT(s.tidied_pixels, 0u);
      }
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << ToString(mode);
  }
  // Without Reserve, the first call may allocate, the next ones do not.
  Compositor fresh;
  st.mode = CompositeMode::kExact;
  const long first = g_allocations.load();
  fresh.Composite(b, looks, st, rect, im);
  EXPECT_GT(g_allocations.load() - first, 0);  // the counter sees the scratch growing
  const long before = g_allocations.load();
  fresh.Composite(b, looks, st, rect, im);
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace superz
