#include "superz/base/check.h"
#include "superz/render/rasterizer.h"

namespace superz {

struct Rasterizer::Impl {
  Camera camera;
  std::vector<MeshObject> objects;
};

Rasterizer::Rasterizer(const Camera&, const Eigen::Vector3d&, std::vector<MeshObject>,
                       const RasterizerOptions&) {
  throw NotCompiledError(
      "superz was built without OSMesa (SUPERZ_WITH_OSMESA=OFF): cannot rasterize geometry");
}
Rasterizer::~Rasterizer() = default;
const Camera& Rasterizer::camera() const { return impl_->camera; }
int Rasterizer::num_objects() const { return 0; }
const MeshObject& Rasterizer::object(int i) const { return impl_->objects.at(i); }
void Rasterizer::SetMaterial(int, const MeshMaterial&) {}
int Rasterizer::layers_needed() const { return 1; }
void Rasterizer::Rasterize(std::span<const Eigen::Isometry3d>, const PixelRect&, FragmentLayers*) {}

}  // namespace superz
