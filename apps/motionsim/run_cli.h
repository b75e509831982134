#pragma once
// The parse-run-report of a motionsim executable, shared by `motionsim` and
// `motionsim-serve` so that both answer a bad command line, a library error
// or an exception with the same line on stderr and the same exit code.

#include <CLI/CLI.hpp>

namespace motionsim::cli {

// The application both executables start from (name and description: the
// first line of `--help`), with its `--version` flag.
void set_up_app(CLI::App& app);

// Parses argv into `app` and runs the chosen command; returns the exit code
// (0, or the error kind's: exit_code in motionsim/core/error.h).
int run_cli(CLI::App& app, int argc, char** argv);

}  // namespace motionsim::cli
