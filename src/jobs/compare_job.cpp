#include "motionsim/jobs/compare_job.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "motionsim/core/error.h"
#include "motionsim/jobs/number_text.h"
#include "motionsim/jobs/text_table.h"

namespace motionsim {
std::vector<RequestProblem> CompareRequest::validate() const {
  std::vector<RequestProblem> problems;
  try {
    select_metrics(metrics);
  } catch (const Error& e) {
    problems.push_back({"metrics", e.message()});
  }
  if (!parse_warp_mode(warp))
    problems.push_back({"warp", "unknown warp '" + warp + "' (expected utw, none or dtw)"});
  check_utw(utw, problems);
  check_band(band, problems);
  return problems;
}

CompareOptions CompareRequest::options() const {
  throw_if_invalid(validate());
  CompareOptions options;
  options.metrics = select_metrics(metrics);
  options.warp = *parse_warp_mode(warp);
  options.utw = *parse_utw_mode(utw);
  options.dtw.band = band;
  options.joints = joints;
  return options;
}

CompareReport run_compare(const Motion& a, const Motion& b, const CompareRequest& request,
                          const std::string& source_a, const std::string& source_b,
                          const JointMapOverrides& joint_map_a,
                          const JointMapOverrides& joint_map_b) {
  CompareOptions options = request.options();
  options.joint_map_a = joint_map_a;
  options.joint_map_b = joint_map_b;
  CompareReport report;
  report.a = source_a;
  report.b = source_b;
  report.warp = request.warp;
  report.utw = request.utw;
  report.result = compare_motions(a, b, options, source_a, source_b);
  return report;
}

std::string compare_report_json(const CompareReport& report, int indent) {
  const CompareResult& result = report.result;
  nlohmann::json out;
  out["a"] = report.a;
  out["b"] = report.b;
  out["frames"] = result.frames;
  out["warp"] = report.warp;
  out["utw"] = report.utw;
  out["joints"] = result.joints.names;
  nlohmann::json scores = nlohmann::json::object();
  nlohmann::json per_joint = nlohmann::json::object();
  for (std::size_t i = 0; i < result.metrics.size(); ++i) {
    const std::string name = result.metrics[i].name();
    scores[name] = result.scores[i].score;
    nlohmann::json joint_values = nlohmann::json::object();
    for (int j = 0; j < result.joints.size(); ++j)
      joint_values[result.joints.names[j]] = result.scores[i].per_joint[j];
    per_joint[name] = joint_values;
  }
  out["scores"] = scores;
  out["per_joint"] = per_joint;
  return out.dump(indent);
}

std::string compare_report_text(const CompareReport& report) {
  const CompareResult& result = report.result;
  const JointPairing& joints = result.joints;
  std::ostringstream out;
  out << "A: " << report.a << "\nB: " << report.b << "\n";
  out << "frames: " << result.frames << "  warp: " << report.warp;
  if (report.warp == "utw") out << " (" << report.utw << ")";
  out << "  joints: " << joints.size() << "\n";
  out << "correlations: 1 = identical (higher is more similar); distances: 0 = identical\n\n";

  // Per-joint columns only while the table stays readable; JSON has all.
  constexpr int kMaxJointColumns = 10;
  const bool joint_columns = joints.size() <= kMaxJointColumns;
  std::size_t metric_width = 6;
  for (const Metric& metric : result.metrics)
    metric_width = std::max(metric_width, metric.name().size());
  std::vector<std::size_t> widths;
  out << pad("metric", metric_width + 2) << pad("score", 12);
  if (joint_columns) {
    for (const std::string& name : joints.names) {
      widths.push_back(std::max<std::size_t>(name.size(), 10) + 2);
      out << pad(name, widths.back());
    }
  }
  out << "\n";
  for (std::size_t i = 0; i < result.metrics.size(); ++i) {
    out << pad(result.metrics[i].name(), metric_width + 2)
        << pad(format_number(result.scores[i].score), 12);
    if (joint_columns) {
      for (std::size_t j = 0; j < result.scores[i].per_joint.size(); ++j)
        out << pad(format_number(result.scores[i].per_joint[j]), widths[j]);
    }
    out << "\n";
  }
  if (!joint_columns)
    out << "\n(" << joints.size() << " joints: per-joint values in the JSON document)\n";
  return out.str();
}

}  // namespace motionsim
