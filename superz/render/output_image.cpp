#include "superz/render/output_image.h"

namespace superz {

void WriteOutputImage(const std::filesystem::path& path, const Image& image) {
  if (path.extension() != ".png") return WriteImage(path, image);
  Image opaque = image;
  for (std::size_t i = 3; i < opaque.rgba.size(); i += 4) opaque.rgba[i] = 1.0f;
  WriteImage(path, opaque);
}

}  // namespace superz
