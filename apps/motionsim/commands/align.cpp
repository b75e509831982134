// Placeholder until the align command lands.
#include "commands.h"
#include "motionsim/core/error.h"

namespace motionsim::cli {

void add_align_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("align", "(not yet available)");
  command->allow_extras();
  command->callback([] { throw_usage("the align command is not available yet"); });
}

}  // namespace motionsim::cli
