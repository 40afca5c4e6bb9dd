#pragma once
// LinearToSrgb8 (superz/render/srgb.h) for floats, without a pow per channel: the 255 linear
// values at which its code steps up, found once by bisection over the floats' bit patterns (the
// code only grows with the value), and a binary search among them. The same code for every
// float; the pictures (PictureCanvas) encode every pixel of every frame with it.

#include <cstdint>

namespace superz {

/** LinearToSrgb8(linear) for any float (NaN: 0). */
std::uint8_t EncodeSrgb8(float linear);

}  // namespace superz
