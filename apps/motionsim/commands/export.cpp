// `motionsim export FILE --param P [--joints ...] [-o OUT.csv]`: joint data
// per frame as CSV, for use in other tools.

#include <charconv>
#include <iostream>
#include <sstream>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/core/atomic_file.h"
#include "motionsim/core/error.h"
#include "motionsim/io/load.h"
#include "motionsim/rotation/parameterisation.h"
#include "motionsim/skeleton/forward_kinematics.h"

namespace motionsim::cli {
namespace {

struct ExportOptions {
  std::string take;
  std::string file;
  std::string param;
  std::string output;
  JointOptions joints;
};

constexpr std::string_view kParams =
    "euler, quaternion, matrix, displacement, logmap, position, global-position";

// Shortest text that reads back to the same double.
void append_number(std::string& line, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  line.append(buffer, result.ptr);
}

// Rows = frames, columns = joint-axis values, with their header names.
struct Table {
  std::vector<std::string> header;
  Eigen::MatrixXd values;
};

Table position_table(const Motion& motion, const JointSubset& subset, bool global) {
  const std::size_t k = subset.index.size();
  std::vector<Eigen::Vector3d> positions(k * static_cast<std::size_t>(motion.frame_count()));
  if (global) {
    compute_global_joint_positions(motion, subset.index, positions);
  } else {
    compute_root_relative_positions(motion, subset.root, subset.index, positions);
  }
  Table table;
  table.values.resize(motion.frame_count(), static_cast<Eigen::Index>(3 * k));
  for (std::size_t i = 0; i < k; ++i) {
    for (const char* axis : {"x", "y", "z"})
      table.header.push_back(motion.skeleton().name(subset.index[i]) + ":" + axis);
  }
  for (int f = 0; f < motion.frame_count(); ++f) {
    for (std::size_t i = 0; i < k; ++i) {
      table.values.block<1, 3>(f, static_cast<Eigen::Index>(3 * i)) =
          positions[static_cast<std::size_t>(f) * k + i].transpose();
    }
  }
  return table;
}

Table rotation_table(const Motion& motion, const JointSubset& subset, Parameterisation p) {
  Table table;
  extract_series(motion, subset.index, p, table.values);
  for (int joint : subset.index) {
    for (std::string_view axis : parameterisation_axes(p)) {
      table.header.push_back(motion.skeleton().name(joint) + ":" + std::string(axis));
    }
  }
  return table;
}

void write_csv(const Table& table, std::ostream& out) {
  std::string line;
  for (std::size_t c = 0; c < table.header.size(); ++c) {
    if (c > 0) line += ',';
    line += table.header[c];
  }
  out << line << '\n';
  for (Eigen::Index f = 0; f < table.values.rows(); ++f) {
    line.clear();
    for (Eigen::Index c = 0; c < table.values.cols(); ++c) {
      if (c > 0) line += ',';
      append_number(line, table.values(f, c));
    }
    out << line << '\n';
  }
}

void run_export(const ExportOptions& options) {
  std::optional<Parameterisation> rotation_param;
  for (Parameterisation p : kAllParameterisations) {
    if (parameterisation_name(p) == options.param) rotation_param = p;
  }
  const bool is_position = options.param == "position" || options.param == "global-position";
  if (!rotation_param && !is_position) {
    throw_invalid_argument("unknown --param '" + options.param + "' (expected one of " +
                           std::string(kParams) + ")");
  }
  if (!options.output.empty())
    refuse_overwriting_inputs(options.output, {options.file, options.joints.joint_map_path});

  const Motion motion = load_motion(options.file, LoadOptions{options.take});
  const JointSubset subset = select_joints(motion.skeleton(), options.joints.selection(),
                                           options.joints.overrides(), options.file);
  const Table table = rotation_param
                          ? rotation_table(motion, subset, *rotation_param)
                          : position_table(motion, subset, options.param == "global-position");
  if (options.output.empty()) {
    write_csv(table, std::cout);
  } else {
    write_file_atomic(options.output, [&](std::ostream& out) { write_csv(table, out); });
  }
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* command =
      app.add_subcommand("export", "Write per-frame joint data as CSV (one row per frame)");
  add_take_option(*command, options->take);
  command->add_option("file", options->file, "BVH or FBX motion file")->required();
  command->add_option("--param", options->param, "What to export: " + std::string(kParams))
      ->required();
  command->add_option("-o,--output", options->output, "Output CSV file (default: standard output)");
  add_joint_options(*command, options->joints);
  command->callback([options] { run_export(*options); });
}

}  // namespace motionsim::cli
