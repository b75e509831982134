#include "motionsim/view/viewer_data.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "motionsim/core/error.h"
#include "motionsim/distance/distance.h"
#include "motionsim/metrics/pair_scorer.h"
#include "motionsim/skeleton/forward_kinematics.h"
#include "warp/dtw_cost.h"

namespace motionsim {

namespace {

constexpr std::string_view kWarpNames[kViewWarpCount] = {"dtw", "utw", "none"};

// A joint's local transform counts as unchanged when it stays within
// rounding of the file's numbers of frame 0's: translation within 1e-9 of
// the offset's length (plus 1e-9 of the file's unit), rotation within 1e-9
// rad. Bandai's joint_Root is exactly zero in every frame.
constexpr double kStill = 1e-9;

bool moves(const Motion& motion, int joint) {
  const Eigen::Vector3d& t0 = motion.translation(0, joint);
  const Eigen::Quaterniond q0 = motion.rotation(0, joint).normalized();
  const double reach = kStill * (1.0 + t0.norm());
  for (int f = 1; f < motion.frame_count(); ++f) {
    // Written so that NaN counts as moving (the joint stays drawn).
    if (!((motion.translation(f, joint) - t0).norm() <= reach)) return true;
    if (!(q0.angularDistance(motion.rotation(f, joint).normalized()) <= kStill)) return true;
  }
  return false;
}

}  // namespace

ViewerClip make_viewer_clip(const Motion& motion, std::string name,
                            const std::vector<int>& measured, int root) {
  ViewerClip clip;
  clip.name = std::move(name);
  clip.fps = motion.fps();
  clip.fps_label = frame_rate_label(motion.fps());
  clip.frame_count = motion.frame_count();
  const Skeleton& skeleton = motion.skeleton();
  const int joints = skeleton.joint_count();
  clip.joint_names.assign(skeleton.names().begin(), skeleton.names().end());
  clip.parents.assign(skeleton.parents().begin(), skeleton.parents().end());
  clip.measured = measured;
  clip.root = root;
  clip.static_roots = static_roots(motion, measured);
  clip.positions.resize(static_cast<std::size_t>(motion.frame_count()) *
                        static_cast<std::size_t>(joints) * 3);
  std::vector<Eigen::Vector3d> frame(static_cast<std::size_t>(joints));
  float* out = clip.positions.data();
  for (int f = 0; f < motion.frame_count(); ++f) {
    compute_global_positions(motion, f, frame);
    for (const Eigen::Vector3d& p : frame) {
      for (int c = 0; c < 3; ++c) *out++ = static_cast<float>(p[c]);
    }
  }
  std::vector<char> drawn(static_cast<std::size_t>(joints), 1);
  for (int j : clip.static_roots) drawn[j] = 0;
  clip.bounds_min.fill(std::numeric_limits<float>::infinity());
  clip.bounds_max.fill(-std::numeric_limits<float>::infinity());
  const float* p = clip.positions.data();
  for (int f = 0; f < motion.frame_count(); ++f) {
    for (int j = 0; j < joints; ++j, p += 3) {
      if (!drawn[j]) continue;
      for (int c = 0; c < 3; ++c) {
        clip.bounds_min[c] = std::min(clip.bounds_min[c], p[c]);
        clip.bounds_max[c] = std::max(clip.bounds_max[c], p[c]);
      }
    }
  }
  return clip;
}

namespace {

// Eq. 1 per measured joint between a's frame map[j] and b's frame j.
std::vector<float> joint_distances(const Motion& a, const Motion& b, const JointPairing& joints,
                                   const std::vector<int>& map) {
  const std::size_t k = static_cast<std::size_t>(joints.size());
  std::vector<float> out(map.size() * k);
  for (std::size_t j = 0; j < map.size(); ++j) {
    for (std::size_t q = 0; q < k; ++q) {
      const Eigen::Quaterniond qa = a.rotation(map[j], joints.a[q]).normalized();
      const Eigen::Quaterniond qb = b.rotation(static_cast<int>(j), joints.b[q]).normalized();
      out[j * k + q] = static_cast<float>(angular_distance(qa, qb));
    }
  }
  return out;
}

std::vector<double> score_all(const Motion& a, const Motion& b, const JointPairing& joints,
                              const std::vector<Metric>& metrics) {
  PairScorer scorer(a, b, joints);
  std::vector<double> scores;
  scores.reserve(metrics.size());
  for (const Metric& metric : metrics) scores.push_back(scorer.score(metric).score);
  return scores;
}

}  // namespace

std::string frame_rate_label(double fps) {
  char text[64];
  std::snprintf(text, sizeof text, "%.2f", fps);
  std::string label = text;
  if (label.find('.') != std::string::npos) {
    while (label.back() == '0') label.pop_back();
    if (label.back() == '.') label.pop_back();
  }
  return label;
}

std::vector<int> static_roots(const Motion& motion, std::span<const int> measured) {
  const Skeleton& skeleton = motion.skeleton();
  const std::span<const int> parents = skeleton.parents();
  std::vector<int> out;
  for (int root = 0; root < skeleton.joint_count(); ++root) {
    if (parents[root] != -1) continue;
    if (std::find(measured.begin(), measured.end(), root) != measured.end()) continue;
    if (moves(motion, root)) continue;
    bool child_moves = false;
    for (int child = root + 1; child < skeleton.joint_count() && !child_moves; ++child) {
      child_moves = parents[child] == root && moves(motion, child);
    }
    if (child_moves) out.push_back(root);
  }
  return out;
}

std::string_view view_warp_name(ViewWarp warp) { return kWarpNames[static_cast<int>(warp)]; }

std::optional<ViewWarp> parse_view_warp(std::string_view name) {
  for (int i = 0; i < kViewWarpCount; ++i) {
    if (kWarpNames[i] == name) return static_cast<ViewWarp>(i);
  }
  return std::nullopt;
}

std::vector<int> uniform_frame_map(int input_frames, int target_frames) {
  if (input_frames < 1 || target_frames < 1)
    throw_invalid_argument("a frame map needs at least one frame in each clip");
  std::vector<int> map(static_cast<std::size_t>(target_frames), 0);
  if (target_frames == 1) return map;
  // Nearest of j (m - 1) / (n - 1), rounded half up, in exact integer
  // arithmetic: floor((2 j (m - 1) + (n - 1)) / (2 (n - 1))).
  const long long num_step = 2LL * (input_frames - 1);
  const long long den = 2LL * (target_frames - 1);
  for (int j = 0; j < target_frames; ++j) {
    map[j] = static_cast<int>((num_step * j + (target_frames - 1)) / den);
  }
  return map;
}

std::vector<int> lockstep_frame_map(int input_frames, int target_frames) {
  if (input_frames < 1 || target_frames < 1)
    throw_invalid_argument("a frame map needs at least one frame in each clip");
  std::vector<int> map(static_cast<std::size_t>(target_frames));
  for (int j = 0; j < target_frames; ++j) map[j] = std::min(j, input_frames - 1);
  return map;
}

CostImage downsampled_cost_matrix(const Motion& input, const Motion& target,
                                  const JointPairing& joints, DtwCost cost, int max_rows,
                                  int max_cols) {
  if (max_rows < 1 || max_cols < 1)
    throw_invalid_argument("a cost image needs at least one cell per side");
  const detail::DtwCostTable table(input, target, joints, cost);
  CostImage image;
  image.input_frames = table.input_frames();
  image.target_frames = table.target_frames();
  if (image.input_frames < 1 || image.target_frames < 1)
    throw_invalid_argument("a cost image needs frames in both clips");
  image.rows = std::min(image.input_frames, max_rows);
  image.cols = std::min(image.target_frames, max_cols);
  const int m = image.input_frames, n = image.target_frames;
  // Block bounds: block r of `count` blocks over `size` frames starts at floor(r size / count).
  auto block_start = [](int r, int size, int count) {
    return static_cast<int>(static_cast<long long>(r) * size / count);
  };
  std::vector<int> col_of(static_cast<std::size_t>(n));
  std::vector<int> col_width(static_cast<std::size_t>(image.cols), 0);
  for (int c = 0; c < image.cols; ++c) {
    const int lo = block_start(c, n, image.cols), hi = block_start(c + 1, n, image.cols);
    for (int j = lo; j < hi; ++j) col_of[j] = c;
    col_width[c] = hi - lo;
  }
  std::vector<double> sums(static_cast<std::size_t>(image.rows) * image.cols, 0.0);
  std::vector<double> row(static_cast<std::size_t>(n));
  std::vector<int> row_height(static_cast<std::size_t>(image.rows), 0);
  for (int r = 0; r < image.rows; ++r) {
    const int lo = block_start(r, m, image.rows), hi = block_start(r + 1, m, image.rows);
    row_height[r] = hi - lo;
    double* out = sums.data() + static_cast<std::size_t>(r) * image.cols;
    for (int i = lo; i < hi; ++i) {
      table.fill_row(i, 0, n - 1, row.data());
      for (int j = 0; j < n; ++j) out[col_of[j]] += row[j];
    }
  }
  image.values.resize(sums.size());
  image.min = std::numeric_limits<double>::infinity();
  image.max = -std::numeric_limits<double>::infinity();
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      const std::size_t index = static_cast<std::size_t>(r) * image.cols + c;
      const double mean = sums[index] / (static_cast<double>(row_height[r]) * col_width[c]);
      image.values[index] = static_cast<float>(mean);
      image.min = std::min(image.min, mean);
      image.max = std::max(image.max, mean);
    }
  }
  return image;
}

