#pragma once
// The view job (`motionsim view A B -o PAGE.html`): the request and its
// checks, the run (the viewer's data and its self-contained HTML page), and
// the report's JSON document and text. The page: motionsim/view/.

#include <optional>
#include <string>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/jobs/request.h"
#include "motionsim/skeleton/joint_map.h"
#include "motionsim/view/viewer_data.h"

namespace motionsim {

struct ViewRequest {
  std::string warp = "dtw";      // the alignment shown first: dtw, utw or none
  std::string utw = "slerp";     // the resampling behind the UTW scores: slerp or euler
  std::optional<double> band;    // Sakoe-Chiba band of the DTW path, > 0
  std::string cost = "angular";  // the DTW path's frame cost: angular or position
  JointSelection joints;         // default: the paper's eight

  std::vector<RequestProblem> validate() const;
  // The viewer's options; throws Error(kInvalidArgument) listing every problem.
  ViewerOptions options() const;
};

struct ViewReport {
  std::string a;  // the clips' names (paths)
  std::string b;
  std::string warp;
  std::string utw;
  std::string cost;  // the DTW path's frame cost
  int frames_a = 0;
  int frames_b = 0;
  double fps_b = 0.0;
  ViewerData data;
  std::string html;  // the page
};

// The page of `a` shown aligned onto `b`; `a` and `b` are their paths (the
// page shows their file names).
ViewReport run_view(const Motion& a, const Motion& b, const ViewRequest& request,
                    const std::string& source_a, const std::string& source_b,
                    const JointMapOverrides& joint_map = {});

// `motionsim view --json`'s document (`output`: where the page went).
std::string view_report_json(const ViewReport& report, const std::string& output, int indent = 2);
// `motionsim view`'s text.
std::string view_report_text(const ViewReport& report, const std::string& output);

}  // namespace motionsim
