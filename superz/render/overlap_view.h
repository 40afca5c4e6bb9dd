#pragma once
// The super-z buffer as a colour-coded image (the paper's Fig. 15(k) and 16(d)): each pixel is
// coloured by how many segments lie along its ray, shaded from light (front) to dark (back) by the
// depth of its first segment.

#include <span>

#include "superz/render/image.h"
#include "superz/render/material_look.h"
#include "superz/render/superz_buffer.h"

namespace superz {

/** Colour of `overlaps` = (shown segments in a pixel's list) − 1: 0 → the first segment's
 * material colour; 1..6 → red, green, blue, yellow, cyan, magenta; above 6 → white. */
Eigen::Vector3f OverlapColour(int overlaps, const Eigen::Vector3f& material_colour);

/** Opaque image (alpha 1 where a pixel has a shown segment, 0 elsewhere); colour
 * OverlapColour × (1 − 0.75·(z − z_min)/(z_max − z_min)), z the pixel's first segment's z_front
 * and z_min, z_max their range over the image. Segments of materials with t = 0 are not counted.
 * Throws InputError as Compositor::Composite for bad looks. */
Image OverlapView(const SuperZBuffer& buffer, std::span<const MaterialLook> looks);

}  // namespace superz
