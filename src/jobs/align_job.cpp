#include "motionsim/jobs/align_job.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "motionsim/jobs/number_text.h"
#include "motionsim/warp/uniform_time_warp.h"

namespace motionsim {

std::vector<RequestProblem> AlignRequest::validate() const {
  std::vector<RequestProblem> problems;
  check_dtw_cost("cost", cost, problems);
  check_band(band, problems);
  return problems;
}

DtwOptions AlignRequest::options() const {
  throw_if_invalid(validate());
  DtwOptions options;
  options.cost = *parse_dtw_cost(cost);
  options.band = band;
  return options;
}

AlignResult run_align(const Motion& input, const Motion& target, const AlignRequest& request,
                      const std::string& source_input, const std::string& source_target,
                      const JointMapOverrides& joint_map_input,
                      const JointMapOverrides& joint_map_target) {
  const DtwOptions options = request.options();
  JointPairing joints = pair_joints(input.skeleton(), target.skeleton(), request.joints,
                                    joint_map_input, joint_map_target, source_input, source_target);
  DtwResult warp = dynamic_time_warp(input, target, joints, options);
  Motion aligned = apply_time_warp(input, warp, target.fps());
  return {std::move(joints), std::move(warp), std::move(aligned)};
}

AlignReport align_report(const Motion& input, const Motion& target, const AlignRequest& request,
                         const AlignResult& result, std::string source_input,
                         std::string source_target, std::string output, std::string path) {
  AlignReport report;
  report.input = std::move(source_input);
  report.target = std::move(source_target);
  report.output = std::move(output);
  report.path = std::move(path);
  report.frames = target.frame_count();
  report.input_frames = input.frame_count();
  report.aligned_frames = result.aligned.frame_count();
  report.aligned_fps = result.aligned.fps();
  report.cost_kind = std::string(dtw_cost_name(*parse_dtw_cost(request.cost)));
  report.band = request.band;
  report.band_half_width = result.warp.band_half_width;
  report.total_cost = result.warp.total_cost;
  report.path_length = result.warp.path.size();
  report.joints = result.joints.names;
  report.mean_angular_before =
      mean_lockstep_cost(resample_uniform(input, target.frame_count()), target, result.joints);
  report.mean_angular_after = mean_lockstep_cost(result.aligned, target, result.joints);
  return report;
}

std::string align_report_json(const AlignReport& report, int indent) {
  nlohmann::json out;
  out["input"] = report.input;
  out["target"] = report.target;
  out["frames"] = report.frames;
  out["input_frames"] = report.input_frames;
  out["cost"] = report.total_cost;
  out["path_length"] = report.path_length;
  out["band"] = report.band ? nlohmann::json(*report.band) : nlohmann::json(nullptr);
  out["band_half_width"] = report.band_half_width >= 0 ? nlohmann::json(report.band_half_width)
                                                       : nlohmann::json(nullptr);
  out["cost_kind"] = report.cost_kind;
  out["joints"] = report.joints;
  out["mean_angular_before"] = report.mean_angular_before;
  out["mean_angular_after"] = report.mean_angular_after;
  out["output"] = report.output;
  out["path"] = report.path.empty() ? nlohmann::json(nullptr) : nlohmann::json(report.path);
  return out.dump(indent);
}

std::string align_report_text(const AlignReport& report) {
  std::ostringstream out;
  out << "aligned " << report.input << " (" << report.input_frames << " frames) onto "
      << report.target << " (" << report.frames << " frames)\n"
      << "  cost:        " << report.cost_kind << " over " << report.joints.size() << " joints"
      << (report.band ? ", band " + format_number(*report.band) + " (" +
                            std::to_string(report.band_half_width) + " frames)"
                      : std::string(", no band"))
      << "\n"
      << "  path length: " << report.path_length << " cells\n"
      << "  total cost:  " << format_number(report.total_cost) << "\n"
      << "  mean angular distance per joint and frame: "
      << format_number(report.mean_angular_before) << " stretched uniformly, "
      << format_number(report.mean_angular_after) << " aligned\n"
      << "  wrote " << report.output << " (" << report.aligned_frames << " frames at "
      << format_number(report.aligned_fps) << " fps)\n";
  if (!report.path.empty()) out << "  wrote " << report.path << " (target_frame,input_frame)\n";
  return out.str();
}

}  // namespace motionsim
