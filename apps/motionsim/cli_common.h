#pragma once
// What every command shares: joint options, loading, JSON and number output.
// No maths here: commands parse arguments, call the library and print.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "motionsim/core/error.h"
#include "motionsim/core/motion.h"
#include "motionsim/jobs/number_text.h"
#include "motionsim/jobs/request.h"
#include "motionsim/skeleton/joint_map.h"

namespace motionsim::cli {

// Thrown by a command that did its work but must exit non-zero without an
// error line (e.g. `index build` when some files were skipped: it has
// already printed a warning per file and a summary). main returns `code`.
struct ExitStatus {
  int code;
};

// --joints and --joint-map, as every measuring command takes them.
struct JointOptions {
  std::string joints = "paper";
  std::string joint_map_path;

  JointSelection selection() const { return JointSelection{joints}; }
  JointMapOverrides overrides() const;  // loads the CSV when given
};
void add_joint_options(CLI::App& command, JointOptions& options);

// --take NAME (the FBX animation stack to load), as every loading command takes it.
void add_take_option(CLI::App& command, std::string& take);

// Prints JSON to stdout with full double precision.
void print_json(const nlohmann::json& value);

// A number for people (the library's, so every front end prints the same).
using ::motionsim::format_number;

// The flag (or argument name) that gives a request field on `command`'s
// line ("search", "index info"): the one table of the CLI (cli_common.cpp)
// where it is not "--" and the field with '-' for '_'; "" for a field whose
// messages need no flag.
std::string flag_for(std::string_view command, std::string_view field);

// Refuses a request the library found problems with (Error(kInvalidArgument),
// exit 1): each problem prefixed by the flag of its field ("--band: band
// must ...").
void refuse_problems(std::string_view command, const std::vector<RequestProblem>& problems);

// The error line for a library Error raised while running `command`: its
// what(), prefixed by the flag of its field when it names one
// ("-k: k must be at least 1, got 0").
std::string error_line(std::string_view command, const Error& error);

bool stderr_is_terminal();

// The one-line error format of the CLI.
void print_error(const std::string& message);

}  // namespace motionsim::cli
