// mpshade diff: compare two images with FLIP and numeric metrics.
// Declared now so that the CLI shows its final shape; its implementation lands with the issue named below.
#include "cli/command.h"

namespace mpshade::cli {

Command add_diff_command(CLI::App& parent) {
  return add_planned_command(parent, "diff", "Compare two images with FLIP and numeric metrics",
                             "image metrics, issue 6");
}

}  // namespace mpshade::cli
