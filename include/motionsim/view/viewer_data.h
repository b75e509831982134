#pragma once
// What the browser viewer of a pair of clips shows, computed here so the
// page only draws: global joint positions per frame, which frame of A is
// shown with each frame of B under each alignment, the per-frame angular
// distance of every measured joint, the DTW cost matrix (downsampled to an
// image) with its path, and the scores of the metrics.
//
// Clip A is the input, warped onto clip B (as in `compare` and `align`):
// the page's timeline is B's, and frame j of B is shown with frame
// input_frame_of_target[j] of A.

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/metrics/metric.h"
#include "motionsim/skeleton/joint_map.h"
#include "motionsim/warp/dynamic_time_warp.h"
#include "motionsim/warp/uniform_time_warp.h"

namespace motionsim {

// How frame j of B picks its frame of A.
enum class ViewWarp : unsigned char {
  kDtw,   // the DTW path: the first input frame matched to j (apply_time_warp)
  kUtw,   // uniform time warping: A's frame nearest to time j (uniform_frame_map)
  kNone,  // lock-step: frame j, held at A's last frame when A is shorter
};
inline constexpr int kViewWarpCount = 3;
std::string_view view_warp_name(ViewWarp warp);  // "dtw", "utw", "none"
std::optional<ViewWarp> parse_view_warp(std::string_view name);

// UTW as frame indices: for each of `target_frames` frames j, the input frame
// nearest to the time resample_uniform samples, j * (m - 1) / (n - 1) for m
// input frames and n target frames, rounded half up (frame 0 for n = 1).
// Both counts must be >= 1.
std::vector<int> uniform_frame_map(int input_frames, int target_frames);

// Lock-step: min(j, m - 1) for each target frame j.
std::vector<int> lockstep_frame_map(int input_frames, int target_frames);

// The DTW cost matrix C[i][j] (input frame i, target frame j, as
// dynamic_time_warp computes it) reduced to at most max_rows x max_cols
// cells: image cell (r, c) is the mean of the matrix cells of input frames
// [floor(r m / rows), floor((r + 1) m / rows)) and target frames likewise,
// rows = min(m, max_rows), cols = min(n, max_cols).
struct CostImage {
  int rows = 0;
  int cols = 0;
  int input_frames = 0;
  int target_frames = 0;
  std::vector<float> values;  // row-major, rows * cols
  double min = 0.0;           // of `values`
  double max = 0.0;
};
// Throws Error(kInvalidArgument) for max_rows or max_cols < 1 and what DtwCost throws.
CostImage downsampled_cost_matrix(const Motion& input, const Motion& target,
                                  const JointPairing& joints, DtwCost cost, int max_rows,
                                  int max_cols);

// The frame rate as people read it: rounded to two decimals, trailing zeros
// (and a trailing point) dropped. A BVH frame time of 0.0333333 s is
// 30.00003 fps, shown "30"; 29.97 stays "29.97", 23.976 is "23.98". The
// exact rate stays in ViewerClip::fps (and the page's data).
std::string frame_rate_label(double fps);

// The roots the page does not draw: a root joint (parent -1) whose local
// translation and rotation are the same in every frame while a child's
// change, such as the Bandai Namco rig's joint_Root (all channels zero, at
// the origin) above its Hips, which carries the motion. Drawn, such a root's
// bone is a long line from the floor origin to the hips, and its point
// stretches the stage's bounds to the origin. Decided from the data, not
// from names; a joint in `measured` is always drawn. Ascending.
std::vector<int> static_roots(const Motion& motion, std::span<const int> measured);

// One clip as the page draws it.
struct ViewerClip {
  std::string name;  // display name (the file name)
  double fps = 0.0;
  std::string fps_label;  // frame_rate_label(fps)
  int frame_count = 0;
  std::vector<std::string> joint_names;  // every joint of the rig
  std::vector<int> parents;              // -1 for the root
  // Global positions (compute_global_positions), frame-major:
  // frame_count * joint count * 3 floats, in the file's unit.
  std::vector<float> positions;
  // The measured joints (JointPairing order) as indices into joint_names.
  std::vector<int> measured;
  int root = 0;
  // Joints not drawn, with their bones (static_roots).
  std::vector<int> static_roots;
  // Bounds of the drawn joints' positions over every frame, what the page's
  // camera frames on load and on reset.
  std::array<float, 3> bounds_min{};
  std::array<float, 3> bounds_max{};
};

// One clip as the page draws it: `measured` and `root` index its skeleton
// (a JointPairing's side). Also what `motionsim serve` sends for a clip.
ViewerClip make_viewer_clip(const Motion& motion, std::string name,
                            const std::vector<int>& measured, int root);

struct ViewerAlignment {
  ViewWarp warp = ViewWarp::kDtw;
  // One entry per frame of B: the frame of A shown with it.
  std::vector<int> input_frame_of_target;
  // Eq. 1 between A's frame input_frame_of_target[j] and B's frame j for
  // each measured joint: target_frames * joints floats, frame-major, in [0, 1].
  std::vector<float> joint_distance;
  // The metrics' scores (ViewerData::metrics order) on the pair brought to
  // B's length this way: DTW by apply_time_warp, UTW by resample_uniform
  // (which interpolates, where the page shows the nearest frame), lock-step
  // only for clips of equal length. Empty when undefined, with `note` saying why.
  std::vector<double> scores;
  std::string note;
};

struct ViewerData {
  ViewerClip a, b;
  std::vector<std::string> joint_labels;    // one per measured joint (JointPairing names)
  std::vector<ViewerAlignment> alignments;  // dtw, utw, none (ViewWarp order)
  ViewWarp initial = ViewWarp::kDtw;        // shown first
  UtwMode utw = UtwMode::kSlerp;
  std::vector<Metric> metrics;                // all 19 unless asked otherwise
  CostImage cost;                             // angular cost, downsampled
  std::vector<std::pair<int, int>> dtw_path;  // (input frame, target frame), full resolution
  double dtw_total_cost = 0.0;
  const ViewerAlignment& alignment(ViewWarp warp) const {
    return alignments[static_cast<int>(warp)];
  }
};

struct ViewerOptions {
  ViewWarp initial = ViewWarp::kDtw;
  UtwMode utw = UtwMode::kSlerp;
  DtwOptions dtw;               // the path's cost kind and band
  std::vector<Metric> metrics;  // empty: all 19
  int max_image_size = 400;     // cost image cells per side at most
};

// `joints.a` indexes a's skeleton, `joints.b` b's. `name_a` and `name_b`
// are the display names. Throws what DTW and scoring throw (e.g. a clip too
// long for DTW without a band); Error(kIncompatible) for UtwMode::kEuler on
// a clip without Euler channels.
ViewerData build_viewer_data(const Motion& a, const Motion& b, const JointPairing& joints,
                             const ViewerOptions& options, std::string name_a, std::string name_b);

}  // namespace motionsim
