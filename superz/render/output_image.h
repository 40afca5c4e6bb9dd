#pragma once

#include <filesystem>

#include "superz/render/image.h"

namespace superz {

/** Writes what a person looks at: a .png is opaque (the composite over the scene's background,
 * which the compositor already added); .pfm and .exr keep the linear RGBA with its alpha. */
void WriteOutputImage(const std::filesystem::path& path, const Image& image);

}  // namespace superz
