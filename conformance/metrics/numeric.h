// Plain numeric metrics, distance in units in the last place, and the NaN/Inf census.
//
// Every numeric metric runs over the R, G, B and A values of each pixel where BOTH images hold a finite
// value; the census (below) accounts for the others, and a non-finite TEST value where REF is finite is
// always a failure. README.md gives the formulas.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "core/image/image.h"

namespace mpshade::metrics {

struct NumericMetrics {
  std::size_t compared_values = 0;                        // channel values finite in both images
  double max_abs = 0;                                     // max |test − ref|
  int max_abs_x = 0, max_abs_y = 0, max_abs_channel = 0;  // where (channel 0..3 = R, G, B, A)
  double mean_abs = 0;                                    // mean |test − ref|
  double rmse = 0;                                        // √(mean (test − ref)²)
  double psnr = 0;                                        // 10·log10(1 / mse) dB with peak 1; +∞ when mse = 0
  double mean_relative_error = 0;  // mean |test − ref| / max(|ref|, |test|), a 0/0 term counting 0
};
// Images must have the same size.
NumericMetrics numeric_metrics(const image::Image& reference, const image::Image& test);

// Units in the last place of an IEEE binary format. The ULP position of x is the index of x in the ordered
// sequence of the format's values (+0 at 0, the smallest subnormal at 1, …), extended linearly between
// neighbours for values the format cannot hold, and past the largest finite value as if the exponent range
// went on; negative x has the negated position of −x. The distance of two values is |pos(a) − pos(b)|: the
// number of representable values between them, fractional for values between representable ones.
enum class FloatFormat { binary16, binary32 };
std::string_view float_format_name(FloatFormat format);
double ulp_position(double value, FloatFormat format);

struct UlpMetrics {
  FloatFormat format = FloatFormat::binary32;
  std::size_t compared_values = 0;
  double max = 0, mean = 0;
  int max_x = 0, max_y = 0, max_channel = 0;
};
UlpMetrics ulp_metrics(const image::Image& reference, const image::Image& test, FloatFormat format);

// Which pixels hold a NaN or an infinity, in either image. A pixel counts as NaN when one of its four
// channels is NaN, as Inf when one is ±∞ and none is NaN. A pixel FAILS when some channel is finite in
// REF and not finite in TEST, whatever any other metric says. Independently, each channel is classed as NaN, +∞,
// −∞ or finite in both images: a pixel where some channel's class differs (NaN against +∞, say) is a class
// mismatch, so that images differing only in non-finite values are never reported identical.
struct NonFiniteCensus {
  enum Flag : std::uint8_t { reference_nonfinite = 1, test_nonfinite = 2, failure = 4 };
  std::size_t reference_nan = 0, reference_inf = 0, test_nan = 0, test_inf = 0;
  std::size_t failures = 0;          // pixels non-finite in TEST where REF is finite
  std::size_t reference_only = 0;    // pixels non-finite in REF where TEST is finite
  std::size_t class_mismatches = 0;  // pixels where some channel is NaN, +∞, −∞ or finite in one image only
  int width = 0, height = 0;
  std::vector<std::uint8_t> flags;  // per pixel, top row first: a combination of Flag
  bool failed() const { return failures > 0; }
};
NonFiniteCensus non_finite_census(const image::Image& reference, const image::Image& test);
// The census as an image: black where both are finite, red for failures, blue where only REF is
// non-finite, grey where both are (scene-linear, for write_png).
image::Image census_image(const NonFiniteCensus& census);

}  // namespace mpshade::metrics
