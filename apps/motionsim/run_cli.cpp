// Exit codes: 0 success, else the library error kind's (exit_code in
// motionsim/core/error.h; README.md documents them). Errors are one line on
// stderr beginning "motionsim: error:", the flag of the request field at
// fault first when the error names one.

#include "run_cli.h"

#include <exception>
#include <new>
#include <string>

#include "cli_common.h"
#include "motionsim/core/error.h"
#include "motionsim/version.h"

namespace motionsim::cli {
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

void set_up_app(CLI::App& app) {
  app.description("motionsim: alignment and similarity of human motions (Randall et al. 2023)");
  app.name("motionsim");
  app.require_subcommand(1);
  app.set_version_flag("--version", "motionsim " + std::string(kVersion));
}

int run_cli(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    print_error(e.what() + std::string(" (see motionsim --help)"));
    return exit_code(ErrorKind::kInvalidArgument);
  } catch (const ExitStatus& status) {
    return status.code;
  } catch (const Error& e) {
    print_error(error_line(command_name(app), e));
    return exit_code(e.kind());
  } catch (const std::bad_alloc&) {
    print_error("out of memory");
    return exit_code(ErrorKind::kResourceLimit);
  } catch (const std::exception& e) {
    print_error(e.what());
    return exit_code(ErrorKind::kInternal);
  }
  return 0;
}

}  // namespace motionsim::cli
