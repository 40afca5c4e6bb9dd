// app/viewer.h without GLFW: every entry point says the viewer was not compiled.
#include "app/viewer.h"
#include "superz/base/check.h"

namespace superz {
namespace {

[[noreturn]] void NotCompiled() {
  throw NotCompiledError("superz was built without the viewer (SUPERZ_WITH_VIEWER=OFF)");
}

}  // namespace

struct Viewer::Impl {};

void Viewer::RequireCompiled() { NotCompiled(); }
Viewer::Viewer(const SceneModel&, const ViewerOptions&) { NotCompiled(); }
Viewer::~Viewer() = default;
int Viewer::Run() { NotCompiled(); }
bool Viewer::Step() { NotCompiled(); }
void Viewer::SelectMaterial(int) { NotCompiled(); }
void Viewer::ChangeTransparency(double) { NotCompiled(); }
void Viewer::TogglePause() { NotCompiled(); }
void Viewer::ToggleHud() { NotCompiled(); }
bool Viewer::hud_shown() const { NotCompiled(); }
const FrameHud& Viewer::hud() const { NotCompiled(); }
void Viewer::Restart() { NotCompiled(); }
void Viewer::DragHandTo(double, double) { NotCompiled(); }
void Viewer::MoveHandInDepth(double) { NotCompiled(); }
std::vector<std::uint8_t> Viewer::ReadFramebuffer(int*, int*) { NotCompiled(); }
void Viewer::WriteScreenshot(const std::filesystem::path&) { NotCompiled(); }
const FrameRenderer& Viewer::frame_renderer() const { NotCompiled(); }
const ViewerStatus& Viewer::status() const { NotCompiled(); }
Eigen::Isometry3d Viewer::probe_pose() const { NotCompiled(); }
std::string Viewer::StatusLine() const { NotCompiled(); }
double Viewer::transparency(int) const { NotCompiled(); }

}  // namespace superz
