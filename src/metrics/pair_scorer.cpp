#include "motionsim/metrics/pair_scorer.h"

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "motionsim/core/error.h"
#include "motionsim/correlation/correlation.h"
#include "motionsim/distance/distance.h"
#include "motionsim/rotation/parameterisation.h"
#include "motionsim/skeleton/forward_kinematics.h"

namespace motionsim {
namespace {

void check_joint_indices(const std::vector<int>& joints, int root, const Motion& motion,
                         const char* which) {
  const auto in_range = [&](int j) { return j >= 0 && j < motion.joint_count(); };
  if (!in_range(root))
    throw_incompatible(std::string("clip ") + which + ": root joint index out of range");
  for (int j : joints) {
    if (!in_range(j)) {
      throw_incompatible(std::string("clip ") + which + ": joint index " + std::to_string(j) +
                         " out of range (" + std::to_string(motion.joint_count()) + " joints)");
    }
  }
}

void check_lengths(int frames_a, int frames_b) {
  if (frames_a != frames_b) {
    throw_incompatible("the clips have different lengths (" + std::to_string(frames_a) + " and " +
                       std::to_string(frames_b) + " frames); warp one onto the other first");
  }
  if (frames_a < 1) throw_incompatible("the clips have no frames");
}

void check_shared(const ScoringClip* shared, const PoseTrack& track, const char* which) {
  if (shared && !shared->describes(track)) {
    throw_invalid_argument(std::string("the ScoringClip of clip ") + which +
                           " is not of that clip and its joints");
  }
}

// One clip's series of one parameterisation as this pair uses them: the
// ScoringClip's own (when it has them and every joint keeps its hemisphere),
// or computed here, whole or only for the joints whose hemisphere differs.
struct SideSeries {
  const Eigen::MatrixXd* series = nullptr;
  Eigen::MatrixXd owned;
  // Per column, the ScoringClip's ranks when they fit this pair's series.
  std::vector<const RankedSeries*> shared_ranked;
  bool shared_orders = false;
  // Per column without shared ranks, its own rank_series, computed on first
  // use and kept for the other metrics of the parameterisation (Pearson
  // reads the range, Spearman and Kendall the same order); own_state[c]: 0
  // not computed, 1 range only, 2 with the order.
  std::vector<RankedSeries> own_ranked;
  std::vector<unsigned char> own_state;
};

// The rank_series of column c for the pair: the shared one, or its own.
const RankedSeries& ranked_column(SideSeries& side, Eigen::Index c, bool with_order) {
  const auto k = static_cast<std::size_t>(c);
  const RankedSeries* shared = side.shared_ranked.empty() ? nullptr : side.shared_ranked[k];
  if (shared && (!with_order || side.shared_orders)) return *shared;
  if (side.own_state.empty()) {
    side.own_ranked.resize(static_cast<std::size_t>(side.series->cols()));
    side.own_state.assign(side.own_ranked.size(), 0);
  }
  const unsigned char wanted = with_order ? 2 : 1;
  if (side.own_state[k] < wanted) {
    side.own_ranked[k] = rank_series(
        {side.series->col(c).data(), static_cast<std::size_t>(side.series->rows())}, with_order);
    side.own_state[k] = wanted;
  }
  return side.own_ranked[k];
}

}  // namespace

struct PairScorer::Cache {
  Cache(PoseTrack clip_a, PoseTrack clip_b, const ScoringClip* a_shared,
        const ScoringClip* b_shared)
      : a(std::move(clip_a)), b(std::move(clip_b)), shared_a(a_shared), shared_b(b_shared) {}

