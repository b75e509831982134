// motionsim: measure alignment and similarity of human motions. The
// commands are in commands/; parsing and error reporting in run_cli.cpp.
// `motionsim serve` is defined here too (its help and flag checks are this
// executable's) but runs in motionsim-serve (serve_main.cpp), which alone
// links the HTTP server and its TLS and compression libraries: loading them
// cost every other command about 7 ms of start-up.

#include <CLI/CLI.hpp>

#include "commands.h"
#include "malloc_tuning.h"
#include "run_cli.h"
#include "serve_exec.h"

int main(int argc, char** argv) {
  motionsim::cli::keep_freed_memory_for_reuse();
  CLI::App app;
  motionsim::cli::set_up_app(app);
  motionsim::cli::add_info_command(app);
  motionsim::cli::add_export_command(app);
  motionsim::cli::add_compare_command(app);
  motionsim::cli::add_bench_command(app);
  motionsim::cli::add_align_command(app);
  motionsim::cli::add_synth_command(app);
  motionsim::cli::add_evaluate_command(app);
  motionsim::cli::add_measure_command(app);
  motionsim::cli::add_view_command(app);
  motionsim::cli::add_index_command(app);
  motionsim::cli::add_search_command(app);
  motionsim::cli::add_serve_command(app, [argv](const motionsim::cli::serve::ServeOptions&) {
    motionsim::cli::exec_serve_executable(argv);
  });
  return motionsim::cli::run_cli(app, argc, argv);
}
