#pragma once
// The align job (`motionsim align INPUT TARGET`, Python's align): the
// request and its checks, the run (dynamic time warping of the input onto
// the target, eqs. 6 and 7 of the paper), and the report's JSON document
// and text. The warping itself: motionsim/warp/dynamic_time_warp.h.

#include <optional>
#include <string>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/jobs/request.h"
#include "motionsim/skeleton/joint_map.h"
#include "motionsim/warp/dynamic_time_warp.h"

namespace motionsim {

struct AlignRequest {
  std::string cost = "angular";  // frame cost: angular (eq. 1) or position (root-relative)
  std::optional<double> band;    // Sakoe-Chiba band, a fraction of the longer clip, > 0
  JointSelection joints;         // default: the paper's eight

  std::vector<RequestProblem> validate() const;
  // The DTW options; throws Error(kInvalidArgument) listing every problem.
  DtwOptions options() const;
};

struct AlignResult {
  JointPairing joints;  // the joints the cost is summed over
  DtwResult warp;       // the path, its cost and band
  Motion aligned;       // the input on the target's frames and rate
};

// Aligns `input` onto `target` (each resolving the selection with its map).
AlignResult run_align(const Motion& input, const Motion& target, const AlignRequest& request,
                      const std::string& source_input, const std::string& source_target,
                      const JointMapOverrides& joint_map_input = {},
                      const JointMapOverrides& joint_map_target = {});

// What `motionsim align` reports of a run.
struct AlignReport {
  std::string input;  // the clips' names (paths)
  std::string target;
  std::string output;  // the aligned clip written, and the path CSV (empty: none)
  std::string path;
  int frames = 0;        // the target's
  int input_frames = 0;  // the input's
  int aligned_frames = 0;
  double aligned_fps = 0.0;
  std::string cost_kind;
  std::optional<double> band;
  int band_half_width = -1;  // -1: no band
  double total_cost = 0.0;
  std::size_t path_length = 0;
  std::vector<std::string> joints;
  // Eq. 1 per joint and frame against the target: after stretching the
  // input uniformly (what compare does without DTW) and after alignment.
  double mean_angular_before = 0.0;
  double mean_angular_after = 0.0;
};

// The report of a run (the two means computed here, linear in the frames).
AlignReport align_report(const Motion& input, const Motion& target, const AlignRequest& request,
                         const AlignResult& result, std::string source_input,
                         std::string source_target, std::string output, std::string path);
// `motionsim align --json`'s document, indented by `indent` spaces.
std::string align_report_json(const AlignReport& report, int indent = 2);
// `motionsim align`'s text.
std::string align_report_text(const AlignReport& report);

}  // namespace motionsim
