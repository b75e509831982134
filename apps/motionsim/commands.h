#pragma once
// One function per command; each adds its subcommand to the app.

#include <CLI/CLI.hpp>
#include <functional>

#include "serve/serve_options.h"

namespace motionsim::cli {

void add_info_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_align_command(CLI::App& app);
void add_synth_command(CLI::App& app);
void add_evaluate_command(CLI::App& app);
void add_measure_command(CLI::App& app);
void add_view_command(CLI::App& app);
void add_index_command(CLI::App& app);
// `index evaluate` (commands/index_evaluate.cpp), added by add_index_command.
void add_index_evaluate_command(CLI::App& index);
void add_search_command(CLI::App& app);
// `serve`: its flags, parsed into ServeOptions and handed to `run` (main.cpp:
// start motionsim-serve; serve_main.cpp: the server).
using ServeRunner = std::function<void(const serve::ServeOptions&)>;
void add_serve_command(CLI::App& app, ServeRunner run);

}  // namespace motionsim::cli
