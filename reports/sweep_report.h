// The sweep report a person reads: DIR/index.html (a static page with Chart.js copied beside it: per-category
// advice, error against time with the Pareto fronts, error against pass count, the worst offenders with their
// images, the extremes table), the same data as sweep.json and one CSV row per test × configuration, and the
// Markdown summary of precision_sweep.h. Also what makes a report reproducible: the commit, the machine, the
// GL and every option.
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "conformance/runner/case_runner.h"
#include "reports/sweep_advisor.h"

namespace mpshade::reports {

// Where and how a sweep ran (the report's first table).
struct SweepProvenance {
  std::string version, commit;
  std::string machine;                                // host name, kernel, CPU model and count
  std::string gl_renderer;                            // GL_RENDERER and GL_VERSION of the OSMesa context
  std::string command;                                // the command line as given
  nlohmann::json options = nlohmann::json::object();  // every option with its value, defaults included
  std::string started;                                // UTC, ISO 8601
  double wall_seconds = 0;                            // the runs, from the first case to the last
  std::string load_average;                           // /proc/loadavg's three figures at the end of the run
};

// One row of the extremes table: a value written into the framebuffer (or blended onto itself, `additive`)
// and read back at each precision, beside what IEEE 754 (binary16, binary32) or GL's unorm8 rule gives.
struct ExtremesRow {
  std::string name;
  double written = 0;
  bool additive = false;
  std::vector<double> measured;  // per precision of all_precisions
};
// What IEEE 754 round-to-nearest-even gives storing `written` (twice, summed in the format, when additive) at
// fp16 and fp32, and GL's normalised conversion (clamp to [0, 1], nearest k/255; NaN taken as 0) at rgba8.
double ieee_expectation(Precision precision, double written, bool additive);
// binary16 round to nearest even, overflow to ±inf (|x| ≥ 65520), subnormals below 2^-14.
double round_to_binary16(double value);

// A worst offender: its configuration and the gallery images (paths relative to the report folder).
struct GalleryEntry {
  std::string test_id;
  conformance::CaseConfiguration configuration;
  conformance::CaseStatus status = conformance::CaseStatus::pass;
  double flip_mean = 0, max_abs = 0;
  std::string reference_png, result_png, heatmap_png;  // empty when the images could not be written
};

// The worst offenders: per test its highest-FLIP configuration that ran (not folded) and is not a declared
// divergence (those are known and shown in the extremes table), the `count` highest.
std::vector<GalleryEntry> worst_offenders(const SweepAdvice& advice, int count);

struct SweepReport {
  SweepProvenance provenance;
  std::string budget;            // budget_text
  double time_tolerance = 0.05;  // AdvisorSettings::time_tolerance
  std::vector<conformance::CaseResult> results;
  SweepAdvice advice;
  std::vector<ExtremesRow> extremes;
  std::vector<GalleryEntry> gallery;
};

// Everything the page shows (data.js assigns it to window.MPSHADE_SWEEP; sweep.json holds it too).
nlohmann::json sweep_report_json(const SweepReport& report);
// One row per test × configuration: the configuration, whether folded, status, every error and cost figure.
std::string sweep_csv(const SweepReport& report);
// The advice as Markdown (per category shares and savings), appended to precision_sweep.md.
std::string advice_markdown(const SweepAdvice& advice, const std::string& budget, double time_tolerance);
// The targets the sweep's configurations ran on; over two or more, the advice is also counted by target.
std::set<std::string> swept_targets(const SweepAdvice& advice);

// Whether a file or folder of this name is one a report folder holds (the page's files, the data, the Markdown,
// images/): a folder holding anything else is never replaced by a report.
bool is_sweep_report_file(const std::string& name);

// Writes index.html, sweep.js, sweep.css, chart.min.js, data.js, sweep.json and sweep.csv into `folder` (which
// must exist; each file atomically). An error message naming the file, or empty.
std::string write_sweep_page(const SweepReport& report, const std::string& folder);

}  // namespace mpshade::reports
