// The perf dashboard: a static site written from the perf history — trends per metric across commits with a
// min–max band and the runs `perf check` flags, rate metrics against precision per pass kind, conformance
// summaries, the pass-count table with deltas and the run that changed each. No network assets: the page, its
// script, the data (data.js) and Chart.js (copied from Debian's libjs-chart.js) are all in the folder.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "perf/history_database.h"

namespace mpshade::perf {

struct DashboardAsset {
  const char* name;  // file name in the site
  const char* text;
};
// index.html, dashboard.js and dashboard.css from perf/dashboard/, page_common.js and page_common.css from
// reports/page/ (the code and styles both static pages share), embedded at build time.
const std::vector<DashboardAsset>& dashboard_assets();

// Everything the page shows, as the object data.js assigns to window.MPSHADE_PERF.
nlohmann::json dashboard_data(const HistoryDatabase& database, const std::string& database_path);

// Writes the site into `folder` (created if needed); each file is written whole or not at all. Returns an
// error message (naming the file or the missing package), or an empty string.
std::string write_dashboard(const HistoryDatabase& database, const std::string& database_path,
                            const std::string& folder);

}  // namespace mpshade::perf
