#include "cli_common.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace motionsim::cli {

JointMapOverrides JointOptions::overrides() const {
  if (joint_map_path.empty()) return {};
  return load_joint_map_csv(joint_map_path);
}

void add_joint_options(CLI::App& command, JointOptions& options) {
  command
      .add_option("--joints", options.joints,
                  "Joints to measure: 'paper' (the eight), 'all', or a comma list of paper or rig "
                  "joint names")
      ->capture_default_str();
  command.add_option("--joint-map", options.joint_map_path,
                     "CSV of paper_joint,rig_joint lines overriding the built-in joint names");
}

void add_take_option(CLI::App& command, std::string& take) {
  command.add_option("--take", take,
                     "FBX take (animation stack) to load, by name; default: the file's first");
}

void print_json(const nlohmann::json& value) {
  // nlohmann writes doubles with the shortest representation that reads back
  // exactly, which is full precision.
  std::cout << value.dump(2) << '\n';
}

namespace {

// Request fields whose flag is not "--" + the field with '-' for '_'. An
// empty command applies to every command; a command's own entry wins.
struct FieldFlag {
  std::string_view command;
  std::string_view field;
  std::string_view flag;
};
constexpr FieldFlag kFieldFlags[] = {
    {"", "k", "-k"},
    {"", "queries", "QUERY"},
    {"", "paths", "PATH"},
    {"", "library", "LIBRARY"},
    {"index info", "index", "LIBRARY"},
    {"index evaluate", "index", "LIBRARY"},
    {"index evaluate", "queries", "--queries"},
    {"", "out_dir", "--out"},
    {"", "sequence_frames", "--sequence"},
    {"", "transition_s", "--transition"},
    {"", "utw_modes", "--utw"},
    {"synth", "synth", ""},      // the synthetic data set's options as a whole
    {"compare", "metrics", ""},  // the message lists the valid metric names
    {"evaluate", "metrics", "--metric"},
};

}  // namespace

std::string flag_for(std::string_view command, std::string_view field) {
  const FieldFlag* found = nullptr;
  for (const FieldFlag& entry : kFieldFlags) {
    if (entry.field != field) continue;
    if (entry.command == command) return std::string(entry.flag);
    if (entry.command.empty()) found = &entry;
  }
  if (found != nullptr) return std::string(found->flag);
  std::string flag = "--" + std::string(field);
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

void refuse_problems(std::string_view command, const std::vector<RequestProblem>& problems) {
  if (problems.empty()) return;
  std::string message;
  for (const RequestProblem& problem : problems) {
    const std::string flag = flag_for(command, problem.field);
    message += (message.empty() ? "" : "; ") +
               (flag.empty() ? problem.message : flag + ": " + problem.message);
  }
  // No field: the flags are in the message already.
  throw Error(ErrorKind::kInvalidArgument, message);
}

std::string error_line(std::string_view command, const Error& error) {
  if (error.field().empty()) return error.what();
  const std::string flag = flag_for(command, error.field());
  return flag.empty() ? error.what() : flag + ": " + error.what();
}

bool stderr_is_terminal() { return isatty(fileno(stderr)) != 0; }

void print_error(const std::string& message) {
  // One line, whatever the message holds.
  std::string line = message;
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  std::cerr << "motionsim: error: " << line << '\n';
}

}  // namespace motionsim::cli
