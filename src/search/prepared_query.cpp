// The query laid out once for every candidate, the whole-clip boxes, the
// first bound of both modes, and the aligned distance both modes score.

#include <algorithm>
#include <cmath>

#include "motionsim/distance/distance.h"
#include "search/search_bounds.h"
#include "search/search_engine.h"

namespace motionsim::detail {

PreparedQuery::PreparedQuery(const ClipView& query, DtwCost c)
    : cost(c),
      frames(query.frame_count),
      joints(query.joint_count),
      width(cost_width(c)),
      columns(c == DtwCost::kAngular ? query.rotations : query.positions, query.frame_count,
              query.joint_count, c),
      prepared(prepared_values(query, c)) {
  for (int s = 0; s < segment_count(frames); ++s) {
    const int first = s * kSegmentFrames;
    const int last = std::min(frames, first + kSegmentFrames) - 1;
    append_box(prepared.data(), first, last, joints, width, segment_boxes);
    segment_sizes.push_back(last - first + 1);
  }
  if (c == DtwCost::kAngular) {
    const std::size_t segments = segment_sizes.size();
    segment_stride = (segments + 7) / 8 * 8;
    segment_boxes_t.assign(segment_stride * joints * 8, 0.0);
    for (std::size_t s = 0; s < segments; ++s) {
      for (std::size_t v = 0; v < static_cast<std::size_t>(joints) * 8; ++v)
        segment_boxes_t[v * segment_stride + s] = segment_boxes[s * joints * 8 + v];
    }
  }
  if (c == DtwCost::kAngular) {
    normalized = normalized_rotations(query);
    const std::size_t per_joint = 2 * static_cast<std::size_t>(width);
    const std::size_t segments = segment_sizes.size();
    order_centres.resize(segments * joints * kCentreWidth);
    for (std::size_t s = 0; s < segments; ++s) {
      for (int q = 0; q < joints; ++q) {
        const double* qa = segment_boxes.data() + per_joint * (s * joints + q);
        double* out = order_centres.data() + (s * joints + q) * kCentreWidth;
        double na = 0.0;
        for (int v = 0; v < 4; ++v) {
          const double x = qa[v] + qa[4 + v];
          out[v] = x;
          na += x * x;
        }
        out[4] = na;
      }
    }
  } else {
    positions = position_vectors(query);
  }
  stride = (static_cast<std::size_t>(frames) + 7) / 8 * 8;
  component_major.assign(stride * joints * width, 0.0);
  for (int j = 0; j < frames; ++j) {
    for (int v = 0; v < joints * width; ++v) {
      component_major[static_cast<std::size_t>(v) * stride + j] =
          prepared[static_cast<std::size_t>(j) * joints * width + v];
    }
  }
  stride_f = (static_cast<std::size_t>(frames) + kJointBlock - 1) / kJointBlock * kJointBlock;
  component_major_f.assign(stride_f * joints * width, 0.0f);
  for (int v = 0; v < joints * width; ++v) {
    for (int j = 0; j < frames; ++j) {
      const double x = component_major[static_cast<std::size_t>(v) * stride + j];
      component_major_f[static_cast<std::size_t>(v) * stride_f + j] = static_cast<float>(x);
      magnitude = std::max(magnitude, std::fabs(x));
    }
  }
}

std::vector<double> clip_box(const ClipView& clip, const ClipSummaries& summaries, DtwCost cost) {
  const int width = cost_width(cost);
  const std::size_t size = static_cast<std::size_t>(clip.joint_count) * 2 * width;
  const std::span<const double> stored =
      stored_summary(cost == DtwCost::kAngular ? summaries.rot_box : summaries.pos_box, size);
  if (!stored.empty()) return {stored.begin(), stored.end()};
  std::vector<double> out;
  const std::vector<double> prepared = prepared_values(clip, cost);
  append_box(prepared.data(), 0, clip.frame_count - 1, clip.joint_count, width, out);
  return out;
}

std::span<const double> clip_box(const ClipView& clip, const ClipSummaries& summaries, DtwCost cost,
                                 std::vector<double>& scratch) {
  const std::size_t size = static_cast<std::size_t>(clip.joint_count) * 2 * cost_width(cost);
  const std::span<const double> stored =
      stored_summary(cost == DtwCost::kAngular ? summaries.rot_box : summaries.pos_box, size);
  if (!stored.empty()) return stored;
  scratch = clip_box(clip, summaries, cost);
  return scratch;
}

double clip_box_bound_total(const PreparedQuery& query, std::span<const double> box) {
  const std::size_t per_joint = 2 * static_cast<std::size_t>(query.width);
  const std::size_t per_segment = per_joint * query.joints;
  thread_local std::vector<double> scratch;
  if (query.cost == DtwCost::kAngular) {
    // Every segment's and joint's |dot| bound, then their angles in one pass.
    const std::size_t segments = query.segment_sizes.size();
    const std::size_t joints = static_cast<std::size_t>(query.joints);
    // Joint-major (the box is the same for every segment, so each joint's
    // dots are one pass across the segments); summed in the same order.
    const std::size_t stride = query.segment_stride;
    scratch.resize(stride * joints);
    for (std::size_t q = 0; q < joints; ++q) {
      box_dots_across(query.segment_boxes_t.data() + q * 8 * stride, stride,
                      static_cast<int>(segments), box.data() + per_joint * q,
                      scratch.data() + q * stride);
    }
    angle_bounds(scratch.data(), static_cast<int>(stride * joints), scratch.data());
    double total = 0.0;
    for (std::size_t s = 0; s < segments; ++s) {
      double segment = 0.0;
      for (std::size_t q = 0; q < joints; ++q) segment += scratch[q * stride + s];
      total += segment * query.segment_sizes[s];
    }
    return total;
  }
  // Every segment's and joint's squared gap, then their roots in one pass
  // (box_pairs_bound per segment: the same sums in the same order).
  const std::size_t segments = query.segment_sizes.size();
  const std::size_t joints = static_cast<std::size_t>(query.joints);
  scratch.resize(segments * joints);
  for (std::size_t s = 0; s < segments; ++s) {
    for (std::size_t q = 0; q < joints; ++q) {
      scratch[s * joints + q] = box_gap_sq(
          query.segment_boxes.data() + per_segment * s + per_joint * q, box.data() + per_joint * q);
    }
  }
  square_roots(scratch.data(), static_cast<int>(segments * joints), scratch.data());
  double total = 0.0;
  for (std::size_t s = 0; s < segments; ++s) {
    double segment = 0.0;
    for (std::size_t q = 0; q < joints; ++q) segment += scratch[s * joints + q];
    total += segment * query.segment_sizes[s];
  }
  return total;
}

std::vector<Eigen::Quaterniond> normalized_rotations(const ClipView& clip) {
  // As PairScorer: Motion::rotation(f, j).normalized().
  std::vector<Eigen::Quaterniond> out(static_cast<std::size_t>(clip.frame_count) *
                                      clip.joint_count);
  for (std::size_t k = 0; k < out.size(); ++k) {
    const double* t = &clip.rotations[k * 4];
    out[k] = Eigen::Quaterniond(t[0], t[1], t[2], t[3]).normalized();
  }
  return out;
}

std::vector<Eigen::Vector3d> position_vectors(const ClipView& clip) {
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(clip.frame_count) * clip.joint_count);
  for (std::size_t k = 0; k < out.size(); ++k) {
    const double* t = &clip.positions[k * 3];
    out[k] = Eigen::Vector3d(t[0], t[1], t[2]);
  }
  return out;
}

