// Implements app/viewer.h with GLFW. The window's GL goes only through pointers from
// glfwGetProcAddress (GLFW_INCLUDE_NONE: no gl* declaration is even visible here), because
// libOSMesa, which the FrameRenderer rasterizes with, exports the gl* symbols itself
// (DESIGN.md §6). Both contexts live on this thread: the window's is made current again after
// every RenderFrame, through a release first, since a driver may skip re-binding a context it
// believes is still current while OSMesa's was bound in between.

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "app/hud_tracker.h"
#include "app/picture_canvas.h"
#include "app/run_hud.h"
#include "app/viewer.h"
#include "superz/base/check.h"
#include "superz/devices/virtual_device.h"
#include "superz/render/output_image.h"
#include "superz/render/srgb.h"
#include "superz/sim/haptic_step.h"
#include "superz/sim/scene_runtime.h"
#include "superz/sim/sim_state.h"

namespace superz {
namespace {

using Clock = std::chrono::steady_clock;

// The few GL 1.x names the window needs (values from the GL specification).
using GLenum = unsigned int;
using GLuint = unsigned int;
using GLint = int;
using GLsizei = int;
using GLbitfield = unsigned int;
using GLfloat = float;
constexpr GLenum kGlTexture2D = 0x0DE1;
constexpr GLenum kGlRgba = 0x1908;
constexpr GLenum kGlRgba8 = 0x8058;
constexpr GLenum kGlUnsignedByte = 0x1401;
constexpr GLbitfield kGlColorBufferBit = 0x4000;
constexpr GLenum kGlQuads = 0x0007;
constexpr GLenum kGlTextureMinFilter = 0x2801;
constexpr GLenum kGlTextureMagFilter = 0x2800;
constexpr GLenum kGlTextureWrapS = 0x2802;
constexpr GLenum kGlTextureWrapT = 0x2803;
constexpr GLenum kGlClampToEdge = 0x812F;
constexpr GLenum kGlNearest = 0x2600;
constexpr GLenum kGlUnpackAlignment = 0x0CF5;
constexpr GLenum kGlPackAlignment = 0x0D05;
constexpr GLenum kGlBack = 0x0405;
constexpr GLenum kGlTextureEnv = 0x2300;
constexpr GLenum kGlTextureEnvMode = 0x2200;
constexpr GLenum kGlReplace = 0x1E01;
constexpr GLenum kGlNoError = 0;

// The window context's functions, loaded once it is current.
struct WindowGl {
  void (*Viewport)(GLint, GLint, GLsizei, GLsizei) = nullptr;
  void (*ClearColor)(GLfloat, GLfloat, GLfloat, GLfloat) = nullptr;
  void (*Clear)(GLbitfield) = nullptr;
  void (*GenTextures)(GLsizei, GLuint*) = nullptr;
  void (*DeleteTextures)(GLsizei, const GLuint*) = nullptr;
  void (*BindTexture)(GLenum, GLuint) = nullptr;
  void (*TexImage2D)(GLenum, GLint, GLint, GLsizei, GLsizei, GLint, GLenum, GLenum,
                     const void*) = nullptr;
  void (*TexSubImage2D)(GLenum, GLint, GLint, GLint, GLsizei, GLsizei, GLenum, GLenum,
                        const void*) = nullptr;
  void (*TexParameteri)(GLenum, GLenum, GLint) = nullptr;
  void (*TexEnvi)(GLenum, GLenum, GLint) = nullptr;
  void (*Enable)(GLenum) = nullptr;
  void (*Begin)(GLenum) = nullptr;
  void (*End)() = nullptr;
  void (*TexCoord2f)(GLfloat, GLfloat) = nullptr;
  void (*Vertex2f)(GLfloat, GLfloat) = nullptr;
  void (*ReadBuffer)(GLenum) = nullptr;
  void (*ReadPixels)(GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, void*) = nullptr;
  void (*PixelStorei)(GLenum, GLint) = nullptr;
  void (*Finish)() = nullptr;
  GLenum (*GetError)() = nullptr;

