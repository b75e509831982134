// Placeholder until the bench command lands.
#include "commands.h"
#include "motionsim/core/error.h"

namespace motionsim::cli {

void add_bench_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("bench", "(not yet available)");
  command->allow_extras();
  command->callback([] { throw_usage("the bench command is not available yet"); });
}

}  // namespace motionsim::cli
