// Finding and reading Debian's Chart.js (see chart_js.h).
#include "reports/chart_js.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace mpshade::reports {

ChartJs read_chart_js() {
  ChartJs chart;
  std::filesystem::path found;
  for (const char* name : {"chart.umd.js", "chart.min.js", "Chart.min.js", "chart.js"}) {
    std::filesystem::path candidate = std::filesystem::path(chart_js_folder) / name;
    std::error_code ignored;
    if (std::filesystem::is_regular_file(candidate, ignored)) {
      found = candidate;
      break;
    }
  }
  if (found.empty()) {
    chart.problem = std::string("Chart.js not found in ") + chart_js_folder +
                    ": install the Debian package libjs-chart.js (./ci/setup installs it)";
    return chart;
  }
  std::ifstream in(found, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) {
    chart.problem = "cannot read " + found.string();
    return chart;
  }
  chart.text = text.str();
  return chart;
}

}  // namespace mpshade::reports
