// Subcommands that are declared in the CLI before their implementation lands.
#include <cstdio>
#include <string>

#include "cli/command.h"
#include "cli/exit_codes.h"

namespace mpshade::cli {

Command add_planned_command(CLI::App& parent, const char* name, const char* description, const char* planned_in) {
  std::string full_description = std::string(description) + " [not available yet: " + planned_in + "]";
  CLI::App* app = parent.add_subcommand(name, full_description);
  // Accept the arguments a later version will take: running it says "not available yet" whatever they are.
  app->allow_extras();
  std::string command_name = name;
  std::string issue = planned_in;
  return {app, [command_name, issue] {
            std::fprintf(stderr, "mpshade %s: error: not available yet (%s); see docs/ARCHITECTURE.md, Status\n",
                         command_name.c_str(), issue.c_str());
            return exit_failure;
          }};
}

}  // namespace mpshade::cli
