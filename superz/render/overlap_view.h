#pragma once
// The super-z buffer as a colour-coded image (the paper's Fig. 15(k) and 16(d)): each pixel is
// coloured by how many segments lie along its ray, shaded from light (front) to dark (back) by the
// depth of its first segment.

#include <span>

#include "superz/render/image.h"
#include "superz/render/material_look.h"
#include "superz/render/superz_buffer.h"

namespace superz {

/** Overlaps (segments − 1) that have a colour of their own; above it, a continuous scale. */
constexpr int kOverlapCodes = 6;

/** Colour (linear RGB) of `overlaps` = (shown segments in a pixel's list) − 1: 0 → the first
 * segment's material colour; 1..6 → red, green, blue, yellow, cyan, magenta; 7..max_overlaps → a
 * continuous ramp (after matplotlib's magma, from rose through orange to pale yellow: rising
 * lightness, none of the six codes however shaded) with 7 at its rose end and max_overlaps at its
 * pale end. */
Eigen::Vector3f OverlapColour(int overlaps, const Eigen::Vector3f& material_colour,
                              int max_overlaps);

struct OverlapImage {
  Image image;
  int max_overlaps = 0;  // the largest overlap count of any pixel (the ramp's top)
};

/** Opaque image (alpha 1 where a pixel has a shown segment, 0 elsewhere); colour
 * OverlapColour × (1 − 0.75·(z − z_min)/(z_max − z_min)), z the pixel's first segment's z_front
 * and z_min, z_max their range over the image. Segments of materials with t = 0 are not counted.
 * Throws InputError as Compositor::Composite for bad looks. */
OverlapImage OverlapView(const SuperZBuffer& buffer, std::span<const MaterialLook> looks);

}  // namespace superz