  template <typename F>
  static void Load(F* f, const char* name) {
    *f = reinterpret_cast<F>(glfwGetProcAddress(name));
    if (!*f) throw std::runtime_error(std::string("viewer: the window's GL has no ") + name);
  }
  void LoadAll() {
    Load(&Viewport, "glViewport");
    Load(&ClearColor, "glClearColor");
    Load(&Clear, "glClear");
    Load(&GenTextures, "glGenTextures");
    Load(&DeleteTextures, "glDeleteTextures");
    Load(&BindTexture, "glBindTexture");
    Load(&TexImage2D, "glTexImage2D");
    Load(&TexSubImage2D, "glTexSubImage2D");
    Load(&TexParameteri, "glTexParameteri");
    Load(&TexEnvi, "glTexEnvi");
    Load(&Enable, "glEnable");
    Load(&Begin, "glBegin");
    Load(&End, "glEnd");
    Load(&TexCoord2f, "glTexCoord2f");
    Load(&Vertex2f, "glVertex2f");
    Load(&ReadBuffer, "glReadBuffer");
    Load(&ReadPixels, "glReadPixels");
    Load(&PixelStorei, "glPixelStorei");
    Load(&Finish, "glFinish");
    Load(&GetError, "glGetError");
  }
};

std::string& LastGlfwError() {
  static std::string error;
  return error;
}

void OnGlfwError(int code, const char* description) {
  LastGlfwError() = std::to_string(code) + ": " + (description ? description : "");
}

// Where the image lies in a width × height window: the largest rectangle of the image's aspect,
// centred (x0, y0 from the top left), so a resized window letterboxes instead of stretching.
struct ImageArea {
  int x0 = 0, y0 = 0, width = 1, height = 1;
};
ImageArea FitImage(int image_width, int image_height, int width, int height) {
  const double s = std::min(double(width) / image_width, double(height) / image_height);
  ImageArea a;
  a.width = std::max(1, int(std::lround(image_width * s)));
  a.height = std::max(1, int(std::lround(image_height * s)));
  a.x0 = (width - a.width) / 2;
  a.y0 = (height - a.height) / 2;
  return a;
}

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

struct Viewer::Impl {
  Impl(const SceneModel& s, const ViewerOptions& o) : scene(s), options(o) {}
  // Here rather than in ~Viewer, so that a constructor that throws closes the window too.
  ~Impl() {
    state.reset();  // the OSMesa context goes before the window's
    if (window) {
      glfwMakeContextCurrent(window);
      if (texture) gl.DeleteTextures(1, &texture);
      glfwMakeContextCurrent(nullptr);
      glfwDestroyWindow(window);
    }
    if (glfw_initialised) glfwTerminate();
  }

  void OpenWindow();
  void Restarted();
  void MakeWindowCurrent();
  void AdvanceClock(double dt);
  void Upload(const Image& image);
  void UploadBare(const Image& image);
  void UploadWithHud(const Image& image);
  void ResizeTexture(int width, int height);
  void Draw();
  void CheckGl(const char* what);

  const Camera& camera() const { return runtime->camera(); }

  const SceneModel& scene;
  ViewerOptions options;
  std::unique_ptr<SceneRuntime> runtime;  // the lists, cast once
  std::unique_ptr<SimState> state;        // frames, device (null: the probe stays put), proxies
  std::vector<MaterialLook> looks;        // as the keys left them

  VirtualDevice* virtual_device = nullptr;           // the state's device, when virtual
  Eigen::Vector3d hand_W = Eigen::Vector3d::Zero();  // virtual device's hand target, mm

