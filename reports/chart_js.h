// Chart.js for mpshade's static pages (the perf dashboard, the sweep report): read from where Debian's
// libjs-chart.js installs it, to be copied beside the page, so that no page loads anything from the network.
#pragma once

#include <string>

namespace mpshade::reports {

inline constexpr const char* chart_js_folder = "/usr/share/javascript/chart.js";

struct ChartJs {
  std::string text;     // the script, when found
  std::string problem;  // otherwise: what is missing and what to install
};
// The first of chart.umd.js, chart.min.js, Chart.min.js and chart.js found in chart_js_folder.
ChartJs read_chart_js();

}  // namespace mpshade::reports
