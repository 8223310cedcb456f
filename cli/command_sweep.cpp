// mpshade sweep: write a precision-sweep report (cost and error per precision).
// Declared now so that the CLI shows its final shape; its implementation lands with the issue named below.
#include "cli/command.h"

namespace mpshade::cli {

Command add_sweep_command(CLI::App& parent) {
  return add_planned_command(parent, "sweep", "Write a precision-sweep report (cost and error per precision)",
                             "precision-sweep reports");
}

}  // namespace mpshade::cli
