#include "cli_common.h"

#include <unistd.h>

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

std::string format_number(double value, int digits) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::ostringstream out;
  const double magnitude = std::abs(value);
  if (magnitude != 0.0 && (magnitude < 1e-4 || magnitude >= 1e7)) {
    out.precision(digits - 1);
    out << std::scientific << value;
  } else {
    out.precision(digits);
    out << value;
  }
  return out.str();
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
