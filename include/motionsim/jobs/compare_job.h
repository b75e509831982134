#pragma once
// The compare job (`motionsim compare A B`, Python's compare, score_pairs
// and pairwise, motionsim.distributed.pairwise): the request and its
// checks, the run, and the report's JSON document and table. The scoring
// itself: motionsim/metrics/compare.h.

#include <optional>
#include <string>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/jobs/request.h"
#include "motionsim/metrics/compare.h"

namespace motionsim {

struct CompareRequest {
  std::vector<std::string> metrics;  // metric names; empty: all 19, in Table 1 order
  std::string warp = "utw";          // utw, none or dtw
  std::string utw = "slerp";         // slerp or euler
  std::optional<double> band;        // Sakoe-Chiba band of the DTW (warp dtw), > 0
  JointSelection joints;             // default: the paper's eight

  std::vector<RequestProblem> validate() const;
  // The scoring options (joint maps left empty); throws Error(kInvalidArgument)
  // listing every problem.
  CompareOptions options() const;
};

struct CompareReport {
  std::string a;  // the clips' names (their paths, or a Motion's source)
  std::string b;
  std::string warp;
  std::string utw;
  CompareResult result;
};

// Scores `a` against `b` (each with its rig's joint map) as the request says.
CompareReport run_compare(const Motion& a, const Motion& b, const CompareRequest& request,
                          const std::string& source_a, const std::string& source_b,
                          const JointMapOverrides& joint_map_a = {},
                          const JointMapOverrides& joint_map_b = {});

// `motionsim compare --json`'s document, indented by `indent` spaces.
std::string compare_report_json(const CompareReport& report, int indent = 2);
// `motionsim compare`'s table for people.
std::string compare_report_text(const CompareReport& report);

}  // namespace motionsim
