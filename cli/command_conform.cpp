// mpshade conform: run the conformance corpus against the reference.
// Declared now so that the CLI shows its final shape; its implementation lands with the issue named below.
#include "cli/command.h"

namespace mpshade::cli {

Command add_conform_command(CLI::App& parent) {
  return add_planned_command(parent, "conform", "Run the conformance corpus against the reference",
                             "conformance corpus, issue 7");
}

}  // namespace mpshade::cli
