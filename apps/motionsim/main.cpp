// motionsim: measure alignment and similarity of human motions.
//
// Exit codes: 0 success, else the library error kind's (exit_code in
// motionsim/core/error.h; README.md documents them). Errors are one line on
// stderr beginning "motionsim: error:", the flag of the request field at
// fault first when the error names one.

#include <CLI/CLI.hpp>
#include <exception>
#include <new>
#include <string>

#include "cli_common.h"
#include "commands.h"
#include "malloc_tuning.h"
#include "motionsim/core/error.h"
#include "motionsim/version.h"

namespace {

// The subcommand being run ("search", "index info"), for wording errors.
std::string command_name(const CLI::App& app) {
  std::string name;
  const CLI::App* at = &app;
  while (true) {
    const auto parsed = at->get_subcommands();
    if (parsed.empty()) break;
    at = parsed.front();
    name += (name.empty() ? "" : " ") + at->get_name();
  }
  return name;
}

}  // namespace

int main(int argc, char** argv) {
  motionsim::cli::keep_freed_memory_for_reuse();
  CLI::App app{"motionsim: alignment and similarity of human motions (Randall et al. 2023)",
               "motionsim"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "motionsim " + std::string(motionsim::kVersion));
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
  motionsim::cli::add_serve_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    motionsim::cli::print_error(e.what() + std::string(" (see motionsim --help)"));
    return motionsim::exit_code(motionsim::ErrorKind::kInvalidArgument);
  } catch (const motionsim::cli::ExitStatus& status) {
    return status.code;
  } catch (const motionsim::Error& e) {
    motionsim::cli::print_error(motionsim::cli::error_line(command_name(app), e));
    return motionsim::exit_code(e.kind());
  } catch (const std::bad_alloc&) {
    motionsim::cli::print_error("out of memory");
    return motionsim::exit_code(motionsim::ErrorKind::kResourceLimit);
  } catch (const std::exception& e) {
    motionsim::cli::print_error(e.what());
    return motionsim::exit_code(motionsim::ErrorKind::kInternal);
  }
  return 0;
}
