// mpshade perf: record pass counts and fill rates into the perf history.
// Declared now so that the CLI shows its final shape; its implementation lands with the issue named below.
#include "cli/command.h"

namespace mpshade::cli {

Command add_perf_command(CLI::App& parent) {
  return add_planned_command(parent, "perf", "Record pass counts and fill rates into the perf history",
                             "perf dashboard");
}

}  // namespace mpshade::cli
