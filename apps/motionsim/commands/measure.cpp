// `motionsim measure PATH... [--group REGEX] [--joints ...] [--joint-map FILE]
// [--band F] [--json]`: how the takes of each movement differ (offsets,
// amplitude, gamma, noise, locked axes, variance shares, timing and DTW path
// deviation; DTW recovery where ground truth is present). These are the
// measurements behind the synthetic generator's defaults (docs/synth.md).

#include <cmath>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/core/error.h"
#include "motionsim/eval/variation.h"

namespace motionsim::cli {
namespace {

struct MeasureOptions {
  std::vector<std::string> paths;
  std::optional<std::string> group;
  JointOptions joints;
  std::optional<double> band;
  bool json = false;
};

nlohmann::json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json to_json(const VariationReport& report) {
  nlohmann::json joints = nlohmann::json::array();
  for (const JointVariation& joint : report.joints) {
    nlohmann::json axes = nlohmann::json::object();
    for (int axis = 0; axis < 3; ++axis) {
      const AxisVariation& a = joint.axes[axis];
      axes[std::string(1, static_cast<char>('x' + axis))] = {
          {"range_deg", number_or_null(a.range_deg)},
          {"locked_takes", a.locked_takes},
          {"offset_rms_deg", number_or_null(a.offset_rms_deg)},
          {"amplitude_log_rms", number_or_null(a.amplitude_log_rms)},
          {"gamma_log_rms", number_or_null(a.gamma_log_rms)},
          {"residual_rms_deg", number_or_null(a.residual_rms_deg)},
          {"noise_deg", number_or_null(a.noise_deg)}};
    }
    joints.push_back({{"joint", joint.name},
                      {"rig_joint", joint.rig_joint},
                      {"euler_order", joint.euler_order},
                      {"variance_share", joint.variance_share},
                      {"axes", axes}});
  }
  nlohmann::json movements = nlohmann::json::array();
  for (const MovementTiming& m : report.movements) {
    nlohmann::json entry = {{"movement", m.name},
                            {"frames", m.frames},
                            {"length_ratio", m.length_ratio},
                            {"path_rms_deviation", m.path_rms_deviation},
                            {"path_max_deviation", m.path_max_deviation},
                            {"residual_rms_deg", m.residual_rms_deg}};
    entry["warp_recovery"] =
        m.warp_recovery ? nlohmann::json(*m.warp_recovery) : nlohmann::json(nullptr);
    movements.push_back(entry);
  }
  return {{"takes", report.take_count},
          {"joints", joints},
          {"movements", movements},
          {"summary",
           {{"offset_rms_deg", number_or_null(report.offset_rms_deg)},
            {"amplitude_log_rms", number_or_null(report.amplitude_log_rms)},
            {"gamma_log_rms", number_or_null(report.gamma_log_rms)},
            {"residual_rms_deg", number_or_null(report.residual_rms_deg)},
            {"noise_deg", number_or_null(report.noise_deg)},
            {"length_log_sd", number_or_null(report.length_log_sd)},
            {"length_ratio_median", number_or_null(report.length_ratio_median)},
            {"path_rms_deviation", number_or_null(report.path_rms_deviation)},
            {"warp_recovery", report.warp_recovery ? nlohmann::json(*report.warp_recovery)
                                                   : nlohmann::json(nullptr)}}},
          {"warnings", report.warnings}};
}

std::string cell(double value, int width) {
  std::ostringstream out;
  out << std::setw(width) << (std::isfinite(value) ? format_number(value) : std::string("-"));
  return out.str();
}

void print_text(const VariationReport& report) {
  std::cout << report.movements.size() << " movements, " << report.take_count
            << " takes; Euler channels as authored, aligned pairs by DTW\n\n";
  std::cout << "joint       rig joint       order axis     range  locked  offset RMS  ln amp RMS  "
               "ln gamma RMS"
               "  residual     noise\n";
  for (const JointVariation& joint : report.joints) {
    for (int axis = 0; axis < 3; ++axis) {
      const AxisVariation& a = joint.axes[axis];
      std::cout << std::left << std::setw(12) << (axis == 0 ? joint.name : "") << std::setw(16)
                << (axis == 0 ? joint.rig_joint : "") << std::setw(6)
                << (axis == 0 ? joint.euler_order : "") << std::right << std::setw(4)
                << static_cast<char>('x' + axis) << cell(a.range_deg, 10) << std::setw(5)
                << a.locked_takes << '/' << std::left << std::setw(3) << report.take_count
                << std::right << cell(a.offset_rms_deg, 11) << cell(a.amplitude_log_rms, 12)
                << cell(a.gamma_log_rms, 14) << cell(a.residual_rms_deg, 10)
                << cell(a.noise_deg, 10) << '\n';
    }
  }
  std::cout << "\nvariance share per joint:";
  for (const JointVariation& joint : report.joints)
    std::cout << "  " << joint.name << ' ' << format_number(joint.variance_share, 3);
  std::cout << "\n\nmovement                   frames           length ratio  path RMS dev  path "
               "max dev  residual  DTW recovery\n";
  for (const MovementTiming& m : report.movements) {
    std::ostringstream frames;
    frames << m.frames[0] << ' ' << m.frames[1] << ' ' << m.frames[2];
    std::cout << std::left << std::setw(27) << m.name << std::setw(17) << frames.str() << std::right
              << cell(m.length_ratio, 12) << cell(m.path_rms_deviation, 14)
              << cell(m.path_max_deviation, 14) << cell(m.residual_rms_deg, 10)
              << cell(m.warp_recovery.value_or(std::nan("")), 14) << '\n';
  }
  std::cout << "\nsummary: offset RMS " << format_number(report.offset_rms_deg)
            << " deg, ln amplitude RMS " << format_number(report.amplitude_log_rms)
            << ", ln gamma RMS " << format_number(report.gamma_log_rms) << ", residual RMS "
            << format_number(report.residual_rms_deg) << " deg, noise "
            << format_number(report.noise_deg) << " deg, ln length SD "
            << format_number(report.length_log_sd) << ", length ratio median "
            << format_number(report.length_ratio_median) << ", path RMS deviation median "
            << format_number(report.path_rms_deviation);
  if (report.warp_recovery) std::cout << ", DTW recovery " << format_number(*report.warp_recovery);
  std::cout << '\n';
}

void run_measure(const MeasureOptions& options) {
  VariationOptions variation;
  if (options.band && !(*options.band > 0.0 && std::isfinite(*options.band))) {
    throw_invalid_argument("--band must be a positive fraction of the longer clip");
  }
  variation.dtw.band = options.band;
  variation.joints = options.joints.selection();
  variation.joint_overrides = options.joints.overrides();
  const TakeGrouping grouping = group_takes(collect_take_files(options.paths), options.group);
  for (const EvaluationWarning& warning : grouping.warnings)
    std::cerr << "motionsim: warning: " << warning.line() << '\n';
  const VariationReport report = measure_variation(grouping, variation);
  if (options.json) {
    print_json(to_json(report));
  } else {
    print_text(report);
  }
}

}  // namespace

void add_measure_command(CLI::App& app) {
  auto options = std::make_shared<MeasureOptions>();
  CLI::App* command = app.add_subcommand(
      "measure",
      "Measure how takes of the same movement differ (the synthetic generator's calibration)");
  command
      ->add_option("paths", options->paths,
                   "BVH/FBX files and folders of them (folders: not recursive)")
      ->required();
  command->add_option("--group", options->group,
                      "Regex on the file name (no extension) giving the movement, as in evaluate");
  add_joint_options(*command, options->joints);
  command->add_option("--band", options->band,
                      "Sakoe-Chiba band for the DTW alignments (fraction); none by default");
  command->add_flag("--json", options->json, "Print the measurements as JSON");
  command->callback([options] { run_measure(*options); });
}

}  // namespace motionsim::cli
