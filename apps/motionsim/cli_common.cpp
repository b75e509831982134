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

void refuse_problems(const std::vector<RequestProblem>& problems,
                     const std::vector<std::pair<std::string, std::string>>& flags) {
  std::vector<RequestProblem> worded;
  for (const RequestProblem& problem : problems) {
    std::string flag = "--" + problem.field;
    std::replace(flag.begin(), flag.end(), '_', '-');
    for (const auto& [field, name] : flags) {
      if (field == problem.field) flag = name;
    }
    worded.push_back(
        {problem.field, flag.empty() ? problem.message : flag + ": " + problem.message});
  }
  throw_if_invalid(worded);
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
