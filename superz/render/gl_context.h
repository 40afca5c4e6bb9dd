#pragma once
// An offscreen OpenGL context (OSMesa), created only when a scene has geometry. RAII: the context
// lives as long as the object; copy and move are deleted. All GL calls of superz stay in render/
// *_osmesa.cpp files, so that a viewer linking GLFW calls its window's GL through
// glfwGetProcAddress pointers instead of libOSMesa's exported gl* symbols (DESIGN.md §6).

#include <memory>

namespace superz {

class GlContext {
 public:
  /** A core-profile 3.3 context rendering offscreen into framebuffer objects of up to
   * width × height (the default framebuffer is 1×1, unused). Throws NotCompiledError when superz
   * was built without OSMesa, std::runtime_error when OSMesa fails. */
  GlContext(int width, int height);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;
  GlContext(GlContext&&) = delete;
  GlContext& operator=(GlContext&&) = delete;

  /** Binds this context to the calling thread. */
  void MakeCurrent();

  /** GL contexts made by this process so far, and those alive now: a scene without geometry
   * must make none. */
  static int contexts_created();
  static int contexts_alive();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace superz
