// LDR-FLIP and HDR-FLIP (definitions in flip.h and README.md).
#include "conformance/metrics/flip.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "conformance/metrics/flip_color.h"
#include "conformance/metrics/separable_filter.h"
#include "core/image/display_transform.h"
#include "core/image/srgb.h"
#include "core/support/internal_error.h"

namespace mpshade::metrics {

namespace {

using flip_color::Triple;

// Divides positive weights by their sum and negative weights by the magnitude of theirs.
void normalise_signed_weights(std::vector<double>& weights) {
  double positive = 0, negative = 0;
  for (double weight : weights) (weight > 0 ? positive : negative) += std::abs(weight);
  for (double& weight : weights) weight /= weight > 0 ? positive : negative;
}

// The per-image half of LDR-FLIP: everything that does not need the other image.
struct PreparedImage {
  Plane hunt_l, hunt_a, hunt_b;  // Hunt-adjusted CIELAB of the CSF-filtered image
  Plane edge, point;             // feature magnitudes of the unfiltered luminance
};

// The planes of one FLIP evaluation, reused for both images of the pair and for every HDR exposure, so that
// an evaluation touches its memory once (on this kind of machine first-touch page faults of fresh planes
// cost as much as the filtering).
struct FlipWorkspace {
  Plane opponent[3];       // YCxCz of the image
  Plane luminance;         // the normalised Y of YCxCz, (Y + 16) / 116 = Y_xyz / Y_white
  Plane filtered[3];       // CSF-filtered YCxCz
  Plane second_term;       // the second Gaussian of a two-term CSF
  Plane along_x, along_y;  // feature responses
  PreparedImage reference, test;
  Plane map;  // one LDR-FLIP map
};

float sanitise_display_value(float value) { return std::isnan(value) ? 0.0f : std::clamp(value, 0.0f, 1.0f); }

void filter_channel(const Plane& channel, const std::vector<CsfTerm>& terms, Plane& second_term, Plane& sum) {
  filter_separable(channel, terms.front().kernel, terms.front().kernel, sum);
  for (std::size_t term = 1; term < terms.size(); ++term) {
    filter_separable(channel, terms[term].kernel, terms[term].kernel, second_term);
    for (std::size_t index = 0; index < sum.values.size(); ++index) sum.values[index] += second_term.values[index];
  }
}

// The magnitude √(x² + y²) of a feature detector's responses along x and y.
void detect_feature(const Plane& luminance, const std::vector<double>& derivative, const std::vector<double>& gaussian,
                    FlipWorkspace& workspace, Plane& magnitude) {
  filter_separable(luminance, derivative, gaussian, workspace.along_x);
  filter_separable(luminance, gaussian, derivative, workspace.along_y);
  magnitude.reshape(luminance.width, luminance.height);
  for (std::size_t index = 0; index < magnitude.values.size(); ++index) {
    magnitude.values[index] = std::hypot(workspace.along_x.values[index], workspace.along_y.values[index]);
  }
}

void prepare(const image::Image& display_linear_image, const CsfFilters& csf, const FeatureKernels& features,
             FlipWorkspace& workspace, PreparedImage& prepared) {
  const int width = display_linear_image.width(), height = display_linear_image.height();
  for (Plane& plane : workspace.opponent) plane.reshape(width, height);
  workspace.luminance.reshape(width, height);
  std::span<const image::Rgba> pixels = display_linear_image.pixels();
  for (std::size_t index = 0; index < pixels.size(); ++index) {
    const Triple rgb = {sanitise_display_value(pixels[index].r), sanitise_display_value(pixels[index].g),
                        sanitise_display_value(pixels[index].b)};
    const Triple ycxcz = flip_color::xyz_to_ycxcz(flip_color::linear_rgb_to_xyz(rgb));
    for (int channel = 0; channel < 3; ++channel) workspace.opponent[channel].values[index] = ycxcz[channel];
    workspace.luminance.values[index] = (ycxcz[0] + 16.0) / 116.0;
  }

  for (int channel = 0; channel < 3; ++channel) {
    filter_channel(workspace.opponent[channel], csf.channel_terms[channel], workspace.second_term,
                   workspace.filtered[channel]);
  }
  for (Plane* plane : {&prepared.hunt_l, &prepared.hunt_a, &prepared.hunt_b}) plane->reshape(width, height);
  const Plane* filtered = workspace.filtered;
  for (std::size_t index = 0; index < pixels.size(); ++index) {
    Triple rgb = flip_color::xyz_to_linear_rgb(
        flip_color::ycxcz_to_xyz({filtered[0].values[index], filtered[1].values[index], filtered[2].values[index]}));
    for (double& component : rgb) component = std::clamp(component, 0.0, 1.0);
    const Triple hunt_lab = flip_color::linear_rgb_to_hunt_lab(rgb);
    prepared.hunt_l.values[index] = hunt_lab[0];
    prepared.hunt_a.values[index] = hunt_lab[1];
    prepared.hunt_b.values[index] = hunt_lab[2];
  }

  detect_feature(workspace.luminance, features.first_derivative, features.gaussian, workspace, prepared.edge);
  detect_feature(workspace.luminance, features.second_derivative, features.gaussian, workspace, prepared.point);
}

void combine(const PreparedImage& reference, const PreparedImage& test, Plane& result) {
  result.reshape(reference.edge.width, reference.edge.height);
  for (std::size_t index = 0; index < result.values.size(); ++index) {
    const double distance = flip_color::hyab(
        {reference.hunt_l.values[index], reference.hunt_a.values[index], reference.hunt_b.values[index]},
        {test.hunt_l.values[index], test.hunt_a.values[index], test.hunt_b.values[index]});
    const double colour = flip_colour_term(distance);
    const double feature = flip_feature_term(reference.edge.values[index], test.edge.values[index],
                                             reference.point.values[index], test.point.values[index]);
    result.values[index] = std::pow(colour, 1.0 - feature);
  }
}

// LDR-FLIP of two display-linear images of the same size, in the workspace's map.
void evaluate_ldr_flip(const image::Image& reference, const image::Image& test, const CsfFilters& csf,
                       const FeatureKernels& features, FlipWorkspace& workspace) {
  prepare(reference, csf, features, workspace, workspace.reference);
  prepare(test, csf, features, workspace, workspace.test);
  combine(workspace.reference, workspace.test, workspace.map);
}

void check_same_size(const image::Image& reference, const image::Image& test) {
  MPSHADE_ASSERT(reference.width() == test.width() && reference.height() == test.height(),
                 "FLIP of images of different sizes: " + std::to_string(reference.width()) + "x" +
                     std::to_string(reference.height()) + " and " + std::to_string(test.width()) + "x" +
                     std::to_string(test.height()));
}

double luminance_of(const image::Rgba& pixel) {
  const auto& row = flip_color::linear_rgb_to_xyz_matrix[1];
  return row[0] * pixel.r + row[1] * pixel.g + row[2] * pixel.b;
}

bool is_finite(const image::Rgba& pixel) {
  return std::isfinite(pixel.r) && std::isfinite(pixel.g) && std::isfinite(pixel.b);
}

// The median as the 50th percentile with linear interpolation between the two middle values.
double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const double position = 0.5 * static_cast<double>(values.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (position - static_cast<double>(below)) * (values[above] - values[below]);
}

// The exposed value x at which the tone mapper reaches t: the positive root of
// (k0 − t·k3)·x² + (k1 − t·k4)·x + (k2 − t·k5) = 0.
double tone_mapper_inverse(double t) {
  const double* k = flip_constants::aces;
  const double c0 = (k[1] - k[4] * t) / (k[0] - k[3] * t);
  const double c1 = (k[2] - k[5] * t) / (k[0] - k[3] * t);
  return -0.5 * c0 + std::sqrt(0.25 * c0 * c0 - c1);
}

}  // namespace

CsfFilters csf_filters(double pixels_per_degree) {
  using namespace flip_constants;
  const double pi = std::numbers::pi;
  const double widest = std::max({b1[0], b1[1], b1[2], b2[0], b2[1], b2[2]});
  CsfFilters filters;
  filters.radius = static_cast<int>(std::ceil(3.0 * std::sqrt(widest / (2.0 * pi * pi)) * pixels_per_degree));
  const double degrees_per_pixel = 1.0 / pixels_per_degree;
  for (int channel = 0; channel < 3; ++channel) {
    // Term k of the 2-D kernel: a_k·√(π/b_k)·g_k(x)·g_k(y) with g_k(i) = exp(−π²(i/ppd)²/b_k), which is
    // a_k·√(π/b_k)·exp(−π²r²/b_k) as published; the sum of all terms over the square is normalised to 1.
    struct Term {
      double scale;
      std::vector<double> samples;
    };
    std::vector<Term> terms;
    for (auto [a, b] : {std::pair{a1[channel], b1[channel]}, std::pair{a2[channel], b2[channel]}}) {
      if (a == 0.0) continue;
      Term term{a * std::sqrt(pi / b), {}};
      for (int offset = -filters.radius; offset <= filters.radius; ++offset) {
        const double distance = offset * degrees_per_pixel;
        term.samples.push_back(std::exp(-pi * pi * distance * distance / b));
      }
      terms.push_back(std::move(term));
    }
    double total = 0;
    for (const Term& term : terms) {
      double sum = 0;
      for (double sample : term.samples) sum += sample;
      total += term.scale * sum * sum;
    }
    for (const Term& term : terms) {
      // scale·g⊗g / total = (√(scale/total)·g) ⊗ (√(scale/total)·g)
      const double factor = std::sqrt(term.scale / total);
      std::vector<double> kernel = term.samples;
      for (double& value : kernel) value *= factor;
      filters.channel_terms[channel].push_back({std::move(kernel)});
    }
  }
  return filters;
}

FeatureKernels feature_kernels(double pixels_per_degree) {
  const double sigma = 0.5 * flip_constants::w * pixels_per_degree;
  FeatureKernels kernels;
  kernels.radius = static_cast<int>(std::ceil(3.0 * sigma));
  std::vector<double> gaussian, first, second;
  for (int x = -kernels.radius; x <= kernels.radius; ++x) {
    const double g = std::exp(-(x * x) / (2.0 * sigma * sigma));
    gaussian.push_back(g);
    first.push_back(-x * g);
    second.push_back((x * x / (sigma * sigma) - 1.0) * g);
  }
  double gaussian_sum = 0;
  for (double g : gaussian) gaussian_sum += g;
  for (double& g : gaussian) g /= gaussian_sum;
  normalise_signed_weights(first);
  normalise_signed_weights(second);
  kernels.gaussian = std::move(gaussian);
  kernels.first_derivative = std::move(first);
  kernels.second_derivative = std::move(second);
  return kernels;
}

double flip_colour_term(double hyab_distance) {
  using namespace flip_constants;
  static const double cmax = flip_color::maximum_colour_difference(qc);
  const double powered = std::pow(hyab_distance, qc);
  const double knee = pc * cmax;
  if (powered < knee) return pt / knee * powered;
  return pt + (powered - knee) / (cmax - knee) * (1.0 - pt);
}

double flip_feature_term(double reference_edge, double test_edge, double reference_point, double test_point) {
  const double difference = std::max(std::abs(reference_edge - test_edge), std::abs(reference_point - test_point));
  return std::pow(difference / std::numbers::sqrt2, flip_constants::qf);
}

Plane ldr_flip(const image::Image& reference, const image::Image& test, double pixels_per_degree) {
  FlipEvaluator evaluator(pixels_per_degree);
  return evaluator.ldr(reference, test);
}

image::Image display_linear(const image::Image& scene_linear) {
  image::Image result = image::DisplayTransform::instance().apply(scene_linear);
  for (image::Rgba& pixel : result.pixels()) {
    for (float* channel : {&pixel.r, &pixel.g, &pixel.b}) *channel = static_cast<float>(image::srgb_decode(*channel));
  }
  return result;
}

double aces_tone_map(double exposed) {
  if (std::isinf(exposed)) return exposed > 0 ? 1.0 : 0.0;
  const double* k = flip_constants::aces;
  const double mapped =
      (k[0] * exposed * exposed + k[1] * exposed + k[2]) / (k[3] * exposed * exposed + k[4] * exposed + k[5]);
  return std::clamp(mapped, 0.0, 1.0);
}

ExposureRange hdr_exposure_range(const image::Image& reference, const HdrFlipOptions& options) {
  std::vector<double> luminances;
  luminances.reserve(reference.pixel_count());
  for (const image::Rgba& pixel : reference.pixels()) {
    if (!is_finite(pixel)) continue;  // the census reports these; they must not set the exposures
    luminances.push_back(luminance_of({std::max(pixel.r, 0.0f), std::max(pixel.g, 0.0f), std::max(pixel.b, 0.0f)}));
  }
  ExposureRange range;
  const double brightest = luminances.empty() ? 0.0 : *std::max_element(luminances.begin(), luminances.end());
  if (brightest > 0) {
    const double x_target = tone_mapper_inverse(flip_constants::exposure_target);
    double middle = median(luminances);
    if (middle <= 0) {
      // Deviation from the reference implementation, whose stop exposure is then infinite: with more than
      // half of the pixels black (an object on a black background), use the median of the lit pixels.
      std::erase_if(luminances, [](double luminance) { return luminance <= 0; });
      middle = median(luminances);
    }
    range.start = std::log2(x_target / brightest);
    range.stop = std::log2(x_target / middle);
  }
  if (options.start_exposure) range.start = *options.start_exposure;
  if (options.stop_exposure) range.stop = *options.stop_exposure;
  range.count = options.exposure_count.value_or(std::max(2, static_cast<int>(std::ceil(range.stop - range.start))));
  return range;
}

HdrFlipResult hdr_flip(const image::Image& reference, const image::Image& test, const HdrFlipOptions& options) {
  FlipEvaluator evaluator(options.pixels_per_degree);
  return evaluator.hdr(reference, test, hdr_exposure_range(reference, options));
}

struct FlipEvaluator::State {
  double pixels_per_degree;
  CsfFilters csf;
  FeatureKernels features;
  FlipWorkspace workspace;
};

FlipEvaluator::FlipEvaluator(double pixels_per_degree)
    : state_(std::make_unique<State>(
          State{pixels_per_degree, csf_filters(pixels_per_degree), feature_kernels(pixels_per_degree), {}})) {}

FlipEvaluator::~FlipEvaluator() = default;

double FlipEvaluator::pixels_per_degree() const { return state_->pixels_per_degree; }

const Plane& FlipEvaluator::ldr(const image::Image& reference, const image::Image& test) {
  check_same_size(reference, test);
  evaluate_ldr_flip(reference, test, state_->csf, state_->features, state_->workspace);
  return state_->workspace.map;
}

HdrFlipResult FlipEvaluator::hdr(const image::Image& reference, const image::Image& test,
                                 const ExposureRange& exposures) {
  check_same_size(reference, test);
  MPSHADE_ASSERT(exposures.count >= 1, "HDR-FLIP needs at least one exposure, got " + std::to_string(exposures.count));
  HdrFlipResult result{Plane(reference.width(), reference.height()), exposures};
  const double step = exposures.count > 1 ? (exposures.stop - exposures.start) / (exposures.count - 1) : 0.0;
  auto tone_mapped = [](const image::Image& hdr, double scale) {
    image::Image ldr = hdr;
    for (image::Rgba& pixel : ldr.pixels()) {
      for (float* channel : {&pixel.r, &pixel.g, &pixel.b}) {
        const double value = std::isnan(*channel) ? 0.0 : std::max(static_cast<double>(*channel), 0.0);
        *channel = static_cast<float>(aces_tone_map(scale * value));
      }
    }
    return ldr;
  };
  const Plane& map = state_->workspace.map;
  for (int exposure = 0; exposure < exposures.count; ++exposure) {
    const double scale = std::exp2(exposures.start + exposure * step);
    // The tone-mapped values are display-linear; the reference implementation's sRGB encode before its
    // LDR-FLIP (which decodes again) is the identity and is left out.
    evaluate_ldr_flip(tone_mapped(reference, scale), tone_mapped(test, scale), state_->csf, state_->features,
                      state_->workspace);
    for (std::size_t index = 0; index < map.values.size(); ++index) {
      result.map.values[index] = std::max(result.map.values[index], map.values[index]);
    }
  }
  return result;
}

}  // namespace mpshade::metrics
