// Renders the concentric-spheres phantom (the paper's Fig. 28), makes the outer shell nearly
// transparent and re-composites the super-z lists — no ray is cast again — writing both images.
//   recomposite OUT_DIR      (writes OUT_DIR/before.png and OUT_DIR/after.png)
#include <Eigen/Core>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <vector>

#include <superz/geometry/phantom.h>
#include <superz/render/camera.h>
#include <superz/render/compositor.h>
#include <superz/render/image.h>
#include <superz/render/material.h>
#include <superz/render/render_settings.h>
#include <superz/render/superz_builder.h>

int main(int argc, char** argv) try {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path out = argv[1];
  std::filesystem::create_directories(out);

  // The phantom: three nested spheres in a 96³ grid of 1 mm voxels.
  superz::PhantomSpec spec;
  spec.kind = superz::PhantomKind::kSpheres;
  spec.size = Eigen::Vector3i::Constant(96);
  const superz::Phantom phantom = superz::MakePhantom(spec);

  // One render material per phantom material: its occupancy, a colour, an opacity per mm.
  const Eigen::Vector3f colours[] = {
      {0.95f, 0.85f, 0.60f}, {0.55f, 0.75f, 0.95f}, {0.90f, 0.50f, 0.45f}};
  const double opacities[] = {0.5, 0.3, 0.15};
  std::vector<superz::RenderMaterial> materials;
  for (std::size_t m = 0; m < phantom.materials.size(); ++m) {
    superz::RenderMaterial r;
    r.name = phantom.materials[m].name;
    r.field = std::make_shared<superz::ScalarVolume>(phantom.materials[m].occupancy);
    r.color = colours[m % 3];
    r.opacity = opacities[m % 3];
    materials.push_back(std::move(r));
  }

  // Orthographic, along +y, framed on the grid.
  const double L = spec.size.x() * spec.spacing.x();
  const Eigen::Vector3d c = Eigen::Vector3d::Constant(0.5 * (L - spec.spacing.x()));
  superz::CameraSpec cs;
  cs.from = c - Eigen::Vector3d(0, 2 * L, 0);
  cs.at = c;
  cs.up = {0, 0, 1};
  cs.view_width = 1.05 * L;
  cs.width = cs.height = 256;
  cs.near = L;
  cs.far = 3 * L;
  const superz::Camera camera(cs);

  // Ray-cast once into the super-z lists, composite them.
  const superz::RenderSettings settings;
  superz::SuperZBuilder builder(camera, settings);
  const superz::SuperZBuffer buffer = builder.Build(materials);
  superz::Compositor compositor;
  const std::vector<superz::MaterialLook> before = superz::LooksOf(materials);
  superz::Image image;
  compositor.Composite(buffer, before, settings, image);
  superz::WriteImage(out / "before.png", image);

  // The outermost material nearly hidden: only the pixels it covers are composited again.
  std::vector<superz::MaterialLook> after = before;
  after.back().transparency = 0.1;
  const superz::PixelRect changed = superz::ChangedRect(buffer, before, after);
  const superz::CompositeStats stats =
      compositor.Composite(buffer, after, settings, changed, image);
  superz::WriteImage(out / "after.png", image);

  std::printf(
      "built the lists in %.2f s; '%s' transparency %.1f -> %.1f; re-composited %s (%ld "
      "of %d pixels): %s\n",
      builder.last_stats().seconds, materials.back().name.c_str(), before.back().transparency,
      after.back().transparency, changed.ToString().c_str(), changed.area(),
      camera.width() * camera.height(), stats.ToString().c_str());
  std::printf("wrote %s and %s\n", (out / "before.png").c_str(), (out / "after.png").c_str());
  return changed.empty() ? 1 : 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "recomposite: %s\n", e.what());
  return 1;
}
