// The sweep report page's own files (reports/page/: index.html, sweep.js, sweep.css), embedded at build time
// by cmake/embed_text_files.cmake so that `mpshade sweep` needs nothing from the source tree.
#pragma once

#include <vector>

namespace mpshade::reports {

struct SweepPageAsset {
  const char* name;  // file name in the report folder
  const char* text;
};
const std::vector<SweepPageAsset>& sweep_page_assets();

}  // namespace mpshade::reports