  bool glfw_initialised = false;
  GLFWwindow* window = nullptr;
  WindowGl gl;
  GLuint texture = 0;
  int texture_width = 0, texture_height = 0;  // the frame, and the HUD strip when shown
  std::vector<std::uint8_t> texels;           // the texture: 8-bit sRGB RGBA
  std::vector<float> shown;  // without the HUD: the linear image those texels came from
  bool hud = true;
  std::unique_ptr<HudTracker> hud_tracker;    // what the HUD says, from the haptic steps
  std::unique_ptr<PictureCanvas> hud_canvas;  // the frame with the HUD drawn on it
  FrameHud last_hud;                          // what the HUD showed last
  bool dragging = false;
  bool quit = false;
  Clock::time_point last_step;
  Clock::time_point last_title;
  ViewerStatus status;
};

void Viewer::Impl::OpenWindow() {
  glfwSetErrorCallback(OnGlfwError);
  if (!glfwInit())
    throw std::runtime_error("viewer: GLFW could not start (" + LastGlfwError() +
                             "); headless: xvfb-run -a superz view ...");
  glfw_initialised = true;
  const int w = scene.description.camera.width;
  const int h = scene.description.camera.height + (hud ? kHudHeight : 0);
  int scale = options.scale;
  if (scale <= 0) scale = options.frames > 0 ? 1 : std::max(1, 512 / std::max(w, h));
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  glfwWindowHint(GLFW_DOUBLEBUFFER, GLFW_TRUE);
  // The default (any profile, version 1.0) gets a compatibility context: glBegin/glEnd suffice.
  window = glfwCreateWindow(w * scale, h * scale, "superz view", nullptr, nullptr);
  if (!window)
    throw std::runtime_error("viewer: GLFW could not open a " + std::to_string(w * scale) + "x" +
                             std::to_string(h * scale) + " window (" + LastGlfwError() + ")");
  glfwMakeContextCurrent(window);
  gl.LoadAll();
  glfwSwapInterval(options.frames > 0 ? 0 : 1);

  gl.GenTextures(1, &texture);
  gl.BindTexture(kGlTexture2D, texture);
  gl.TexParameteri(kGlTexture2D, kGlTextureMinFilter, GLint(kGlNearest));
  gl.TexParameteri(kGlTexture2D, kGlTextureMagFilter, GLint(kGlNearest));
  gl.TexParameteri(kGlTexture2D, kGlTextureWrapS, GLint(kGlClampToEdge));
  gl.TexParameteri(kGlTexture2D, kGlTextureWrapT, GLint(kGlClampToEdge));
  gl.TexEnvi(kGlTextureEnv, kGlTextureEnvMode, GLint(kGlReplace));
  gl.PixelStorei(kGlUnpackAlignment, 1);
  gl.PixelStorei(kGlPackAlignment, 1);
  ResizeTexture(w, h);
  CheckGl("creating the texture");
}

// Texels opaque black at the new size; the next upload converts every pixel.
void Viewer::Impl::ResizeTexture(int width, int height) {
  texture_width = width;
  texture_height = height;
  texels.assign(std::size_t(width) * std::size_t(height) * 4, 0);
  for (std::size_t i = 3; i < texels.size(); i += 4) texels[i] = 255;
  shown.clear();
  gl.BindTexture(kGlTexture2D, texture);
  gl.TexImage2D(kGlTexture2D, 0, GLint(kGlRgba8), width, height, 0, kGlRgba, kGlUnsignedByte,
                texels.data());
}

// After the state made its device anew: the clock back to 0 and the hand where the device is.
void Viewer::Impl::Restarted() {
  status.time = 0;
  hud_tracker->Reset();
  HapticDevice* device = state->device();
  virtual_device = dynamic_cast<VirtualDevice*>(device);
  if (!device) return;
  hand_W = device->position();
  if (virtual_device) virtual_device->SetHandTarget(hand_W, device->rotation());
}

void Viewer::Impl::MakeWindowCurrent() {
  // Release first: OSMesa's context was bound since, behind GLFW's (and GLX's) back.
  glfwMakeContextCurrent(nullptr);
  glfwMakeContextCurrent(window);
}

void Viewer::Impl::AdvanceClock(double dt) {
  if (!status.paused) status.time += dt;
  // The haptic steps up to the clock, as the run loop does (its frame 0 also takes one step).
  state->StepHapticsUntil(status.time,
                          [this](const HapticRecord& r) { hud_tracker->HapticStep(r); });
}

void Viewer::Impl::Upload(const Image& image) {
  const int height = image.height + (hud ? kHudHeight : 0);
  if (image.width != texture_width || height != texture_height) ResizeTexture(image.width, height);
  if (hud)
    UploadWithHud(image);
  else
    UploadBare(image);
}

// The display `run`'s preview draws (run_hud.h), drawn by the same code on the whole texture.
void Viewer::Impl::UploadWithHud(const Image& image) {
  if (!hud_canvas)
    hud_canvas =
        std::make_unique<PictureCanvas>(texture_width, texture_height, Eigen::Vector3f::Zero());
  HapticDevice* device = state->device();
  last_hud = hud_tracker->Frame(status.time, state->ProbePose().translation(),
                                device ? &device->counters() : nullptr);
  DrawFrameWithHud(*hud_canvas, image, last_hud, camera());
  const std::vector<std::uint8_t> rgb = hud_canvas->Rgb8();
  for (std::size_t i = 0, j = 0; i < rgb.size(); i += 3, j += 4)
    std::memcpy(&texels[j], &rgb[i], 3);
  gl.BindTexture(kGlTexture2D, texture);
  gl.TexSubImage2D(kGlTexture2D, 0, 0, 0, texture_width, texture_height, kGlRgba, kGlUnsignedByte,
                   texels.data());
}

void Viewer::Impl::UploadBare(const Image& image) {
  // Only pixels that changed are converted (the frame renderer touches its dirty rectangles).
  bool changed = shown.size() != image.rgba.size();
  if (changed) shown.assign(image.rgba.size(), -1.0f);
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    if (std::memcmp(&shown[i], &image.rgba[i], 3 * sizeof(float)) == 0) continue;
    for (int c = 0; c < 3; ++c) texels[i + c] = EncodeSrgb8(image.rgba[i + c]);
    std::memcpy(&shown[i], &image.rgba[i], 3 * sizeof(float));
    changed = true;
  }
  if (!changed) return;
  gl.BindTexture(kGlTexture2D, texture);
  gl.TexSubImage2D(kGlTexture2D, 0, 0, 0, image.width, image.height, kGlRgba, kGlUnsignedByte,
                   texels.data());
}

void Viewer::Impl::Draw() {
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window, &fw, &fh);
  gl.Viewport(0, 0, fw, fh);
  gl.ClearColor(0, 0, 0, 1);
  gl.Clear(kGlColorBufferBit);
  const ImageArea a = FitImage(texture_width, texture_height, fw, fh);
  gl.Viewport(a.x0, fh - a.y0 - a.height, a.width, a.height);  // GL's y goes up
  gl.Enable(kGlTexture2D);
  gl.BindTexture(kGlTexture2D, texture);
  // Texel row 0 is the image's top row: it goes to the window's top (NDC y = +1).
  gl.Begin(kGlQuads);
  gl.TexCoord2f(0, 1);
  gl.Vertex2f(-1, -1);
  gl.TexCoord2f(1, 1);
  gl.Vertex2f(1, -1);
  gl.TexCoord2f(1, 0);
  gl.Vertex2f(1, 1);
  gl.TexCoord2f(0, 0);
  gl.Vertex2f(-1, 1);
  gl.End();
  CheckGl("drawing the frame");
}

