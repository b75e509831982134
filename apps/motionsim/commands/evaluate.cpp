// Placeholder until the evaluate command lands.
#include "commands.h"
#include "motionsim/core/error.h"

namespace motionsim::cli {

void add_evaluate_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("evaluate", "(not yet available)");
  command->allow_extras();
  command->callback([] { throw_usage("the evaluate command is not available yet"); });
}

}  // namespace motionsim::cli
