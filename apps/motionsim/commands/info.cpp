// Placeholder until the info command lands.
#include "commands.h"
#include "motionsim/core/error.h"

namespace motionsim::cli {

void add_info_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("info", "(not yet available)");
  command->allow_extras();
  command->callback([] { throw_usage("the info command is not available yet"); });
}

}  // namespace motionsim::cli
