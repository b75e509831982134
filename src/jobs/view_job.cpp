#include "motionsim/jobs/view_job.h"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "motionsim/jobs/number_text.h"
#include "motionsim/view/viewer_page.h"

namespace motionsim {

std::vector<RequestProblem> ViewRequest::validate() const {
  std::vector<RequestProblem> problems;
  if (!parse_view_warp(warp))
    problems.push_back({"warp", "unknown warp '" + warp + "' (expected dtw, utw or none)"});
  check_utw(utw, problems);
  check_band(band, problems);
  check_dtw_cost("cost", cost, problems);
  return problems;
}

ViewerOptions ViewRequest::options() const {
  throw_if_invalid(validate());
  ViewerOptions options;
  options.initial = *parse_view_warp(warp);
  options.utw = *parse_utw_mode(utw);
  options.dtw.band = band;
  options.dtw.cost = *parse_dtw_cost(cost);
  return options;
}

ViewReport run_view(const Motion& a, const Motion& b, const ViewRequest& request,
                    const std::string& source_a, const std::string& source_b,
                    const JointMapOverrides& joint_map) {
  const ViewerOptions options = request.options();
  const JointPairing joints =
      pair_joints(a.skeleton(), b.skeleton(), request.joints, joint_map, source_a, source_b);
  ViewReport report;
  report.a = source_a;
  report.b = source_b;
  report.warp = request.warp;
  report.utw = request.utw;
  report.cost = std::string(dtw_cost_name(options.dtw.cost));
  report.frames_a = a.frame_count();
  report.frames_b = b.frame_count();
  report.fps_b = b.fps();
  report.data =
      build_viewer_data(a, b, joints, options, std::filesystem::path(source_a).filename().string(),
                        std::filesystem::path(source_b).filename().string());
  report.html = viewer_html(report.data);
  return report;
}

std::string view_report_json(const ViewReport& report, const std::string& output, int indent) {
  const ViewerData& data = report.data;
  const ViewerAlignment& shown = data.alignment(*parse_view_warp(report.warp));
  nlohmann::json out;
  out["a"] = report.a;
  out["b"] = report.b;
  out["output"] = output;
  out["bytes"] = report.html.size();
  out["frames_a"] = report.frames_a;
  out["frames_b"] = report.frames_b;
  out["fps_b"] = report.fps_b;
  out["warp"] = report.warp;
  out["utw"] = report.utw;
  out["joints"] = data.joint_labels;
  out["dtw_cost_kind"] = report.cost;
  out["dtw_cost"] = data.dtw_total_cost;
  out["dtw_path_length"] = data.dtw_path.size();
  nlohmann::json scores = nullptr;
  if (!shown.scores.empty()) {
    scores = nlohmann::json::object();
    for (std::size_t i = 0; i < data.metrics.size(); ++i)
      scores[data.metrics[i].name()] = shown.scores[i];
  }
  out["scores"] = scores;
  return out.dump(indent);
}

std::string view_report_text(const ViewReport& report, const std::string& output) {
  const ViewerAlignment& shown = report.data.alignment(*parse_view_warp(report.warp));
  std::ostringstream out;
  out << "wrote " << output << " ("
      << format_number(static_cast<double>(report.html.size()) / 1e6, 3) << " MB): A " << report.a
      << " (" << report.frames_a << " frames) vs B " << report.b << " (" << report.frames_b
      << " frames, " << format_number(report.fps_b) << " fps), " << report.data.joint_labels.size()
      << " joints, shown by " << report.warp << "\n";
  if (!shown.note.empty()) out << "  note: " << shown.note << "\n";
  return out.str();
}

}  // namespace motionsim
