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

void check_joint_indices(const std::vector<int>& joints, int root, const Motion& motion, const char* which) {
  const auto in_range = [&](int j) { return j >= 0 && j < motion.joint_count(); };
  if (!in_range(root)) throw_incompatible(std::string("clip ") + which + ": root joint index out of range");
  for (int j : joints) {
    if (!in_range(j)) {
      throw_incompatible(std::string("clip ") + which + ": joint index " + std::to_string(j) + " out of range (" +
                         std::to_string(motion.joint_count()) + " joints)");
    }
  }
}

// Unit quaternions of `joints`, frame-major.
std::vector<Eigen::Quaterniond> gather_rotations(const Motion& motion, const std::vector<int>& joints) {
  std::vector<Eigen::Quaterniond> out;
  out.reserve(static_cast<std::size_t>(motion.frame_count()) * joints.size());
  for (int f = 0; f < motion.frame_count(); ++f) {
    for (int j : joints) out.push_back(motion.rotation(f, j).normalized());
  }
  return out;
}

struct SeriesPair {
  Eigen::MatrixXd a, b;
};

}  // namespace

struct PairScorer::Cache {
  Cache(const Motion& clip_a, const Motion& clip_b, JointPairing pairing)
      : a(clip_a), b(clip_b), joints(std::move(pairing)) {}

  const Motion& a;
  const Motion& b;
  JointPairing joints;
  // Each intermediate is computed on first use and kept for every metric
  // that needs it (the three methods share one parameterisation's series).
  std::array<std::optional<SeriesPair>, 5> series;
  // Spearman and Kendall of every column, computed together on the first
  // request for either (they share the range checks and sorts).
  std::array<std::vector<RankScores>, 5> rank_scores;
  std::vector<Eigen::Quaterniond> rotations_a, rotations_b;
  std::vector<Eigen::Vector3d> relative_a, relative_b;
  std::vector<Eigen::Vector3d> global_a, global_b;
  CorrelationWorkspace workspace;

  std::size_t samples() const {
    return static_cast<std::size_t>(a.frame_count()) * static_cast<std::size_t>(joints.size());
  }

  const SeriesPair& series_of(Parameterisation p) {
    std::optional<SeriesPair>& slot = series[static_cast<std::size_t>(p)];
    if (!slot) {
      SeriesPair pair;
      extract_pair_series(a, joints.a, b, joints.b, p, pair.a, pair.b);
      slot = std::move(pair);
    }
    return *slot;
  }

  void ensure_rotations() {
    if (!rotations_a.empty()) return;
    rotations_a = gather_rotations(a, joints.a);
    rotations_b = gather_rotations(b, joints.b);
  }

  void ensure_relative_positions() {
    if (!relative_a.empty()) return;
    relative_a.resize(samples());
    relative_b.resize(samples());
    compute_root_relative_positions(a, joints.root_a, joints.a, relative_a);
    compute_root_relative_positions(b, joints.root_b, joints.b, relative_b);
  }

  void ensure_global_positions() {
    if (!global_a.empty()) return;
    global_a.resize(samples());
    global_b.resize(samples());
    compute_global_joint_positions(a, joints.a, global_a);
    compute_global_joint_positions(b, joints.b, global_b);
  }

  MetricScore correlation_score(CorrelationMethod method, Parameterisation p) {
    const SeriesPair& pair = series_of(p);
    const int dims = parameterisation_dims(p);
    const auto rows = static_cast<std::size_t>(pair.a.rows());
    MetricScore out;
    out.per_joint.assign(static_cast<std::size_t>(joints.size()), 0.0);
    const std::vector<RankScores>* ranked = nullptr;
    if (method != CorrelationMethod::kPearson) {
      std::vector<RankScores>& slot = rank_scores[static_cast<std::size_t>(p)];
      if (slot.empty()) {
        slot.resize(static_cast<std::size_t>(pair.a.cols()));
        for (Eigen::Index c = 0; c < pair.a.cols(); ++c) {
          slot[static_cast<std::size_t>(c)] =
              rank_series_scores({pair.a.col(c).data(), rows}, {pair.b.col(c).data(), rows}, workspace);
        }
      }
      ranked = &slot;
    }
    double total = 0.0;
    for (Eigen::Index c = 0; c < pair.a.cols(); ++c) {
      const RankScores* r = ranked ? &(*ranked)[static_cast<std::size_t>(c)] : nullptr;
      const double s = !r ? series_score(method, {pair.a.col(c).data(), rows}, {pair.b.col(c).data(), rows}, workspace)
                       : method == CorrelationMethod::kSpearman ? r->spearman
                                                                : r->kendall;
      total += s;
      out.per_joint[static_cast<std::size_t>(c / dims)] += s / dims;
    }
    out.score = total / static_cast<double>(pair.a.cols());
    return out;
  }

  MetricScore distance_score(DistanceKind kind) {
    const int m = joints.size();
    MetricScore out;
    out.per_joint.assign(static_cast<std::size_t>(m), 0.0);
    int terms = a.frame_count();  // distance terms per joint
    double total = 0.0;
    switch (kind) {
      case DistanceKind::kAngular:
        ensure_rotations();
        total = angular_distance_total(rotations_a, rotations_b, m, out.per_joint);
        break;
      case DistanceKind::kPosition:
        ensure_relative_positions();
        total = position_distance_total(relative_a, relative_b, m, out.per_joint);
        break;
      case DistanceKind::kVelocity:
        if (a.frame_count() < 2) throw_incompatible("the velocity distance needs clips of at least 2 frames");
        ensure_relative_positions();
        total = velocity_distance_total(relative_a, relative_b, m, out.per_joint);
        terms = a.frame_count() - 1;
        break;
      case DistanceKind::kPointCloud:
        ensure_global_positions();
        total = point_cloud_distance_total(global_a, global_b, m, out.per_joint);
        break;
    }
    out.score = total / (static_cast<double>(m) * terms);
    for (double& value : out.per_joint) value /= terms;
    return out;
  }
};

PairScorer::PairScorer(const Motion& a, const Motion& b, JointPairing joints) {
  if (a.frame_count() != b.frame_count()) {
    throw_incompatible("the clips have different lengths (" + std::to_string(a.frame_count()) + " and " +
                       std::to_string(b.frame_count()) + " frames); warp one onto the other first");
  }
  if (a.frame_count() < 1) throw_incompatible("the clips have no frames");
  if (joints.a.empty() || joints.a.size() != joints.b.size()) {
    throw_incompatible("no joints to compare (the joint pairing is empty or unmatched)");
  }
  check_joint_indices(joints.a, joints.root_a, a, "A");
  check_joint_indices(joints.b, joints.root_b, b, "B");
  cache_ = std::make_unique<Cache>(a, b, std::move(joints));
}

PairScorer::~PairScorer() = default;
PairScorer::PairScorer(PairScorer&&) noexcept = default;

int PairScorer::frame_count() const { return cache_->a.frame_count(); }

MetricScore PairScorer::score(const Metric& metric) {
  if (metric.is_distance()) return cache_->distance_score(metric.distance_kind());
  return cache_->correlation_score(metric.method(), metric.parameterisation());
}

}  // namespace motionsim
