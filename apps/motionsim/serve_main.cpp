// motionsim-serve: the executable `motionsim serve` runs (serve_exec.cpp),
// started with motionsim's own command line (`motionsim-serve serve
// LIBRARY.msidx ...`): the same `serve` command (commands/serve.cpp), parsed
// and reported as motionsim does (run_cli.cpp), run by the server
// (serve/server.cpp).

#include <CLI/CLI.hpp>

#include "commands.h"
#include "malloc_tuning.h"
#include "run_cli.h"
#include "serve/server.h"

int main(int argc, char** argv) {
  motionsim::cli::keep_freed_memory_for_reuse();
  CLI::App app;
  motionsim::cli::set_up_app(app);
  motionsim::cli::add_serve_command(app, motionsim::cli::serve::run_server);
  return motionsim::cli::run_cli(app, argc, argv);
}
