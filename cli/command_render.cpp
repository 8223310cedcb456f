// mpshade render: render a shader or test with the multipass executor on OSMesa.
// Declared now so that the CLI shows its final shape; its implementation lands with the issue named below.
#include "cli/command.h"

namespace mpshade::cli {

Command add_render_command(CLI::App& parent) {
  return add_planned_command(parent, "render", "Render a shader or test with the multipass executor on OSMesa",
                             "multipass executor, issue 5");
}

}  // namespace mpshade::cli