  PoseTrack a;
  PoseTrack b;
  const ScoringClip* shared_a;
  const ScoringClip* shared_b;
  // Each intermediate is computed on first use and kept for every metric
  // that needs it (the three methods share one parameterisation's series,
  // and its columns' ranges and orders).
  std::array<std::optional<std::array<SideSeries, 2>>, 5> series;
  std::vector<Eigen::Quaterniond> rotations_a, rotations_b;
  std::vector<Eigen::Vector3d> relative_a, relative_b;
  std::vector<Eigen::Vector3d> global_a, global_b;
  bool have_rotations = false, have_relative = false, have_global = false;
  // The pair's hemisphere axes (quaternion and log map share them) and, per
  // side with a ScoringClip, whether each joint keeps its own hemisphere.
  std::vector<Eigen::Vector4d> pair_axes;
  std::array<std::vector<char>, 2> keeps_own_hemisphere;
  CorrelationWorkspace workspace;

  void ensure_pair_axes() {
    if (!pair_axes.empty()) return;
    pair_axes = pair_hemisphere_axes(a, b);
    const ScoringClip* shared[2] = {shared_a, shared_b};
    const PoseTrack* clips[2] = {&a, &b};
    for (int side = 0; side < 2; ++side) {
      if (!shared[side] || shared[side]->own_hemisphere_axes().empty()) continue;
      std::vector<char>& keeps = keeps_own_hemisphere[static_cast<std::size_t>(side)];
      for (std::size_t i = 0; i < pair_axes.size(); ++i) {
        keeps.push_back(same_hemisphere(*clips[side], static_cast<int>(i),
                                        shared[side]->own_hemisphere_axes()[i], pair_axes[i]));
      }
    }
  }

  bool uses_shared() const { return shared_a || shared_b; }

  std::size_t samples() const {
    return static_cast<std::size_t>(a.frame_count()) * static_cast<std::size_t>(a.joint_count());
  }

  // Side `clip` of the pair for parameterisation p, from its ScoringClip
  // where that gives this pair's values, or computed with the pair's axes
  // (empty for a parameterisation without hemispheres; `keeps[i]`: joint i's
  // frames stay in the ScoringClip's own hemisphere).
  static void fill_side(SideSeries& side, const PoseTrack& clip, const ScoringClip* shared,
                        Parameterisation p, std::span<const Eigen::Vector4d> pair_axes,
                        std::span<const char> keeps) {
    const int dims = parameterisation_dims(p);
    const auto joints = static_cast<std::size_t>(clip.joint_count());
    const Eigen::MatrixXd* own = shared ? shared->series(p) : nullptr;
    if (!own) {
      side.owned.resize(clip.frame_count(), static_cast<Eigen::Index>(joints) * dims);
      for (std::size_t i = 0; i < joints; ++i) {
        const Eigen::Vector4d axis = pair_axes.empty() ? Eigen::Vector4d::Zero() : pair_axes[i];
        write_joint_series(clip, static_cast<int>(i), p, axis, side.owned,
                           static_cast<Eigen::Index>(i) * dims);
      }
      side.series = &side.owned;
      return;
    }
    const std::vector<RankedSeries>& ranked = *shared->ranked(p);
    side.shared_ranked.assign(ranked.size(), nullptr);
    side.shared_orders = shared->has_orders(p);
    side.series = own;
    for (std::size_t i = 0; i < joints; ++i) {
      if (!pair_axes.empty() && !keeps[i]) {
        // This joint's frames split differently between the hemispheres:
        // its columns are written again for the pair, and ranked again.
        if (side.series != &side.owned) {
          side.owned = *own;
          side.series = &side.owned;
        }
        write_joint_series(clip, static_cast<int>(i), p, pair_axes[i], side.owned,
                           static_cast<Eigen::Index>(i) * dims);
        continue;
      }
      for (int k = 0; k < dims; ++k) {
        const std::size_t c = i * static_cast<std::size_t>(dims) + static_cast<std::size_t>(k);
        side.shared_ranked[c] = &ranked[c];
      }
    }
  }

