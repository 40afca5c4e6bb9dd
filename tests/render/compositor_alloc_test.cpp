// The per-frame re-composite of a rectangle allocates nothing once the Compositor has warmed up
// (STYLE.md §5). This executable replaces the global operator new to count allocations.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "superz/render/compositor.h"
#include "superz/render/superz_builder.h"
#include "tests/allocation_counter.h"
#include "tests/support/analytic_volumes.h"
#include "tests/support/test_cameras.h"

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
  for (CompositeMode mode : {CompositeMode::kExact, CompositeMode::kPaper}) c.Reserve(b, mode);
  const PixelRect rect{3, 4, 20, 22};
  for (CompositeMode mode : {CompositeMode::kExact, CompositeMode::kPaper}) {
    st.mode = mode;
    const long before = superz::testing::Allocations();
    for (int i = 0; i < 3; ++i) {
      looks[0].transparency = 0.3 * (i + 1);
      const CompositeStats s = c.Composite(b, looks, st, rect, im);
      if (mode == CompositeMode::kExact) {
        EXPECT_GT(s.tidied_pixels, 0u);
      }
    }
    EXPECT_EQ(superz::testing::Allocations() - before, 0) << ToString(mode);
  }
  // Without Reserve, the first call may allocate, the next ones do not.
  Compositor fresh;
  st.mode = CompositeMode::kExact;
  const long first = superz::testing::Allocations();
  fresh.Composite(b, looks, st, rect, im);
  EXPECT_GT(superz::testing::Allocations() - first, 0);  // the counter sees the scratch growing
  const long before = superz::testing::Allocations();
  fresh.Composite(b, looks, st, rect, im);
  EXPECT_EQ(superz::testing::Allocations() - before, 0);
}

}  // namespace
}  // namespace superz
