// Placeholder until the synth command lands.
#include "commands.h"
#include "motionsim/core/error.h"

namespace motionsim::cli {

void add_synth_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("synth", "(not yet available)");
  command->allow_extras();
  command->callback([] { throw_usage("the synth command is not available yet"); });
}

}  // namespace motionsim::cli
