// The sRGB transfer functions of IEC 61966-2-1, exactly: how 8-bit files are decoded to linear values.
//
// Decoding:  c ≤ 0.04045 → c / 12.92,   otherwise ((c + 0.055) / 1.055)^2.4.
// Encoding:  l ≤ 0.0031308 → 12.92 l,   otherwise 1.055 l^(1/2.4) − 0.055.
// The display transform for writing PNGs is OpenColorIO's (display_transform.h); these functions are for
// reading sRGB-encoded inputs and for the places (FLIP) whose published definition names sRGB itself.
#pragma once

namespace mpshade::image {

double srgb_decode(double encoded);
double srgb_encode(double linear);

}  // namespace mpshade::image
