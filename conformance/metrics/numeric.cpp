// Numeric metrics, ULP distances and the NaN/Inf census (definitions in numeric.h).
#include "conformance/metrics/numeric.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/support/internal_error.h"

namespace mpshade::metrics {

namespace {

void check_same_size(const image::Image& reference, const image::Image& test) {
  MPSHADE_ASSERT(reference.width() == test.width() && reference.height() == test.height(),
                 "metrics of images of different sizes: " + std::to_string(reference.width()) + "x" +
                     std::to_string(reference.height()) + " and " + std::to_string(test.width()) + "x" +
                     std::to_string(test.height()));
}

float channel(const image::Rgba& pixel, int index) {
  switch (index) {
    case 0: return pixel.r;
    case 1: return pixel.g;
    case 2: return pixel.b;
    default: return pixel.a;
  }
}

// Calls visit(x, y, channel, ref, test) for every channel value finite in both images.
template <typename Visit>
void for_each_finite_pair(const image::Image& reference, const image::Image& test, Visit visit) {
  check_same_size(reference, test);
  for (int y = 0; y < reference.height(); ++y) {
    for (int x = 0; x < reference.width(); ++x) {
      for (int c = 0; c < 4; ++c) {
        const double r = channel(reference.at(x, y), c), t = channel(test.at(x, y), c);
        if (std::isfinite(r) && std::isfinite(t)) visit(x, y, c, r, t);
      }
    }
  }
}

struct FormatParameters {
  int precision;         // significand bits, the implicit one included
  int minimum_exponent;  // exponent of the smallest normal value
};

FormatParameters parameters_of(FloatFormat format) {
  return format == FloatFormat::binary16 ? FormatParameters{11, -14} : FormatParameters{24, -126};
}

}  // namespace

NumericMetrics numeric_metrics(const image::Image& reference, const image::Image& test) {
  NumericMetrics metrics;
  double squared_sum = 0, relative_sum = 0, absolute_sum = 0;
  for_each_finite_pair(reference, test, [&](int x, int y, int c, double r, double t) {
    const double difference = std::abs(t - r);
    ++metrics.compared_values;
    absolute_sum += difference;
    squared_sum += difference * difference;
    const double magnitude = std::max(std::abs(r), std::abs(t));
    relative_sum += magnitude > 0 ? difference / magnitude : 0.0;
    if (difference > metrics.max_abs) {
      metrics.max_abs = difference;
      metrics.max_abs_x = x, metrics.max_abs_y = y, metrics.max_abs_channel = c;
    }
  });
  if (metrics.compared_values == 0) return metrics;
  const double count = static_cast<double>(metrics.compared_values);
  const double mse = squared_sum / count;
  metrics.rmse = std::sqrt(mse);
  metrics.mean_abs = absolute_sum / count;
  metrics.psnr = mse > 0 ? -10.0 * std::log10(mse) : std::numeric_limits<double>::infinity();
  metrics.mean_relative_error = relative_sum / count;
  return metrics;
}

std::string_view float_format_name(FloatFormat format) {
  return format == FloatFormat::binary16 ? "binary16" : "binary32";
}

double ulp_position(double value, FloatFormat format) {
  const FormatParameters parameters = parameters_of(format);
  const double magnitude = std::abs(value);
  const double values_per_binade = std::ldexp(1.0, parameters.precision - 1);  // 2^(p−1)
  double position;
  if (magnitude < std::ldexp(1.0, parameters.minimum_exponent)) {
    // Subnormals are evenly spaced by 2^(emin − p + 1), starting at +0 (position 0).
    position = magnitude / std::ldexp(1.0, parameters.minimum_exponent - parameters.precision + 1);
  } else {
    int exponent;
    const double significand = std::frexp(magnitude, &exponent);  // magnitude = significand · 2^exponent, [0.5, 1)
    const int binade = exponent - 1;                              // magnitude in [2^binade, 2^(binade+1))
    // The normal binade of 2^emin starts at position 2^(p−1); each binade holds 2^(p−1) values.
    position =
        (binade - parameters.minimum_exponent + 1) * values_per_binade + (2.0 * significand - 1.0) * values_per_binade;
  }
  return value < 0 ? -position : position;
}

UlpMetrics ulp_metrics(const image::Image& reference, const image::Image& test, FloatFormat format) {
  UlpMetrics metrics;
  metrics.format = format;
  double sum = 0;
  for_each_finite_pair(reference, test, [&](int x, int y, int c, double r, double t) {
    const double distance = std::abs(ulp_position(t, format) - ulp_position(r, format));
    ++metrics.compared_values;
    sum += distance;
    if (distance > metrics.max) {
      metrics.max = distance;
      metrics.max_x = x, metrics.max_y = y, metrics.max_channel = c;
    }
  });
  if (metrics.compared_values > 0) metrics.mean = sum / static_cast<double>(metrics.compared_values);
  return metrics;
}

NonFiniteCensus non_finite_census(const image::Image& reference, const image::Image& test) {
  check_same_size(reference, test);
  NonFiniteCensus census;
  census.width = reference.width();
  census.height = reference.height();
  census.flags.assign(reference.pixel_count(), 0);
  std::span<const image::Rgba> reference_pixels = reference.pixels(), test_pixels = test.pixels();
  auto classify = [](const image::Rgba& pixel, std::size_t& nan_count, std::size_t& inf_count) {
    bool any_nan = false, any_inf = false;
    for (int c = 0; c < 4; ++c) {
      any_nan |= std::isnan(channel(pixel, c));
      any_inf |= std::isinf(channel(pixel, c));
    }
    if (any_nan)
      ++nan_count;
    else if (any_inf)
      ++inf_count;
    return any_nan || any_inf;
  };
  for (std::size_t index = 0; index < reference_pixels.size(); ++index) {
    const image::Rgba& r = reference_pixels[index];
    const image::Rgba& t = test_pixels[index];
    const bool reference_bad = classify(r, census.reference_nan, census.reference_inf);
    const bool test_bad = classify(t, census.test_nan, census.test_inf);
    bool fails = false, reference_only = false, class_differs = false;
    // NaN, +∞, −∞, finite.
    auto class_of = [](float value) { return std::isnan(value) ? 0 : std::isinf(value) ? (value > 0 ? 1 : 2) : 3; };
    for (int c = 0; c < 4; ++c) {
      const bool r_finite = std::isfinite(channel(r, c)), t_finite = std::isfinite(channel(t, c));
      fails |= r_finite && !t_finite;
      reference_only |= !r_finite && t_finite;
      class_differs |= class_of(channel(r, c)) != class_of(channel(t, c));
    }
    if (class_differs) ++census.class_mismatches;
    std::uint8_t& flag = census.flags[index];
    if (reference_bad) flag |= NonFiniteCensus::reference_nonfinite;
    if (test_bad) flag |= NonFiniteCensus::test_nonfinite;
    if (fails) {
      flag |= NonFiniteCensus::failure;
      ++census.failures;
    } else if (reference_only) {
      ++census.reference_only;
    }
  }
  return census;
}

image::Image census_image(const NonFiniteCensus& census) {
  image::Image result(census.width, census.height, {0, 0, 0, 1});
  std::span<image::Rgba> pixels = result.pixels();
  for (std::size_t index = 0; index < pixels.size(); ++index) {
    const std::uint8_t flag = census.flags[index];
    if (flag & NonFiniteCensus::failure)
      pixels[index] = {1, 0, 0, 1};
    else if ((flag & NonFiniteCensus::reference_nonfinite) && (flag & NonFiniteCensus::test_nonfinite))
      pixels[index] = {0.5f, 0.5f, 0.5f, 1};
    else if (flag & NonFiniteCensus::reference_nonfinite)
      pixels[index] = {0, 0, 1, 1};
  }
  return result;
}

}  // namespace mpshade::metrics
