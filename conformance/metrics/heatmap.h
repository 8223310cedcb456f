// The heatmap of an error map: a perceptual colour map like matplotlib's "magma" (black → purple → orange
// → pale yellow), the one the FLIP tool uses, so 0 is black and 1 is nearly white.
//
// The colour of v is the piecewise-linear interpolation (in sRGB code values) of nine samples of magma at
// v = 0, 1/8, …, 1 (README.md lists them); v is clamped to [0,1] and NaN is shown as 0. heatmap_image gives
// scene-linear values (the sRGB decode of those colours) so that write_png's display transform, with the
// shipped OCIO config, stores exactly the colour-map code values.
#pragma once

#include <array>

#include "conformance/metrics/plane.h"
#include "core/image/image.h"

namespace mpshade::metrics {

// sRGB code values in [0,1] of error value v.
std::array<double, 3> heatmap_colour(double v);
image::Image heatmap_image(const Plane& error_map);

}  // namespace mpshade::metrics