void Viewer::Impl::CheckGl(const char* what) {
  const GLenum e = gl.GetError();
  if (e != kGlNoError)
    throw std::runtime_error(std::string("viewer: GL error 0x") + [e] {
      char hex[16];
      std::snprintf(hex, sizeof hex, "%04x", e);
      return std::string(hex);
    }() + " while " + what);
}

void Viewer::RequireCompiled() {}

Viewer::Viewer(const SceneModel& scene, const ViewerOptions& options)
    : impl_(std::make_unique<Impl>(scene, options)) {
  Impl& m = *impl_;
  m.hud = options.hud;
  m.OpenWindow();  // first: a missing display fails before the (long) cast

  m.runtime =
      std::make_unique<SceneRuntime>(scene, RuntimeOptions{.build = {.progress = CastProgress()}});
  m.looks = m.runtime->looks();
  m.hud_tracker = std::make_unique<HudTracker>(m.runtime->materials());
  HapticOptions haptics;
  haptics.wall_clock_deadlines = true;  // a live loop
  m.state = std::make_unique<SimState>(*m.runtime, haptics);
  m.Restarted();
  if (m.virtual_device)
    m.status.mode = "virtual (drag: move, scroll: depth)";
  else if (m.state->device())
    m.status.mode = scene.description.device->kind == DeviceKind::kTrajectory
                        ? "trajectory"
                        : ToString(scene.description.device->kind);
  else
    m.status.mode = scene.description.probe ? "fixed probe" : "no probe";

  // Callbacks reach the viewer through the window's user pointer (lambdas here may use Impl).
  glfwSetWindowUserPointer(m.window, this);
  // Characters, not key codes, for what is printed on the key (any keyboard layout).
  glfwSetKeyCallback(m.window, [](GLFWwindow* w, int key, int, int action, int) {
    Viewer* v = static_cast<Viewer*>(glfwGetWindowUserPointer(w));
    if (key == GLFW_KEY_ESCAPE && action == GLFW_PRESS) v->impl_->quit = true;
    if (key == GLFW_KEY_SPACE && action == GLFW_PRESS) v->TogglePause();
  });
  glfwSetCharCallback(m.window, [](GLFWwindow* w, unsigned int c) {
    Viewer* v = static_cast<Viewer*>(glfwGetWindowUserPointer(w));
    if (c == 'q' || c == 'Q') v->impl_->quit = true;
    if (c == 'r' || c == 'R') v->Restart();
    if (c == 'h' || c == 'H') v->ToggleHud();
    if (c == '+' || c == '=') v->ChangeTransparency(0.1);
    if (c == '-' || c == '_') v->ChangeTransparency(-0.1);
    if (c >= '1' && c <= '9') v->SelectMaterial(int(c - '1'));
  });
  glfwSetMouseButtonCallback(m.window, [](GLFWwindow* w, int button, int action, int) {
    Viewer* v = static_cast<Viewer*>(glfwGetWindowUserPointer(w));
    if (button != GLFW_MOUSE_BUTTON_LEFT) return;
    v->impl_->dragging = action == GLFW_PRESS;
    double x = 0, y = 0;
    glfwGetCursorPos(w, &x, &y);
    if (v->impl_->dragging) v->DragHandTo(x, y);
  });
  glfwSetCursorPosCallback(m.window, [](GLFWwindow* w, double x, double y) {
    Viewer* v = static_cast<Viewer*>(glfwGetWindowUserPointer(w));
    if (v->impl_->dragging) v->DragHandTo(x, y);
  });
  glfwSetScrollCallback(m.window, [](GLFWwindow* w, double, double dy) {
    static_cast<Viewer*>(glfwGetWindowUserPointer(w))->MoveHandInDepth(2.0 * dy);  // mm a notch
  });
  m.MakeWindowCurrent();
  m.last_step = m.last_title = Clock::now();
}

