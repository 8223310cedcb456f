// LDR-FLIP and HDR-FLIP, from their published definitions:
//   Andersson, Nilsson, Akenine-Möller, Oskarsson, Åström, Fairchild, "FLIP: A Difference Evaluator for
//   Alternating Images", HPG 2020 (LDR-FLIP), and Andersson, Nilsson, Shirley, Akenine-Möller,
//   "Visualizing Errors in Rendered High Dynamic Range Images", Eurographics 2021 (HDR-FLIP).
// conformance/metrics/README.md gives every formula and constant; the comments here say where each lives.
//
// Both return a per-pixel map in [0,1] (0 = indistinguishable). Inputs are linear RGB; alpha is ignored.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "conformance/metrics/plane.h"
#include "core/image/image.h"

namespace mpshade::metrics {

// The published constants.
namespace flip_constants {
inline constexpr double qc = 0.7;   // colour difference exponent
inline constexpr double pc = 0.4;   // remap: fraction of cmax mapped to [0, pt]
inline constexpr double pt = 0.95;  // remap: value at pc·cmax
inline constexpr double qf = 0.5;   // feature difference exponent
inline constexpr double w = 0.082;  // peak-to-trough width of the edge detector, in degrees
// CSF sum-of-Gaussians parameters for Y, Cx, Cz (Table 2 of the HPG 2020 paper).
inline constexpr double a1[3] = {1.0, 1.0, 34.1};
inline constexpr double b1[3] = {0.0047, 0.0053, 0.04};
inline constexpr double a2[3] = {0.0, 0.0, 13.5};
inline constexpr double b2[3] = {1e-5, 1e-5, 0.025};
// ACES filmic fit (Narkowicz) with its 0.6 pre-exposure folded in: (k0 x² + k1 x + k2) / (k3 x² + k4 x + k5).
inline constexpr double aces[6] = {0.6 * 0.6 * 2.51, 0.6 * 0.03, 0.0, 0.6 * 0.6 * 2.43, 0.6 * 0.59, 0.14};
inline constexpr double exposure_target = 0.85;  // tone-mapped value that fixes the start and stop exposures
}  // namespace flip_constants

// 0.7 m from a 0.7 m wide display 3840 pixels across: 3840 · π / 180 ≈ 67.02 pixels per degree.
inline constexpr double default_pixels_per_degree = 3840.0 * 3.14159265358979323846 / 180.0;

// One Gaussian term of a CSF filter: its 2-D kernel is kernel ⊗ kernel (already carrying the term's share
// of the normalisation, so the terms of one channel sum to a kernel of total weight 1).
struct CsfTerm {
  std::vector<double> kernel;
};
// The CSF filter of Y, Cx and Cz: radius ⌈3·√(b_max / (2π²))·ppd⌉ with b_max = 0.04, the widest Gaussian.
struct CsfFilters {
  int radius = 0;
  std::vector<CsfTerm> channel_terms[3];
};
CsfFilters csf_filters(double pixels_per_degree);

// Edge and point detectors: σ = 0.5·w·ppd, radius ⌈3σ⌉. `gaussian` is normalised to sum 1; the first and
// second derivatives are normalised so that their positive weights sum to 1 and negative ones to −1.
struct FeatureKernels {
  int radius = 0;
  std::vector<double> gaussian, first_derivative, second_derivative;
};
FeatureKernels feature_kernels(double pixels_per_degree);

// The colour term of one pixel from the Hunt-adjusted CIELAB of the filtered images: HyAB^qc remapped
// against cmax (below pc·cmax linearly onto [0, pt], above it linearly onto [pt, 1]).
double flip_colour_term(double hyab_distance);
// The feature term from edge and point magnitudes: ((1/√2)·max(|Δedge|, |Δpoint|))^qf.
double flip_feature_term(double reference_edge, double test_edge, double reference_point, double test_point);

// LDR-FLIP of two display-linear images (sRGB-decoded values in [0,1]; values outside are clamped, NaN is
// taken as 0). The images must have the same size.
Plane ldr_flip(const image::Image& reference, const image::Image& test,
               double pixels_per_degree = default_pixels_per_degree);

// Display-linear values of a scene-linear image: the OpenColorIO display transform, then the sRGB decode.
// LDR-FLIP of scene-linear inputs (EXR, renders) is LDR-FLIP of these.
image::Image display_linear(const image::Image& scene_linear);

struct HdrFlipOptions {
  double pixels_per_degree = default_pixels_per_degree;
  std::optional<double> start_exposure;  // default: log2(x_max / max luminance of the reference)
  std::optional<double> stop_exposure;   // default: log2(x_max / median luminance of the reference)
  std::optional<int> exposure_count;     // default: max(2, ⌈stop − start⌉)
};
struct ExposureRange {
  double start = 0, stop = 0;
  int count = 2;
};
// The exposures HDR-FLIP uses, from the reference only (so swapping the images changes them).
ExposureRange hdr_exposure_range(const image::Image& reference, const HdrFlipOptions& options = {});
// The ACES tone mapper of HDR-FLIP applied to one exposed value, clamped to [0,1]; +∞ gives 1.
double aces_tone_map(double exposed);

struct HdrFlipResult {
  Plane map;
  ExposureRange exposures;
};
// HDR-FLIP: for each exposure c, LDR-FLIP of tone_map(2^c · max(value, 0)); the per-pixel maximum.
// Non-finite channel values: NaN counts as 0, +∞ as saturating every exposure (the census reports them).
HdrFlipResult hdr_flip(const image::Image& reference, const image::Image& test, const HdrFlipOptions& options = {});

// A reusable FLIP evaluation at one number of pixels per degree: it keeps its kernels and working planes
// between calls, so a caller comparing many images of one size (the conformance runner) touches that memory
// once; fresh planes cost about as much as the filtering (perf/README.md). ldr_flip and hdr_flip above use a
// temporary one. One evaluator per thread.
class FlipEvaluator {
 public:
  explicit FlipEvaluator(double pixels_per_degree = default_pixels_per_degree);
  ~FlipEvaluator();
  FlipEvaluator(const FlipEvaluator&) = delete;
  FlipEvaluator& operator=(const FlipEvaluator&) = delete;

  double pixels_per_degree() const;
  // As ldr_flip(); the map stays valid until the next call.
  const Plane& ldr(const image::Image& reference, const image::Image& test);
  // As hdr_flip(), over the given exposures (hdr_exposure_range gives the default ones).
  HdrFlipResult hdr(const image::Image& reference, const image::Image& test, const ExposureRange& exposures);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mpshade::metrics
