#include "warp/dtw_cost.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <span>
#include <string>

#include "motionsim/core/error.h"
#include "motionsim/skeleton/forward_kinematics.h"
#include "warp/fast_acos.h"

namespace motionsim::detail {
namespace {

// How a joint's term reaches the output: the first joint stores it (0 + v is
// v exactly, so no zeroing pass), the others add, and the last one of the
// angular cost also applies eq. 1's scale, in the same order of operations
// as summing first and scaling after.
enum class Term { kStore, kAdd, kAddScale, kStoreScale };

constexpr double kAngularScale = 2.0 / std::numbers::pi;  // eq. 1: (2 / pi) acos

template <Term kTerm>
inline void put_term(double* out, double value) {
  if constexpr (kTerm == Term::kStore) *out = value;
  if constexpr (kTerm == Term::kAdd) *out += value;
  if constexpr (kTerm == Term::kAddScale) *out = (*out + value) * kAngularScale;
  if constexpr (kTerm == Term::kStoreScale) *out = value * kAngularScale;
}

template <Term kTerm>
inline void angular_terms(const double* __restrict a, const double* __restrict b0, const double* __restrict b1,
                          const double* __restrict b2, const double* __restrict b3, int count,
                          double* __restrict out) {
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
    put_term<kTerm>(out + j, fast_acos_unit(x));
  }
}

template <Term kTerm>
inline void position_terms(const double* __restrict a, const double* __restrict bx, const double* __restrict by,
                           const double* __restrict bz, int count, double* __restrict out) {
  const double ax = a[0];
  const double ay = a[1];
  const double az = a[2];
  for (int j = 0; j < count; ++j) {
    const double dx = ax - bx[j];
    const double dy = ay - by[j];
    const double dz = az - bz[j];
    put_term<kTerm>(out + j, std::sqrt(dx * dx + dy * dy + dz * dz));
  }
}

// Columns in chunks, so that a chunk of the target (all joints) and of the
// output stays in L1 while every joint adds to it.
constexpr int kChunk = 128;

// A whole row per call: these loops are the whole cost of DTW, and are
// built for AVX-512 and AVX2 as well as the baseline, picked at load time
// (once per row, not per joint and chunk). `a`: the input frame's k
// quaternions; `b`: the target, component-major with `stride` doubles per
// component; columns lo .. lo + count - 1.
__attribute__((target_clones("avx512f", "avx2", "default"))) void angular_row(
    const double* a, const double* b, std::size_t stride, int k, int lo, int count, double* out) {
  for (int start = 0; start < count; start += kChunk) {
    const int size = std::min(kChunk, count - start);
    double* chunk = out + start;
    auto column = [&](int q, int c) { return b + (static_cast<std::size_t>(q) * 4 + c) * stride + lo + start; };
    for (int q = 0; q < k; ++q) {
      const double* aq = a + 4 * q;
      if (k == 1) {
        angular_terms<Term::kStoreScale>(aq, column(q, 0), column(q, 1), column(q, 2), column(q, 3), size, chunk);
      } else if (q == 0) {
        angular_terms<Term::kStore>(aq, column(q, 0), column(q, 1), column(q, 2), column(q, 3), size, chunk);
      } else if (q + 1 < k) {
        angular_terms<Term::kAdd>(aq, column(q, 0), column(q, 1), column(q, 2), column(q, 3), size, chunk);
      } else {
        angular_terms<Term::kAddScale>(aq, column(q, 0), column(q, 1), column(q, 2), column(q, 3), size, chunk);
      }
    }
  }
}

// Same for the position cost (three components per joint, no scale).
__attribute__((target_clones("avx512f", "avx2", "default"))) void position_row(
    const double* a, const double* b, std::size_t stride, int k, int lo, int count, double* out) {
  for (int start = 0; start < count; start += kChunk) {
    const int size = std::min(kChunk, count - start);
    double* chunk = out + start;
    auto column = [&](int q, int c) { return b + (static_cast<std::size_t>(q) * 3 + c) * stride + lo + start; };
    for (int q = 0; q < k; ++q) {
      const double* aq = a + 3 * q;
      if (q == 0) {
        position_terms<Term::kStore>(aq, column(q, 0), column(q, 1), column(q, 2), size, chunk);
      } else {
        position_terms<Term::kAdd>(aq, column(q, 0), column(q, 1), column(q, 2), size, chunk);
      }
    }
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
  // Each component's row starts on a 64-byte boundary, so that vector loads
  // of the same columns are aligned alike and split no more cache lines than
  // they must.
  target_stride_ = (static_cast<std::size_t>(n_) + kAlignDoubles - 1) / kAlignDoubles * kAlignDoubles;
  target_storage_.assign(stride * target_stride_ + kAlignDoubles, 0.0);
  const auto address = reinterpret_cast<std::uintptr_t>(target_storage_.data());
  const std::size_t misalignment = address % (kAlignDoubles * sizeof(double));
  target_ = target_storage_.data() + (misalignment == 0 ? 0 : (kAlignDoubles * sizeof(double) - misalignment) / sizeof(double));
  auto put_target = [this](int frame, int q, int c, double value) {
    target_[(static_cast<std::size_t>(q) * width_ + c) * target_stride_ + frame] = value;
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
  const double* a = input_.data() + static_cast<std::size_t>(width_) * k_ * row;
  if (cost_ == DtwCost::kAngular) {
    angular_row(a, target_, target_stride_, k_, lo, hi - lo + 1, out);
  } else {
    position_row(a, target_, target_stride_, k_, lo, hi - lo + 1, out);
  }
}

DtwTargetColumns::DtwTargetColumns(std::span<const double> values, int frames, int joints, DtwCost cost)
    : cost_(cost), n_(frames), k_(joints), width_(cost == DtwCost::kAngular ? 4 : 3) {
  if (k_ < 1 || n_ < 1) throw_usage("DTW needs at least one joint and one frame");
  if (values.size() != static_cast<std::size_t>(n_) * k_ * width_) throw_usage("DTW feature array of the wrong size");
  constexpr std::size_t kAlign = 8;
  stride_ = (static_cast<std::size_t>(n_) + kAlign - 1) / kAlign * kAlign;
  storage_.assign(static_cast<std::size_t>(width_) * k_ * stride_ + kAlign, 0.0);
  const auto address = reinterpret_cast<std::uintptr_t>(storage_.data());
  const std::size_t misalignment = address % (kAlign * sizeof(double));
  target_ = storage_.data() + (misalignment == 0 ? 0 : (kAlign * sizeof(double) - misalignment) / sizeof(double));
  std::vector<double> frame(static_cast<std::size_t>(width_) * k_);
  for (int f = 0; f < n_; ++f) {
    prepare_cost_input(values.data() + static_cast<std::size_t>(f) * width_ * k_, k_, cost_, frame.data());
    for (int q = 0; q < k_; ++q) {
      for (int c = 0; c < width_; ++c) {
        target_[(static_cast<std::size_t>(q) * width_ + c) * stride_ + f] = frame[static_cast<std::size_t>(q) * width_ + c];
      }
    }
  }
}

void DtwTargetColumns::fill_row(const double* prepared_input, int lo, int hi, double* out) const {
  if (cost_ == DtwCost::kAngular) {
    angular_row(prepared_input, target_, stride_, k_, lo, hi - lo + 1, out);
  } else {
    position_row(prepared_input, target_, stride_, k_, lo, hi - lo + 1, out);
  }
}

void prepare_cost_input(const double* values, int joints, DtwCost cost, double* out) {
  if (cost == DtwCost::kAngular) {
    for (int q = 0; q < joints; ++q) {
      const double* v = values + 4 * q;
      // The same expression as DtwCostTable: Quaterniond::normalized().coeffs().
      const Eigen::Vector4d c = Eigen::Quaterniond(v[0], v[1], v[2], v[3]).normalized().coeffs();
      for (int i = 0; i < 4; ++i) out[4 * q + i] = c[i];
    }
    return;
  }
  for (int i = 0; i < 3 * joints; ++i) out[i] = values[i];
}

}  // namespace motionsim::detail
