// mpshade diff: compares a TEST image with a REF image (REF first, as in the FLIP tool) using FLIP and
// numeric metrics, always takes the NaN/Inf census, and can gate CI on a metric with --fail-above.
//
// Inputs: PNG (and other integer files) are sRGB-decoded to linear, EXR (and other float files) are
// scene-linear. LDR-FLIP sees scene-linear inputs through the OpenColorIO display transform; HDR-FLIP and
// the numeric metrics see the linear values themselves. conformance/metrics/README.md defines every number.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "cli/command.h"
#include "cli/exit_codes.h"
#include "conformance/metrics/flip.h"
#include "conformance/metrics/heatmap.h"
#include "conformance/metrics/numeric.h"
#include "conformance/metrics/statistics.h"
#include "core/image/image_io.h"
#include "core/support/output_file.h"

namespace mpshade::cli {

namespace {

struct DiffOptions {
  std::string reference_path, test_path;
  std::string metric = "all";
  double pixels_per_degree = metrics::default_pixels_per_degree;
  std::string heatmap_path;
  bool json = false;
  std::optional<double> fail_above;
};

// Everything one run computed; a metric that was not asked for (or does not apply) stays empty.
struct DiffResults {
  std::optional<metrics::Plane> flip_map;
  std::optional<metrics::ErrorStatistics> flip;
  std::optional<metrics::HdrFlipResult> hdr_flip;
  std::optional<metrics::ErrorStatistics> hdr_flip_statistics;
  std::optional<metrics::NumericMetrics> numeric;
  std::optional<metrics::UlpMetrics> ulp;
  metrics::NonFiniteCensus census;
};

constexpr const char* channel_names[4] = {"R", "G", "B", "A"};

int report_error(const std::string& message) {
  std::fprintf(stderr, "mpshade diff: error: %s\n", message.c_str());
  return exit_failure;
}

bool wants(const DiffOptions& options, const char* metric) {
  return options.metric == metric || options.metric == "all";
}

std::optional<metrics::FloatFormat> ulp_format_of(image::SampleStorage storage) {
  if (storage == image::SampleStorage::binary16) return metrics::FloatFormat::binary16;
  if (storage == image::SampleStorage::binary32) return metrics::FloatFormat::binary32;
  return std::nullopt;
}

// What LDR-FLIP compares: scene-linear files through the display transform, display-referred files as read.
image::Image ldr_flip_input(const image::ImageFile& file) {
  return file.scene_linear ? metrics::display_linear(file.image) : file.image;
}

nlohmann::json statistics_json(const metrics::ErrorStatistics& statistics) {
  return {{"mean", statistics.mean},
          {"weighted_median", statistics.weighted_median},
          {"q1", statistics.q1},
          {"q3", statistics.q3},
          {"min", statistics.min},
          {"max", statistics.max},
          {"histogram", statistics.histogram}};
}

nlohmann::json results_json(const DiffOptions& options, const DiffResults& results) {
  nlohmann::json json = nlohmann::json::object();
  if (results.flip) {
    json["flip"] = statistics_json(*results.flip);
    json["flip"]["pixels_per_degree"] = options.pixels_per_degree;
  }
  if (results.hdr_flip) {
    json["hdrflip"] = statistics_json(*results.hdr_flip_statistics);
    json["hdrflip"]["pixels_per_degree"] = options.pixels_per_degree;
    json["hdrflip"]["start_exposure"] = results.hdr_flip->exposures.start;
    json["hdrflip"]["stop_exposure"] = results.hdr_flip->exposures.stop;
    json["hdrflip"]["exposures"] = results.hdr_flip->exposures.count;
  }
  if (results.numeric) {
    const metrics::NumericMetrics& numeric = *results.numeric;
    if (wants(options, "maxabs")) {
      json["maxabs"] = {{"value", numeric.max_abs},
                        {"x", numeric.max_abs_x},
                        {"y", numeric.max_abs_y},
                        {"channel", channel_names[numeric.max_abs_channel]}};
    }
    if (wants(options, "rmse")) json["rmse"] = {{"value", numeric.rmse}};
    // JSON has no infinity: identical images (mse = 0) give "value": null with "identical": true.
    if (wants(options, "psnr")) {
      json["psnr"] = {{"value", std::isinf(numeric.psnr) ? nlohmann::json(nullptr) : nlohmann::json(numeric.psnr)},
                      {"identical", std::isinf(numeric.psnr) && results.census.class_mismatches == 0},
                      {"peak", 1.0}};
    }
    if (options.metric == "all") json["mean_relative_error"] = {{"value", numeric.mean_relative_error}};
    json["compared_values"] = numeric.compared_values;
  }
  if (results.ulp) {
    json["ulp"] = {{"format", metrics::float_format_name(results.ulp->format)},
                   {"max", results.ulp->max},
                   {"mean", results.ulp->mean},
                   {"x", results.ulp->max_x},
                   {"y", results.ulp->max_y},
                   {"channel", channel_names[results.ulp->max_channel]}};
  }
  const metrics::NonFiniteCensus& census = results.census;
  json["nan"] = {{"reference_nan", census.reference_nan},
                 {"reference_inf", census.reference_inf},
                 {"test_nan", census.test_nan},
                 {"test_inf", census.test_inf},
                 {"failures", census.failures},
                 {"reference_only", census.reference_only},
                 {"class_mismatches", census.class_mismatches},
                 {"failed", census.failed()}};
  return json;
}

void print_statistics(const char* name, const metrics::ErrorStatistics& statistics) {
  std::printf("%-8s mean %.6f  weighted median %.6f  q1 %.6f  q3 %.6f  min %.6f  max %.6f\n", name, statistics.mean,
              statistics.weighted_median, statistics.q1, statistics.q3, statistics.min, statistics.max);
}

void print_text(const DiffOptions& options, const DiffResults& results) {
  if (results.flip) print_statistics("flip", *results.flip);
  if (results.hdr_flip) {
    print_statistics("hdrflip", *results.hdr_flip_statistics);
    std::printf("         exposures %.4f to %.4f in %d steps\n", results.hdr_flip->exposures.start,
                results.hdr_flip->exposures.stop, results.hdr_flip->exposures.count);
  }
  if (results.flip || results.hdr_flip) std::printf("         %.2f pixels per degree\n", options.pixels_per_degree);
  if (results.numeric) {
    const metrics::NumericMetrics& numeric = *results.numeric;
    if (wants(options, "maxabs")) {
      std::printf("maxabs   %.9g at (%d, %d) %s\n", numeric.max_abs, numeric.max_abs_x, numeric.max_abs_y,
                  channel_names[numeric.max_abs_channel]);
    }
    if (wants(options, "rmse")) std::printf("rmse     %.9g\n", numeric.rmse);
    if (wants(options, "psnr")) {
      if (std::isinf(numeric.psnr) && results.census.class_mismatches == 0)
        std::printf("psnr     inf (identical)\n");
      else if (std::isinf(numeric.psnr))
        std::printf("psnr     inf (finite values identical; %zu pixels differ in NaN/Inf class)\n",
                    results.census.class_mismatches);
      else
        std::printf("psnr     %.4f dB (peak 1)\n", numeric.psnr);
    }
    if (options.metric == "all") std::printf("relerr   %.9g (mean relative error)\n", numeric.mean_relative_error);
  }
  if (results.ulp) {
    std::printf("ulp      max %.6g at (%d, %d) %s  mean %.6g (%s)\n", results.ulp->max, results.ulp->max_x,
                results.ulp->max_y, channel_names[results.ulp->max_channel], results.ulp->mean,
                std::string(metrics::float_format_name(results.ulp->format)).c_str());
  }
  const metrics::NonFiniteCensus& census = results.census;
  std::printf(
      "nan      REF %zu NaN, %zu Inf pixels; TEST %zu NaN, %zu Inf pixels; %zu failing; %zu differing in class (NaN, "
      "+Inf, -Inf, finite per channel)\n",
      census.reference_nan, census.reference_inf, census.test_nan, census.test_inf, census.failures,
      census.class_mismatches);
}

// The number --fail-above compares: the chosen metric's mean (FLIP's for "all").
double gated_value(const DiffOptions& options, const DiffResults& results) {
  if (options.metric == "flip" || options.metric == "all") return results.flip->mean;
  if (options.metric == "hdrflip") return results.hdr_flip_statistics->mean;
  if (options.metric == "maxabs") return results.numeric->max_abs;
  if (options.metric == "rmse") return results.numeric->rmse;
  if (options.metric == "ulp") return results.ulp->mean;
  return static_cast<double>(results.census.failures);  // "nan"
}

int run_diff(const DiffOptions& options) {
  if (std::optional<std::string> problem =
          check_outputs({{"--heatmap", options.heatmap_path}}, {options.reference_path, options.test_path}))
    return report_error(*problem);
  image::ImageFile reference, test;
  try {
    reference = image::read_image(options.reference_path);
    test = image::read_image(options.test_path);
  } catch (const image::ImageFileError& error) {
    return report_error(error.what());
  }
  if (reference.image.width() != test.image.width() || reference.image.height() != test.image.height()) {
    return report_error("REF '" + options.reference_path + "' is " + std::to_string(reference.image.width()) + "x" +
                        std::to_string(reference.image.height()) + " but TEST '" + options.test_path + "' is " +
                        std::to_string(test.image.width()) + "x" + std::to_string(test.image.height()));
  }
  const std::optional<metrics::FloatFormat> ulp_format = ulp_format_of(test.storage);
  if (options.metric == "ulp" && !ulp_format) {
    return report_error("--metric ulp needs a TEST image stored as half or float (EXR, float TIFF); '" +
                        options.test_path + "' stores integers");
  }

  DiffResults results;
  try {
    results.census = metrics::non_finite_census(reference.image, test.image);
    if (wants(options, "flip")) {
      results.flip_map = metrics::ldr_flip(ldr_flip_input(reference), ldr_flip_input(test), options.pixels_per_degree);
      results.flip = metrics::summarize(*results.flip_map);
    }
    // With "all", HDR-FLIP only when an input is scene-linear: on display-referred inputs it adds nothing.
    const bool any_scene_linear = reference.scene_linear || test.scene_linear;
    if (options.metric == "hdrflip" || (options.metric == "all" && any_scene_linear)) {
      metrics::HdrFlipOptions hdr_options;
      hdr_options.pixels_per_degree = options.pixels_per_degree;
      results.hdr_flip = metrics::hdr_flip(reference.image, test.image, hdr_options);
      results.hdr_flip_statistics = metrics::summarize(results.hdr_flip->map);
    }
    if (wants(options, "maxabs") || wants(options, "rmse") || wants(options, "psnr")) {
      results.numeric = metrics::numeric_metrics(reference.image, test.image);
    }
    if (wants(options, "ulp") && ulp_format)
      results.ulp = metrics::ulp_metrics(reference.image, test.image, *ulp_format);

    if (!options.heatmap_path.empty()) {
      if (options.metric == "nan")
        image::write_png(metrics::census_image(results.census), options.heatmap_path);
      else if (options.metric == "hdrflip")
        image::write_png(metrics::heatmap_image(results.hdr_flip->map), options.heatmap_path);
      else
        image::write_png(metrics::heatmap_image(*results.flip_map), options.heatmap_path);
    }
  } catch (const UserError& error) {
    return report_error(error.what());
  }

  // One line: the object is for programs (pipe it through `python3 -m json.tool` to read it).
  if (options.json)
    std::printf("%s\n", results_json(options, results).dump().c_str());
  else
    print_text(options, results);

  int status = exit_success;
  if (results.census.failed()) {
    report_error("TEST '" + options.test_path + "' has " + std::to_string(results.census.failures) +
                 " pixel(s) with NaN or Inf where REF is finite");
    status = exit_failure;
  }
  if (options.fail_above) {
    const double value = gated_value(options, results);
    if (value > *options.fail_above) {
      std::fprintf(stderr, "mpshade diff: %s %.9g exceeds --fail-above %.9g\n",
                   options.metric == "all" ? "flip" : options.metric.c_str(), value, *options.fail_above);
      status = exit_failure;
    }
  }
  return status;
}

}  // namespace

Command add_diff_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand("diff", "Compare two images with FLIP and numeric metrics");
  app->footer(
      "PNG inputs are sRGB-decoded to linear, EXR inputs are linear. The NaN/Inf census always runs: a NaN or\n"
      "Inf in TEST where REF is finite makes the exit status 1. With --metric all: flip, hdrflip (when an input\n"
      "is a float image), maxabs, rmse, psnr, mean relative error, ulp (when TEST is a float image), nan.");
  auto options = std::make_shared<DiffOptions>();
  app->add_option("REF", options->reference_path, "Reference image (PNG, EXR, TIFF, ...)")->required();
  app->add_option("TEST", options->test_path, "Test image, compared against REF")->required();
  app->add_option("--metric", options->metric, "Metric to compute (default: all)")
      ->check(CLI::IsMember({"flip", "hdrflip", "maxabs", "rmse", "psnr", "ulp", "nan", "all"}));
  app->add_option("--ppd", options->pixels_per_degree,
                  "Pixels per degree of visual angle for FLIP (default 67.02: a 0.7 m wide 4K display at 0.7 m)")
      ->check(CLI::Range(1e-3, 1e4));
  app->add_option("--heatmap", options->heatmap_path,
                  "Write the FLIP map (HDR-FLIP with --metric hdrflip, the NaN/Inf map with --metric nan) as a PNG");
  app->add_flag("--json", options->json, "Print one JSON object keyed by metric name");
  app->add_option("--fail-above", options->fail_above,
                  "Exit 1 when the metric's mean (FLIP's mean for 'all') exceeds this value");
  // Combinations that cannot mean anything are usage errors (exit 2), found before any image is read.
  app->callback([options] {
    if (options->fail_above && options->metric == "psnr") {
      throw CLI::ValidationError("--fail-above", "psnr grows as images get closer; gate on rmse or flip instead");
    }
    if (!options->heatmap_path.empty() && options->metric != "flip" && options->metric != "hdrflip" &&
        options->metric != "nan" && options->metric != "all") {
      throw CLI::ValidationError("--heatmap", "needs --metric flip, hdrflip, nan or all");
    }
  });
  return {app, [options] { return run_diff(*options); }};
}

}  // namespace mpshade::cli
