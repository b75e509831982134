#pragma once
// Cell costs C[i][j] of input frame i against target frame j, laid out so a
// row of the matrix is one vectorizable loop per joint.

#include <cstddef>
#include <span>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/skeleton/joint_map.h"
#include "motionsim/warp/dynamic_time_warp.h"

namespace motionsim::detail {

class DtwCostTable {
 public:
  // Copies what the cost needs once: normalized quaternions (kAngular) or
  // root-relative positions (kPosition) of the selected joints. Throws
  // Error(kUsage) for an empty pairing or joint indices outside the rigs.
  DtwCostTable(const Motion& input, const Motion& target, const JointPairing& joints, DtwCost cost);
  // target_ points into target_storage_.
  DtwCostTable(const DtwCostTable&) = delete;
  DtwCostTable& operator=(const DtwCostTable&) = delete;

  int input_frames() const { return m_; }
  int target_frames() const { return n_; }
  int joint_count() const { return k_; }

  // out[0 .. hi - lo] = C[row][lo .. hi].
  void fill_row(int row, int lo, int hi, double* out) const;

 private:
  DtwCost cost_;
  int m_ = 0;
  int n_ = 0;
  int k_ = 0;
  int width_ = 0;  // doubles per joint: 4 (quaternion) or 3 (position)
  // Input: frame-major, width_ * k_ doubles per frame.
  std::vector<double> input_;
  // Target: component-major, so consecutive target frames are contiguous:
  // value c of joint q at frame j is target_[(q * width_ + c) * target_stride_
  // + j], target_ pointing into target_storage_ at a 64-byte boundary.
  static constexpr std::size_t kAlignDoubles = 8;
  std::vector<double> target_storage_;
  double* target_ = nullptr;
  std::size_t target_stride_ = 0;  // n_ rounded up to kAlignDoubles
};

// The same cost for library search, where one target (the query) meets many
// inputs (library clips) given as feature arrays (ClipView layout: frame-
// major, (w, x, y, z) per joint for kAngular, (x, y, z) for kPosition). The
// target is laid out once; each input frame is prepared by
// prepare_cost_input, after which fill_row gives exactly the values
// DtwCostTable gives for the same Motion data (same normalization, same
// component order, same row kernels).
class DtwTargetColumns {
 public:
  DtwTargetColumns(std::span<const double> values, int frames, int joints, DtwCost cost);
  DtwTargetColumns(const DtwTargetColumns&) = delete;
  DtwTargetColumns& operator=(const DtwTargetColumns&) = delete;

  int frames() const { return n_; }
  int joint_count() const { return k_; }
  DtwCost cost() const { return cost_; }
  // Doubles per prepared input frame: 4 or 3 per joint.
  int input_width() const { return width_ * k_; }
  // out[0 .. hi - lo] = C[input][lo .. hi] for one prepared input frame.
  void fill_row(const double* prepared_input, int lo, int hi, double* out) const;

 private:
  DtwCost cost_;
  int n_ = 0;
  int k_ = 0;
  int width_ = 0;
  std::vector<double> storage_;
  double* target_ = nullptr;
  std::size_t stride_ = 0;
};

// One input frame's `joints` values (ClipView layout) as the cost rows read
// them: for kAngular each quaternion normalized (Eigen's normalized(), as
// DtwCostTable does) in Eigen's (x, y, z, w) order; positions as they are.
// Writes 4 * joints or 3 * joints doubles.
void prepare_cost_input(const double* values, int joints, DtwCost cost, double* out);

}  // namespace motionsim::detail
