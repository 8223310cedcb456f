// mpshade compile: compile a shader into its list of OpenGL passes.
// Declared now so that the CLI shows its final shape; its implementation lands with the issue named below.
#include "cli/command.h"

namespace mpshade::cli {

Command add_compile_command(CLI::App& parent) {
  return add_planned_command(parent, "compile", "Compile a shader into its list of OpenGL passes",
                             "multipass compiler, issue 5");
}

}  // namespace mpshade::cli
