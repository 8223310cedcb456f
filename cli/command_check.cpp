// mpshade check: parse and type-check ISL shaders and report diagnostics.
// Declared now so that the CLI shows its final shape; its implementation lands with the issue named below.
#include "cli/command.h"

namespace mpshade::cli {

Command add_check_command(CLI::App& parent) {
  return add_planned_command(parent, "check", "Parse and type-check ISL shaders and report diagnostics",
                             "front end, issue 3");
}

}  // namespace mpshade::cli