namespace {

// The library clip's values at the frame aligned to each query frame, per
// joint (`width` stored values each), made into `out` by `make`.
template <class T, class Make>
void gather_aligned(std::span<const double> values, int width, int joints,
                    std::span<const int> input_frame_of_target, std::vector<T>& out, Make make) {
  const std::size_t n = input_frame_of_target.size();
  out.resize(n * joints);
  for (std::size_t j = 0; j < n; ++j) {
    const auto i = static_cast<std::size_t>(input_frame_of_target[j]);
    for (int q = 0; q < joints; ++q) out[j * joints + q] = make(&values[(i * joints + q) * width]);
  }
}

}  // namespace

double aligned_angular_distance(const ClipView& library_clip,
                                std::span<const Eigen::Quaterniond> query_normalized,
                                std::span<const int> input_frame_of_target,
                                std::vector<Eigen::Quaterniond>& scratch) {
  const int joints = library_clip.joint_count;
  gather_aligned(
      library_clip.rotations, 4, joints, input_frame_of_target, scratch,
      [](const double* r) { return Eigen::Quaterniond(r[0], r[1], r[2], r[3]).normalized(); });
  return angular_distance_total(scratch, query_normalized, joints) /
         (static_cast<double>(joints) * static_cast<double>(input_frame_of_target.size()));
}

double aligned_position_distance(const ClipView& library_clip,
                                 std::span<const Eigen::Vector3d> query_positions,
                                 std::span<const int> input_frame_of_target,
                                 std::vector<Eigen::Vector3d>& scratch) {
  const int joints = library_clip.joint_count;
  gather_aligned(library_clip.positions, 3, joints, input_frame_of_target, scratch,
                 [](const double* p) { return Eigen::Vector3d(p[0], p[1], p[2]); });
  return position_distance_total(scratch, query_positions, joints) /
         (static_cast<double>(joints) * static_cast<double>(input_frame_of_target.size()));
}

double aligned_distance(const ClipView& library_clip, const ClipView& query,
                        std::span<const int> input_frame_of_target, DtwCost cost) {
  if (cost == DtwCost::kAngular) {
    std::vector<Eigen::Quaterniond> scratch;
    return aligned_angular_distance(library_clip, normalized_rotations(query),
                                    input_frame_of_target, scratch);
  }
  std::vector<Eigen::Vector3d> scratch;
  return aligned_position_distance(library_clip, position_vectors(query), input_frame_of_target,
                                   scratch);
}

}  // namespace motionsim::detail