Viewer::~Viewer() = default;

bool Viewer::Step() {
  Impl& m = *impl_;
  if (m.quit || glfwWindowShouldClose(m.window)) return false;
  if (m.options.frames > 0 && m.status.frame >= m.options.frames) return false;
  const auto start = Clock::now();
  // Headless: the simulated clock (frame i at i / frame_rate, as `superz run`); else the wall's.
  double dt = m.options.frames > 0
                  ? (m.status.frame == 0 ? 0.0 : 1.0 / m.scene.description.sim.frame_rate)
                  : std::min(0.1, Since(m.last_step));
  m.last_step = start;
  m.AdvanceClock(dt);

  const FrameStats& s = m.state->RenderFrame();
  m.status.frame_ms = s.total_seconds * 1e3;
  m.MakeWindowCurrent();
  m.Upload(m.state->frame_renderer().image());
  m.Draw();
  glfwSwapBuffers(m.window);
  ++m.status.frame;
  m.status.loop_ms = Since(start) * 1e3;
  if (m.status.frame > 1) {
    const double n = double(m.status.frame - 1);
    m.status.mean_frame_ms += (m.status.frame_ms - m.status.mean_frame_ms) / n;
    m.status.mean_loop_ms += (m.status.loop_ms - m.status.mean_loop_ms) / n;
  }
  if (Since(m.last_title) > 0.25 || m.status.frame == 1) {
    glfwSetWindowTitle(m.window, StatusLine().c_str());
    m.last_title = Clock::now();
  }
  glfwPollEvents();
  return !m.quit && !glfwWindowShouldClose(m.window) &&
         (m.options.frames <= 0 || m.status.frame < m.options.frames);
}

int Viewer::Run() {
  while (Step()) {
  }
  if (!impl_->options.screenshot.empty()) WriteScreenshot(impl_->options.screenshot);
  return 0;
}

void Viewer::SelectMaterial(int index) {
  if (index >= 0 && index < int(impl_->looks.size())) impl_->status.material = index;
}

void Viewer::ChangeTransparency(double delta) {
  Impl& m = *impl_;
  if (m.looks.empty()) return;
  MaterialLook& look = m.looks[std::size_t(m.status.material)];
  look.transparency = std::clamp(look.transparency + delta, 0.0, 1.0);
  m.state->frame_renderer().SetLooks(m.looks);  // re-composite only: the lists stay
}

void Viewer::TogglePause() { impl_->status.paused = !impl_->status.paused; }

