// A GL context that OSMesa refuses (a real refusal: Mesa's version override below the 3.3 core
// profile superz asks for), in a process of its own, since Mesa reads the override once a
// process.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <stdexcept>

#include "superz/render/gl_context.h"

namespace superz {
namespace {

#ifdef SUPERZ_HAS_OSMESA
TEST(GlContextFault, ARefusedContextIsAClearErrorAndCountsNothing) {
  ASSERT_EQ(::setenv("MESA_GL_VERSION_OVERRIDE", "2.1", 1), 0);
  const int alive = GlContext::contexts_alive(), created = GlContext::contexts_created();
  EXPECT_THAT([] { GlContext context(64, 64); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::AllOf(
                  ::testing::HasSubstr("OSMesa: could not create a core-profile 3.3 GL context"),
                  ::testing::HasSubstr("a scene without them needs none"))));
  EXPECT_EQ(GlContext::contexts_alive(), alive);  // nothing half made is left counted
  EXPECT_EQ(GlContext::contexts_created(), created);
}
#endif

}  // namespace
}  // namespace superz