ViewerData build_viewer_data(const Motion& a, const Motion& b, const JointPairing& joints,
                             const ViewerOptions& options, std::string name_a, std::string name_b) {
  ViewerData data;
  data.initial = options.initial;
  data.utw = options.utw;
  data.metrics = options.metrics.empty()
                     ? std::vector<Metric>(Metric::all().begin(), Metric::all().end())
                     : options.metrics;
  data.joint_labels = joints.names;
  data.a = make_viewer_clip(a, std::move(name_a), joints.a, joints.root_a);
  data.b = make_viewer_clip(b, std::move(name_b), joints.b, joints.root_b);

  const DtwResult warp = dynamic_time_warp(a, b, joints, options.dtw);
  data.dtw_path = warp.path;
  data.dtw_total_cost = warp.total_cost;
  data.cost = downsampled_cost_matrix(a, b, joints, options.dtw.cost, options.max_image_size,
                                      options.max_image_size);

  const int m = a.frame_count(), n = b.frame_count();
  data.alignments.resize(kViewWarpCount);
  for (int i = 0; i < kViewWarpCount; ++i) {
    ViewerAlignment& alignment = data.alignments[i];
    alignment.warp = static_cast<ViewWarp>(i);
    switch (alignment.warp) {
      case ViewWarp::kDtw:
        alignment.input_frame_of_target = warp.input_frame_of_target;
        alignment.scores = score_all(apply_time_warp(a, warp, b.fps()), b, joints, data.metrics);
        break;
      case ViewWarp::kUtw:
        alignment.input_frame_of_target = uniform_frame_map(m, n);
        alignment.scores =
            m == n ? score_all(a, b, joints, data.metrics)
                   : score_all(resample_uniform(a, n, options.utw), b, joints, data.metrics);
        if (m != n) {
          alignment.note = "scores on A resampled by UTW (" +
                           std::string(utw_mode_name(options.utw)) +
                           "); the view shows A's nearest frame";
        }
        break;
      case ViewWarp::kNone:
        alignment.input_frame_of_target = lockstep_frame_map(m, n);
        if (m == n) {
          alignment.scores = score_all(a, b, joints, data.metrics);
        } else {
          alignment.note = "no scores in lock-step: the clips differ in length (" +
                           std::to_string(m) + " and " + std::to_string(n) + " frames)";
        }
        break;
    }
    alignment.joint_distance = joint_distances(a, b, joints, alignment.input_frame_of_target);
  }
  return data;
}

}  // namespace motionsim
