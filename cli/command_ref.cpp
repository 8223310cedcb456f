// mpshade ref: render a shader or test with the scalar fp64 reference interpreter.
// Declared now so that the CLI shows its final shape; its implementation lands with the issue named below.
#include "cli/command.h"

namespace mpshade::cli {

Command add_ref_command(CLI::App& parent) {
  return add_planned_command(parent, "ref", "Render a shader or test with the scalar fp64 reference interpreter",
                             "reference renderer, issue 4");
}

}  // namespace mpshade::cli