  std::array<SideSeries, 2>& series_of(Parameterisation p) {
    std::optional<std::array<SideSeries, 2>>& slot = series[static_cast<std::size_t>(p)];
    if (slot) return *slot;
    slot.emplace();
    if (!uses_shared()) {
      // Both clips computed here: extract_pair_series.
      extract_pair_series(a, b, p, (*slot)[0].owned, (*slot)[1].owned);
      (*slot)[0].series = &(*slot)[0].owned;
      (*slot)[1].series = &(*slot)[1].owned;
      return *slot;
    }
    std::span<const Eigen::Vector4d> axes;
    if (needs_hemisphere(p)) {
      ensure_pair_axes();
      axes = pair_axes;
    }
    fill_side((*slot)[0], a, shared_a, p, axes, keeps_own_hemisphere[0]);
    fill_side((*slot)[1], b, shared_b, p, axes, keeps_own_hemisphere[1]);
    return *slot;
  }

  void ensure_rotations() {
    if (have_rotations) return;
    have_rotations = true;
    if (!shared_a || shared_a->rotations().empty()) rotations_a = gather_unit_rotations(a);
    if (!shared_b || shared_b->rotations().empty()) rotations_b = gather_unit_rotations(b);
  }
  const std::vector<Eigen::Quaterniond>& rotations(int side) const {
    const ScoringClip* shared = side == 0 ? shared_a : shared_b;
    const std::vector<Eigen::Quaterniond>& own = side == 0 ? rotations_a : rotations_b;
    return own.empty() && shared ? shared->rotations() : own;
  }

  void ensure_relative_positions() {
    if (have_relative) return;
    have_relative = true;
    if (!shared_a || shared_a->relative_positions().empty()) {
      relative_a.resize(samples());
      compute_root_relative_positions(*a.motion(), a.root(), a.motion_joints(), relative_a);
    }
    if (!shared_b || shared_b->relative_positions().empty()) {
      relative_b.resize(samples());
      compute_root_relative_positions(*b.motion(), b.root(), b.motion_joints(), relative_b);
    }
  }
  const std::vector<Eigen::Vector3d>& relative_positions(int side) const {
    const ScoringClip* shared = side == 0 ? shared_a : shared_b;
    const std::vector<Eigen::Vector3d>& own = side == 0 ? relative_a : relative_b;
    return own.empty() && shared ? shared->relative_positions() : own;
  }

  void ensure_global_positions() {
    if (have_global) return;
    have_global = true;
    if (!shared_a || shared_a->global_positions().empty()) {
      global_a.resize(samples());
      compute_global_joint_positions(*a.motion(), a.motion_joints(), global_a);
    }
    if (!shared_b || shared_b->global_positions().empty()) {
      global_b.resize(samples());
      compute_global_joint_positions(*b.motion(), b.motion_joints(), global_b);
    }
  }
  const std::vector<Eigen::Vector3d>& global_positions(int side) const {
    const ScoringClip* shared = side == 0 ? shared_a : shared_b;
    const std::vector<Eigen::Vector3d>& own = side == 0 ? global_a : global_b;
    return own.empty() && shared ? shared->global_positions() : own;
  }

  // series_score of column c, from both sides' ranges (and orders): the
  // ScoringClip's or the pair's own, each computed once for all three methods.
  double column_score(CorrelationMethod method, std::array<SideSeries, 2>& pair, Eigen::Index c,
                      std::size_t rows) {
    const bool with_order = method != CorrelationMethod::kPearson;
    return series_score(
        method, {pair[0].series->col(c).data(), rows}, {pair[1].series->col(c).data(), rows},
        ranked_column(pair[0], c, with_order), ranked_column(pair[1], c, with_order), workspace);
  }

