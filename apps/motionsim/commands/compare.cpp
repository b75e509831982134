// Placeholder until the compare command lands.
#include "commands.h"
#include "motionsim/core/error.h"

namespace motionsim::cli {

void add_compare_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("compare", "(not yet available)");
  command->allow_extras();
  command->callback([] { throw_usage("the compare command is not available yet"); });
}

}  // namespace motionsim::cli
