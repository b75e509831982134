#pragma once
// Cell costs C[i][j] of input frame i against target frame j, in the order
// the DTW kernel consumes them: strips of kDtwLanes input frames, walked
// along anti-diagonals (see dtw_kernel.h).

#include <cstddef>
#include <span>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/skeleton/joint_map.h"
#include "motionsim/warp/dynamic_time_warp.h"

namespace motionsim::detail {

// Rows (input frames) the kernel advances together, one per vector lane.
inline constexpr int kDtwLanes = 8;

// Where the kernel's costs come from.
class DtwCostSource {
 public:
  virtual ~DtwCostSource() = default;
  // Skewed strip: out[kDtwLanes * s + r] = C[row0 + r][t0 + s - r] for
  // s in [0, steps) and r in [0, kDtwLanes). Entries whose row is past the
  // last one or whose column is outside [0, cols) may hold anything
  // (the kernel ignores them); steps <= kDtwStripChunk.
  virtual void fill_strip(int row0, int t0, int steps, double* out) const = 0;
  // out[c] = C[rows[c]][cols[c]] for c in [0, count): bit for bit the values
  // fill_strip gives for the same cells.
  virtual void fill_cells(const int* rows, const int* cols, int count, double* out) const = 0;
  // True when no cost is negative, so that T never decreases along a path
  // and the kernel may skip cells that cannot be on the best path.
  virtual bool nonnegative() const = 0;
};

// Most steps one fill_strip call is asked for.
inline constexpr int kDtwStripChunk = 32;

// The instruction sets the cost loops are built for; they are picked once
// per table (the best the CPU has unless a test asks for another). The
// AVX-512 and AVX2 builds use fused multiply-adds and give identical costs;
// the baseline build does not, so its costs can differ in the last bits
// (docs/dtw.md).
enum class DtwIsa : unsigned char { kBaseline, kAvx2, kAvx512 };
DtwIsa best_dtw_isa();
bool dtw_isa_available(DtwIsa isa);

class DtwCostTable final : public DtwCostSource {
 public:
  // Copies what the cost needs once: normalized quaternions (kAngular) or
  // root-relative positions (kPosition) of the selected joints. Throws
  // Error(kInvalidArgument) for an empty pairing or joint indices outside the rigs,
  // and Error(kCorruptInput) for a rotation or position that is not finite
  // (naming the clip and frame).
  DtwCostTable(const Motion& input, const Motion& target, const JointPairing& joints, DtwCost cost,
               DtwIsa isa = best_dtw_isa());

  int input_frames() const { return m_; }
  int target_frames() const { return n_; }
  int joint_count() const { return k_; }

  void fill_strip(int row0, int t0, int steps, double* out) const override;
  void fill_cells(const int* rows, const int* cols, int count, double* out) const override;
  bool nonnegative() const override { return true; }

  // out[0 .. hi - lo] = C[row][lo .. hi], bit for bit what fill_cells and
  // fill_strip give for those cells.
  void fill_row(int row, int lo, int hi, double* out) const;

 private:
  DtwCost cost_;
  DtwIsa isa_;
  int m_ = 0;
  int n_ = 0;
  int k_ = 0;
  int width_ = 0;  // doubles per joint: 4 (quaternion) or 3 (position)
  // Input, component-major: value c of joint q at input frame i is
  // input_[(q * width_ + c) * input_stride_ + i]; kDtwLanes zero frames
  // after the last, so a strip past the end reads zeros.
  std::vector<double> input_;
  std::size_t input_stride_ = 0;
  // Target, component-major and reversed: value c of joint q at target
  // frame j is target_[(q * width_ + c) * target_stride_ + kTargetPad +
  // (n - 1 - j)], so the frames of one skewed step (j = t, t-1, ..., t-7)
  // are contiguous; kTargetPad zeros on both sides (DtwTargetColumns lays
  // out its target the same way).
  static constexpr int kTargetPad = kDtwLanes;
  friend class DtwTargetColumns;
  std::vector<double> target_;
  std::size_t target_stride_ = 0;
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
  DtwIsa isa_;
  int n_ = 0;
  int k_ = 0;
  int width_ = 0;
  std::vector<double> target_;
  std::size_t stride_ = 0;
};

// One input frame's `joints` values (ClipView layout) as the cost rows read
// them: for kAngular each quaternion normalized (Eigen's normalized(), as
// DtwCostTable does) in Eigen's (x, y, z, w) order; positions as they are.
// Writes 4 * joints or 3 * joints doubles.
void prepare_cost_input(const double* values, int joints, DtwCost cost, double* out);

}  // namespace motionsim::detail
