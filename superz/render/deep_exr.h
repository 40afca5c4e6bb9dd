#pragma once
// The super-z buffer as a deep OpenEXR image (DESIGN.md §4): one volumetric deep sample per
// segment with channels Z, ZBack (mm from the near plane), premultiplied R, G, B, A (exact-mode
// looks: A = 1 − e^(−tτ), colour = A·k), so deep-compositing tools can read it. Extra channels
// superz.tau, superz.diffuse, superz.specular (FLOAT), superz.material, superz.count (UINT), with
// shade moments superz.diffuse_t2, _t4, _t8 and superz.specular_t2, _t4, _t8 (FLOAT), plus header
// attributes superz.step and superz.materials make the import an exact round trip.

#include <filesystem>
#include <span>

#include "superz/render/material_look.h"
#include "superz/render/superz_buffer.h"

namespace superz {

struct DeepExrOptions {
  bool superz_channels = true;  // false: only the standard Z, ZBack, R, G, B, A
};

/** Writes `buffer` as a deep scanline EXR (ZIPS compression). `looks` (one per material) give the
 * RGBA channels. Throws InputError when the file cannot be written or looks are missing. */
void WriteDeepExr(const std::filesystem::path& path, const SuperZBuffer& buffer,
                  std::span<const MaterialLook> looks, const DeepExrOptions& options = {});

/** Reads a deep scanline EXR. A file written by WriteDeepExr comes back exactly. Another deep file
 * (needs Z and A; ZBack defaults to Z) becomes one grey material 0: τ = −log(1 − A),
 * shade_diffuse = mean(R, G, B), shade_specular = 0, each pixel's samples sorted by Z. Throws
 * InputError naming the file for an unreadable file or missing channels. */
SuperZBuffer ReadDeepExr(const std::filesystem::path& path);

}  // namespace superz
