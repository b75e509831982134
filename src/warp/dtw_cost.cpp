#include "warp/dtw_cost.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <string>

#include "motionsim/core/error.h"
#include "motionsim/skeleton/forward_kinematics.h"
#include "warp/fast_acos.h"

namespace motionsim::detail {
namespace {

// These two loops are the whole cost of DTW; they are built for AVX2 as well
// as the baseline and picked at load time. Both versions do the same IEEE
// operations (no FMA contraction in ISO C++ mode), so results are identical.
__attribute__((target_clones("avx512f", "avx2", "default"))) void add_angular_row(
    const double* __restrict a, const double* __restrict b0, const double* __restrict b1,
    const double* __restrict b2, const double* __restrict b3, int count, double* __restrict out) {
  const double a0 = a[0];
  const double a1 = a[1];
  const double a2 = a[2];
  const double a3 = a[3];
  for (int j = 0; j < count; ++j) {
    const double dot = a0 * b0[j] + a1 * b1[j] + a2 * b2[j] + a3 * b3[j];
    // |q_a . q_b| of unit quaternions, clamped against rounding above 1.
    // (A NaN passes through, and the kernel reports it.)
    const double magnitude = std::fabs(dot);
    const double x = magnitude > 1.0 ? 1.0 : magnitude;
    out[j] += fast_acos_unit(x);
  }
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void add_position_row(
    const double* __restrict a, const double* __restrict bx, const double* __restrict by,
    const double* __restrict bz, int count, double* __restrict out) {
  const double ax = a[0];
  const double ay = a[1];
  const double az = a[2];
  for (int j = 0; j < count; ++j) {
    const double dx = ax - bx[j];
    const double dy = ay - by[j];
    const double dz = az - bz[j];
    out[j] += std::sqrt(dx * dx + dy * dy + dz * dz);
  }
}

void check_joints(const Motion& motion, std::span<const int> joints, int root, const char* which) {
  const int count = motion.joint_count();
  auto bad = [count](int j) { return j < 0 || j >= count; };
  if (bad(root)) throw_usage(std::string("DTW root joint index out of range for the ") + which + " clip");
  for (int j : joints) {
    if (bad(j)) {
      throw_usage(std::string("DTW joint index ") + std::to_string(j) + " out of range for the " + which +
                  " clip (" + std::to_string(count) + " joints)");
    }
  }
}

}  // namespace

DtwCostTable::DtwCostTable(const Motion& input, const Motion& target, const JointPairing& joints, DtwCost cost)
    : cost_(cost), m_(input.frame_count()), n_(target.frame_count()), k_(joints.size()) {
  if (k_ == 0 || joints.b.size() != joints.a.size()) throw_usage("DTW needs at least one pair of joints");
  check_joints(input, joints.a, joints.root_a, "input");
  check_joints(target, joints.b, joints.root_b, "target");
  width_ = cost == DtwCost::kAngular ? 4 : 3;
  const std::size_t stride = static_cast<std::size_t>(width_) * k_;
  input_.resize(stride * m_);
  target_.resize(stride * n_);
  auto put_target = [this](int frame, int q, int c, double value) {
    target_[(static_cast<std::size_t>(q) * width_ + c) * n_ + frame] = value;
  };
  if (cost == DtwCost::kAngular) {
    for (int f = 0; f < m_; ++f) {
      for (int q = 0; q < k_; ++q) {
        const Eigen::Vector4d v = input.rotation(f, joints.a[q]).normalized().coeffs();
        for (int c = 0; c < 4; ++c) input_[stride * f + 4 * q + c] = v[c];
      }
    }
    for (int f = 0; f < n_; ++f) {
      for (int q = 0; q < k_; ++q) {
        const Eigen::Vector4d v = target.rotation(f, joints.b[q]).normalized().coeffs();
        for (int c = 0; c < 4; ++c) put_target(f, q, c, v[c]);
      }
    }
    return;
  }
  std::vector<Eigen::Vector3d> positions(static_cast<std::size_t>(m_) * k_);
  compute_root_relative_positions(input, joints.root_a, joints.a, positions);
  for (int f = 0; f < m_; ++f) {
    for (int q = 0; q < k_; ++q) {
      for (int c = 0; c < 3; ++c) input_[stride * f + 3 * q + c] = positions[static_cast<std::size_t>(f) * k_ + q][c];
    }
  }
  positions.assign(static_cast<std::size_t>(n_) * k_, Eigen::Vector3d::Zero());
  compute_root_relative_positions(target, joints.root_b, joints.b, positions);
  for (int f = 0; f < n_; ++f) {
    for (int q = 0; q < k_; ++q) {
      for (int c = 0; c < 3; ++c) put_target(f, q, c, positions[static_cast<std::size_t>(f) * k_ + q][c]);
    }
  }
}

void DtwCostTable::fill_row(int row, int lo, int hi, double* out) const {
  // Columns in chunks, so that a chunk of the target (all joints) and of the
  // output stays in L1 while every joint adds to it.
  constexpr int kChunk = 64;
  const double* a = input_.data() + static_cast<std::size_t>(width_) * k_ * row;
  auto column = [this](int q, int c, int j) {
    return target_.data() + (static_cast<std::size_t>(q) * width_ + c) * n_ + j;
  };
  for (int start = lo; start <= hi; start += kChunk) {
    const int count = std::min(kChunk, hi - start + 1);
    double* chunk = out + (start - lo);
    for (int j = 0; j < count; ++j) chunk[j] = 0.0;
    if (cost_ == DtwCost::kAngular) {
      for (int q = 0; q < k_; ++q) {
        add_angular_row(a + 4 * q, column(q, 0, start), column(q, 1, start), column(q, 2, start),
                        column(q, 3, start), count, chunk);
      }
      // Eq. 1: (2 / pi) acos |q_a . q_b|, summed over the joints.
      constexpr double kScale = 2.0 / std::numbers::pi;
      for (int j = 0; j < count; ++j) chunk[j] *= kScale;
    } else {
      for (int q = 0; q < k_; ++q) {
        add_position_row(a + 3 * q, column(q, 0, start), column(q, 1, start), column(q, 2, start), count, chunk);
      }
    }
  }
}

}  // namespace motionsim::detail
