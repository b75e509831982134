// Placeholder until the export command lands.
#include "commands.h"
#include "motionsim/core/error.h"

namespace motionsim::cli {

void add_export_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("export", "(not yet available)");
  command->allow_extras();
  command->callback([] { throw_usage("the export command is not available yet"); });
}

}  // namespace motionsim::cli