void Viewer::ToggleHud() {
  Impl& m = *impl_;
  m.hud = !m.hud;
  // The window keeps its size: the image shows letterboxed until the next upload redraws it.
  m.MakeWindowCurrent();
  m.Upload(m.state->frame_renderer().image());
}

bool Viewer::hud_shown() const { return impl_->hud; }
const FrameHud& Viewer::hud() const { return impl_->last_hud; }

void Viewer::Restart() {
  impl_->state->Restart();
  impl_->Restarted();
}

void Viewer::DragHandTo(double x, double y) {
  Impl& m = *impl_;
  if (!m.virtual_device) return;
  int ww = 1, wh = 1;
  glfwGetWindowSize(m.window, &ww, &wh);
  const Camera& camera = m.camera();
  // The frame is the texture's top: texture pixels are image pixels.
  const ImageArea a = FitImage(m.texture_width, m.texture_height, ww, wh);
  m.hand_W = camera.Unproject((x - a.x0) * m.texture_width / a.width,
                              (y - a.y0) * m.texture_height / a.height, camera.Depth(m.hand_W));
  m.virtual_device->SetHandTarget(m.hand_W, m.virtual_device->rotation());
}

void Viewer::MoveHandInDepth(double depth_mm) {
  Impl& m = *impl_;
  if (!m.virtual_device) return;
  m.hand_W += depth_mm * m.camera().forward();
  m.virtual_device->SetHandTarget(m.hand_W, m.virtual_device->rotation());
}

std::vector<std::uint8_t> Viewer::ReadFramebuffer(int* width, int* height) {
  Impl& m = *impl_;
  m.MakeWindowCurrent();
  m.Draw();  // the back buffer again, as the last swap showed it
  m.gl.Finish();
  int w = 0, h = 0;
  glfwGetFramebufferSize(m.window, &w, &h);
  std::vector<std::uint8_t> bottom_up(std::size_t(w) * std::size_t(h) * 4);
  m.gl.ReadBuffer(kGlBack);
  m.gl.PixelStorei(kGlPackAlignment, 1);
  m.gl.ReadPixels(0, 0, w, h, kGlRgba, kGlUnsignedByte, bottom_up.data());
  m.CheckGl("reading the framebuffer");
  std::vector<std::uint8_t> rows(bottom_up.size());
  const std::size_t row = std::size_t(w) * 4;
  for (int y = 0; y < h; ++y)
    std::memcpy(&rows[std::size_t(y) * row], &bottom_up[std::size_t(h - 1 - y) * row], row);
  *width = w;
  *height = h;
  return rows;
}

void Viewer::WriteScreenshot(const std::filesystem::path& path) {
  int w = 0, h = 0;
  const std::vector<std::uint8_t> rgba = ReadFramebuffer(&w, &h);
  // Back to linear so that the image writer's sRGB encoding gives these bytes again.
  float linear[256];
  for (int i = 0; i < 256; ++i) linear[i] = float(Srgb8ToLinear(std::uint8_t(i)));
  Image image(w, h);
  for (std::size_t i = 0; i < rgba.size(); i += 4) {
    for (int c = 0; c < 3; ++c) image.rgba[i + c] = linear[rgba[i + c]];
    image.rgba[i + 3] = 1.0f;
  }
  WriteOutputImage(path, image);
}

const FrameRenderer& Viewer::frame_renderer() const { return impl_->state->frame_renderer(); }
const ViewerStatus& Viewer::status() const { return impl_->status; }
Eigen::Isometry3d Viewer::probe_pose() const { return impl_->state->ProbePose(); }

double Viewer::transparency(int material) const {
  return impl_->looks.at(std::size_t(material)).transparency;
}

std::string Viewer::StatusLine() const {
  const Impl& m = *impl_;
  const ViewerStatus& s = m.status;
  char line[512];
  std::string material = "none";
  if (!m.looks.empty()) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%d %s t=%.1f", s.material + 1,
                  m.runtime->materials()[std::size_t(s.material)].name.c_str(),
                  m.looks[std::size_t(s.material)].transparency);
    material = buf;
  }
  std::snprintf(line, sizeof line,
                "superz view | %s%s | t %.2f s | frame %ld: %.2f ms render, %.2f ms total | "
                "material %s",
                s.mode.c_str(), s.paused ? " (paused)" : "", s.time, s.frame, s.frame_ms, s.loop_ms,
                material.c_str());
  return line;
}

}  // namespace superz