  MetricScore correlation_score(CorrelationMethod method, Parameterisation p) {
    std::array<SideSeries, 2>& pair = series_of(p);
    const int dims = parameterisation_dims(p);
    const Eigen::Index columns = pair[0].series->cols();
    const auto rows = static_cast<std::size_t>(pair[0].series->rows());
    MetricScore out;
    out.per_joint.assign(static_cast<std::size_t>(a.joint_count()), 0.0);
    double total = 0.0;
    for (Eigen::Index c = 0; c < columns; ++c) {
      const double s = column_score(method, pair, c, rows);
      total += s;
      out.per_joint[static_cast<std::size_t>(c / dims)] += s / dims;
    }
    out.score = total / static_cast<double>(columns);
    return out;
  }

  MetricScore distance_score(DistanceKind kind) {
    const int m = a.joint_count();
    // The positions come from each side's Motion (forward kinematics).
    check_positions(a, kind);
    check_positions(b, kind);
    MetricScore out;
    out.per_joint.assign(static_cast<std::size_t>(m), 0.0);
    int terms = a.frame_count();  // distance terms per joint
    double total = 0.0;
    switch (kind) {
      case DistanceKind::kAngular:
        ensure_rotations();
        total = angular_distance_total(rotations(0), rotations(1), m, out.per_joint);
        break;
      case DistanceKind::kPosition:
        ensure_relative_positions();
        total =
            position_distance_total(relative_positions(0), relative_positions(1), m, out.per_joint);
        break;
      case DistanceKind::kVelocity:
        if (a.frame_count() < 2)
          throw_incompatible("the velocity distance needs clips of at least 2 frames");
        ensure_relative_positions();
        total =
            velocity_distance_total(relative_positions(0), relative_positions(1), m, out.per_joint);
        terms = a.frame_count() - 1;
        break;
      case DistanceKind::kPointCloud:
        ensure_global_positions();
        total =
            point_cloud_distance_total(global_positions(0), global_positions(1), m, out.per_joint);
        break;
    }
    out.score = total / (static_cast<double>(m) * terms);
    for (double& value : out.per_joint) value /= terms;
    return out;
  }
};

PairScorer::PairScorer(const Motion& a, const Motion& b, JointPairing joints)
    : PairScorer(a, b, std::move(joints), nullptr, nullptr) {}

PairScorer::PairScorer(const Motion& a, const Motion& b, JointPairing joints,
                       const ScoringClip* shared_a, const ScoringClip* shared_b) {
  check_lengths(a.frame_count(), b.frame_count());
  if (joints.a.empty() || joints.a.size() != joints.b.size()) {
    throw_incompatible("no joints to compare (the joint pairing is empty or unmatched)");
  }
  check_joint_indices(joints.a, joints.root_a, a, "A");
  check_joint_indices(joints.b, joints.root_b, b, "B");
  start(PoseTrack(a, std::move(joints.a), joints.root_a),
        PoseTrack(b, std::move(joints.b), joints.root_b), shared_a, shared_b);
}

PairScorer::PairScorer(PoseTrack a, PoseTrack b, const ScoringClip* shared_a,
                       const ScoringClip* shared_b) {
  check_lengths(a.frame_count(), b.frame_count());
  if (a.joint_count() < 1 || a.joint_count() != b.joint_count()) {
    throw_incompatible("no joints to compare (the tracks have no joints or different joints)");
  }
  start(std::move(a), std::move(b), shared_a, shared_b);
}

void PairScorer::start(PoseTrack a, PoseTrack b, const ScoringClip* shared_a,
                       const ScoringClip* shared_b) {
  check_shared(shared_a, a, "A");
  check_shared(shared_b, b, "B");
  cache_ = std::make_unique<Cache>(std::move(a), std::move(b), shared_a, shared_b);
}

PairScorer::~PairScorer() = default;
PairScorer::PairScorer(PairScorer&&) noexcept = default;

int PairScorer::frame_count() const { return cache_->a.frame_count(); }

MetricScore PairScorer::score(const Metric& metric) {
  if (metric.is_distance()) return cache_->distance_score(metric.distance_kind());
  return cache_->correlation_score(metric.method(), metric.parameterisation());
}

}  // namespace motionsim
