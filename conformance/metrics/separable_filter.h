// Separable 2-D filtering with clamp-to-edge borders: the only convolution code of the metrics.
//
// result(x, y) = Σ_j Σ_i vertical[j] · horizontal[i] · input(clamp(x + i − r), clamp(y + j − r)),
// with r = (size − 1) / 2 for each kernel. This is correlation (the kernel is not mirrored), as in the
// FLIP reference implementation; it only matters for the antisymmetric edge kernel, whose response is
// used through its magnitude.
#pragma once

#include <span>

#include "conformance/metrics/plane.h"

namespace mpshade::metrics {

// Both kernels must have odd sizes. Writes into `output` (reshaped to the input's size, its storage reused).
void filter_separable(const Plane& input, std::span<const double> horizontal, std::span<const double> vertical,
                      Plane& output);
Plane filter_separable(const Plane& input, std::span<const double> horizontal, std::span<const double> vertical);

}  // namespace mpshade::metrics
