#pragma once
// The sRGB transfer function (IEC 61966-2-1) between linear values, which images hold, and the
// encoded values of 8-bit files and windows: one encoding for the PNG writer and reader, the
// viewer's texture and screenshots, and the plots' colours.

#include <cstdint>

namespace superz {

/** sRGB encoding of a linear value, clamped to [0, 1] first; in [0, 1]. */
double LinearToSrgb(double linear);
/** The linear value of an sRGB-encoded one, clamped to [0, 1] first; in [0, 1]. */
double SrgbToLinear(double srgb);
/** 8-bit sRGB of a linear value (clamped to [0, 1]), rounded to the nearest code: the bytes the
 * PNG writer stores. */
std::uint8_t LinearToSrgb8(double linear);
/** LinearToSrgb8 of a float, the same code for every float (NaN: 0), without a pow: a binary
 * search among the 255 linear values at which the code steps up, found once by bisection over the
 * floats' bit patterns (the code only grows with the value). For what encodes every pixel of
 * every frame: the viewer's texture, the preview's pictures. */
std::uint8_t EncodeSrgb8(float linear);
/** The linear value of an 8-bit sRGB code. */
double Srgb8ToLinear(std::uint8_t code);

}  // namespace superz
