#include "warp/dtw_kernel.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "motionsim/core/error.h"

// Lane vectors only live inside the always-inline helpers of one function.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace motionsim::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kLanes = kDtwLanes;
// T of the row above a strip is kept in one buffer indexed by column + kPad
// (columns -kPad .. cols + kPad - 1), so that the skewed steps at both ends
// of a strip read +infinity instead of leaving the buffer.
constexpr int kPad = kDtwLanes;
// Steps per cost chunk near the end of a pruned strip.
constexpr int kShortChunk = 8;

typedef double Lanes __attribute__((vector_size(kLanes * sizeof(double))));
typedef std::int64_t LaneMask __attribute__((vector_size(kLanes * sizeof(double))));
typedef std::int8_t LaneBytes __attribute__((vector_size(kLanes)));

#define MOTIONSIM_DTW_INLINE inline __attribute__((always_inline))

// Through a reference, not a return value: clang refuses a vector return
// in the clones without AVX-512 (-Wpsabi is an error there).
MOTIONSIM_DTW_INLINE void load_lanes(Lanes& v, const double* p) { std::memcpy(&v, p, sizeof v); }
MOTIONSIM_DTW_INLINE void store_lanes(double* p, const Lanes& v) { std::memcpy(p, &v, sizeof v); }

// Bit r set when lane r of the mask is set.
MOTIONSIM_DTW_INLINE unsigned lane_bits(const LaneMask& mask) {
  const LaneBytes bytes = __builtin_convertvector(mask, LaneBytes);  // 0 or -1 per lane
  std::uint64_t x;
  std::memcpy(&x, &bytes, sizeof x);
  // One bit per byte, gathered into the top byte by one multiplication.
  return static_cast<unsigned>(((x & 0x0101010101010101ULL) * 0x0102040810204080ULL) >> 56);
}

// T of the strip's lanes one step back, and the `up` candidates one step
// back (which are this step's diagonal candidates).
struct StripState {
  alignas(64) double t[kLanes];
  alignas(64) double up[kLanes];
  unsigned alive_before = ~0u;  // lanes at or below ub one step back (once past stop_after)
};

// Runs `steps` anti-diagonal steps from t0 over one strip. cost[8 s + r]:
// C of lane r at step t0 + s, +infinity where the cell is outside the band
// (or skipped). prev: T of the row above, indexed by column + kPad; lane 7's
// result of step t (row i + 7, column t - 7) is written back to it, behind
// the columns still to be read. choices[2 s] and [2 s + 1]: per lane, the
// outcome of `up < diagonal` and of `left < min(diagonal, up)` -- together
// the predecessor chosen with the documented tie order (diagonal, up, left).
// Stops after the second of two steps in a row past column stop_after (lane
// 0) at which every lane's T is above ub -- a step's cells depend on the two
// steps before it -- and returns the steps run.
__attribute__((target_clones("avx512f", "avx2", "default"))) int accumulate_steps(
    double* __restrict prev, const double* __restrict cost, int t0, int steps, double ub,
    int stop_after, StripState& state, std::uint8_t* __restrict choices) {
  Lanes t_row, up_before;
  load_lanes(t_row, state.t);
  load_lanes(up_before, state.up);
  const Lanes bound = Lanes{} + ub;
  unsigned alive_before = state.alive_before;
  int s = 0;
  while (s < steps) {
    const int t = t0 + s;
    const Lanes above = {prev[t + kPad], 0, 0, 0, 0, 0, 0, 0};
    // up: lane r - 1 of the previous step (lane 0: the row above); left:
    // the same lane one step back; diagonal: up one step back.
    const Lanes up = __builtin_shufflevector(t_row, above, 8, 0, 1, 2, 3, 4, 5, 6);
    const Lanes diagonal = up_before;
    const LaneMask up_wins = up < diagonal;
    const Lanes best_of_two = up_wins ? up : diagonal;
    const LaneMask left_wins = t_row < best_of_two;
    // The smallest of the three, as a value (which one of equal values is
    // the choice's business, recorded above), by a shorter chain of
    // dependent operations than the choice itself.
    const Lanes low = t_row < diagonal ? t_row : diagonal;
    const Lanes best = up < low ? up : low;
    Lanes row_cost;
    load_lanes(row_cost, cost + kLanes * s);
    const Lanes next = row_cost + best;
    prev[t - (kLanes - 1) + kPad] = next[kLanes - 1];
    choices[2 * s] = static_cast<std::uint8_t>(lane_bits(up_wins));
    choices[2 * s + 1] = static_cast<std::uint8_t>(lane_bits(left_wins));
    up_before = up;
    t_row = next;
    ++s;
    if (t > stop_after) {
      const unsigned alive = lane_bits(next <= bound);
      if ((alive | alive_before) == 0) break;
      alive_before = alive;
    }
  }
  store_lanes(state.t, t_row);
  store_lanes(state.up, up_before);
  state.alive_before = alive_before;
  return s;
}

// The strips of a band: rows 8 s .. 8 s + 7 walked from step lo[8 s] to
// hi[last row] + (rows - 1), two bytes of choices per step.
struct StripLayout {
  std::vector<int> first_step;
  std::vector<int> last_step;
  std::vector<std::int64_t> offset;  // bytes
  std::int64_t bytes = 0;
};

StripLayout strip_layout(const DtwBand& band) {
  StripLayout layout;
  const int strips = (band.rows + kLanes - 1) / kLanes;
  layout.first_step.resize(static_cast<std::size_t>(strips));
  layout.last_step.resize(static_cast<std::size_t>(strips));
  layout.offset.resize(static_cast<std::size_t>(strips));
  for (int s = 0; s < strips; ++s) {
    const int first = kLanes * s;
    const int rows = std::min(kLanes, band.rows - first);
    layout.first_step[s] = band.lo[first];
    layout.last_step[s] = band.hi[first + rows - 1] + rows - 1;
    layout.offset[s] = layout.bytes;
    layout.bytes += 2 * static_cast<std::int64_t>(layout.last_step[s] - layout.first_step[s] + 1);
  }
  return layout;
}

[[noreturn]] void throw_not_finite(int row) {
  throw Error(ErrorKind::kCorruptInput, "DTW cost is not finite for input frame " +
                                            std::to_string(row) +
                                            " (a rotation or position is NaN or infinite)");
}

// A path's cost summed from (0, 0) in path order -- the same additions the
// recursion makes along it, so T[m-1][n-1] <= this bound. +infinity when a
// cost on it is not finite.
double path_cost(const std::vector<int>& rows, const std::vector<int>& cols,
                 const DtwCostSource& costs) {
  std::vector<double> c(rows.size());
  costs.fill_cells(rows.data(), cols.data(), static_cast<int>(rows.size()), c.data());
  double total = c[0];
  for (std::size_t k = 1; k < c.size(); ++k) total = c[k] + total;
  return std::isfinite(total) ? total : kInf;
}

bool in_band(const DtwBand& band, int r, int c) {
  return r >= 0 && r < band.rows && c >= 0 && c < band.cols && c >= band.lo[r] && c <= band.hi[r];
}

// The monotone path that follows the band's (rescaled) diagonal as closely
// as it can.
double diagonal_path_cost(const DtwBand& band, const DtwCostSource& costs) {
  const std::int64_t m1 = band.rows - 1;
  const std::int64_t n1 = band.cols - 1;
  std::vector<int> rows;
  std::vector<int> cols;
  rows.reserve(static_cast<std::size_t>(band.rows + band.cols));
  cols.reserve(rows.capacity());
  int i = 0;
  int j = 0;
  rows.push_back(0);
  cols.push_back(0);
  auto off_line = [&](int r, int c) {
    const std::int64_t d = static_cast<std::int64_t>(c) * m1 - static_cast<std::int64_t>(r) * n1;
    return d < 0 ? -d : d;
  };
  while (i < band.rows - 1 || j < band.cols - 1) {
    const int moves[3][2] = {{i + 1, j + 1}, {i + 1, j}, {i, j + 1}};
    int best = -1;
    for (int k = 0; k < 3; ++k) {
      if (!in_band(band, moves[k][0], moves[k][1])) continue;
      if (best < 0 || off_line(moves[k][0], moves[k][1]) < off_line(moves[best][0], moves[best][1]))
        best = k;
    }
    assert(best >= 0);  // a connected band always has a next cell
    if (best < 0) return kInf;
    i = moves[best][0];
    j = moves[best][1];
    rows.push_back(i);
    cols.push_back(j);
  }
  return path_cost(rows, cols, costs);
}

// A caller's path, if it is a complete one inside the band.
double guide_path_cost(const DtwBand& band, std::span<const std::pair<int, int>> guide,
                       const DtwCostSource& costs) {
  if (guide.empty() || guide.front() != std::pair{0, 0} ||
      guide.back() != std::pair{band.rows - 1, band.cols - 1}) {
    return kInf;
  }
  std::vector<int> rows;
  std::vector<int> cols;
  rows.reserve(guide.size());
  cols.reserve(guide.size());
  for (std::size_t k = 0; k < guide.size(); ++k) {
    const auto [i, j] = guide[k];
    if (!in_band(band, i, j)) return kInf;
    if (k > 0) {
      const int di = i - guide[k - 1].first;
      const int dj = j - guide[k - 1].second;
      if (di < 0 || dj < 0 || di > 1 || dj > 1 || di + dj == 0) return kInf;
    }
    rows.push_back(i);
    cols.push_back(j);
  }
  return path_cost(rows, cols, costs);
}

// One run of the recursion, pruning above `ub` (+infinity: none). Returns
// false when pruning lost the corner (T[m-1][n-1] > ub), which a correct ub
// never does.
bool run_strips(const DtwBand& band, const DtwCostSource& costs, double ub,
                const StripLayout& layout, std::uint8_t* choices, double& out_total,
                DtwRunStats& stats) {
  const int m = band.rows;
  const int n = band.cols;
  const bool pruning = ub < kInf;
  std::vector<double> prev(static_cast<std::size_t>(n) + 2 * kPad, kInf);
  prev[-1 + kPad] = 0.0;  // the diagonal candidate of (0, 0): T[0][0] = C[0][0] + 0
  // Columns of the row above with T <= ub (row -1: only column -1).
  int alive_lo = -1;
  int alive_hi = -1;
  int written_hi = -1;  // highest column of prev any strip has written
  alignas(64) double cost[kLanes * kDtwStripChunk];
  const int strips = static_cast<int>(layout.first_step.size());
  for (int s = 0; s < strips; ++s) {
    const int i = kLanes * s;
    const int rows = std::min(kLanes, m - i);
    const int first_step = layout.first_step[s];
    const int last_step = layout.last_step[s];
    // Columns left of the row above's first T <= ub are above ub in every
    // row of the strip too (their predecessors all are).
    const int begin = std::max(first_step, alive_lo);
    int lo[kLanes];
    int hi[kLanes];
    int full_lo = begin;  // steps at which every lane is inside its range
    int full_hi = last_step;
    for (int r = 0; r < kLanes; ++r) {
      if (r < rows) {
        lo[r] = std::max(band.lo[i + r], begin);
        hi[r] = band.hi[i + r];
        full_lo = std::max(full_lo, lo[r] + r);
        full_hi = std::min(full_hi, hi[r] + r);
      } else {
        lo[r] = std::numeric_limits<int>::max();
        hi[r] = std::numeric_limits<int>::min();
        full_hi = std::numeric_limits<int>::min();
      }
    }
    StripState state;
    for (int r = 0; r < kLanes; ++r) {
      state.t[r] = kInf;
      state.up[r] = kInf;
    }
    state.up[0] = prev[begin - 1 + kPad];
    const int stop_after = pruning ? alive_hi : std::numeric_limits<int>::max();
    std::uint8_t* strip_choices = choices + layout.offset[s];
    int t = begin;
    int last_run = begin - 1;
    bool stopped = false;
    while (t <= last_step) {
      // Full chunks while the strip cannot stop yet (lane 0 still inside the
      // row above's cells at or below ub), then short ones, so that little
      // cost is computed past the stop.
      const int chunk = t + kDtwStripChunk <= stop_after ? kDtwStripChunk : kShortChunk;
      const int steps = std::min(chunk, last_step - t + 1);
      costs.fill_strip(i, t, steps, cost);
      // Cells outside their row's range become +infinity; the ones inside
      // must be finite (c * 0 is 0 for finite c, NaN otherwise). One probe
      // per lane, so the loop over whole steps vectorizes.
      double probe[kLanes] = {};
      const int whole_from =
          static_cast<int>(std::clamp<std::int64_t>(std::int64_t{full_lo} - t, 0, steps));
      const int whole_to = static_cast<int>(
          std::clamp<std::int64_t>(std::int64_t{full_hi} - t + 1, whole_from, steps));
      for (int k = whole_from; k < whole_to; ++k) {
        for (int r = 0; r < kLanes; ++r) probe[r] += cost[kLanes * k + r] * 0.0;
      }
      for (int k = 0; k < steps; ++k) {
        if (k == whole_from) k = whole_to;
        if (k >= steps) break;
        double* c = cost + kLanes * k;
        for (int r = 0; r < kLanes; ++r) {
          const int col = t + k - r;
          if (col >= lo[r] && col <= hi[r]) {
            probe[r] += c[r] * 0.0;
          } else {
            c[r] = kInf;
          }
        }
      }
      double any = 0.0;
      for (double p : probe) any += p;
      if (any != 0.0) {
        for (int k = 0; k < steps; ++k) {
          for (int r = 0; r < kLanes; ++r) {
            const int col = t + k - r;
            if (col >= lo[r] && col <= hi[r] && !std::isfinite(cost[kLanes * k + r]))
              throw_not_finite(i + r);
          }
        }
      }
      const int done =
          accumulate_steps(prev.data(), cost, t, steps, ub, stop_after, state,
                           strip_choices + 2 * static_cast<std::int64_t>(t - first_step));
      stats.cells_computed += static_cast<std::int64_t>(done) * kLanes;
      last_run = t + done - 1;
      if (done < steps) {
        stopped = true;
        break;
      }
      t += steps;
    }
    // prev now holds row i + 7 up to column last_run - 7; what lies beyond,
    // from older rows, is above ub in this row (or was never reached).
    const int written = last_run - (kLanes - 1);
    for (int c = std::max(written + 1, -kPad); c <= written_hi; ++c) prev[c + kPad] = kInf;
    written_hi = std::max(written_hi, written);
    if (s + 1 == strips) {
      // Lane rows - 1 at the last step is (m - 1, n - 1).
      out_total = stopped || last_run != last_step ? kInf : state.t[rows - 1];
      return !pruning || out_total <= ub;
    }
    if (pruning) {
      const int last_row = i + kLanes - 1;
      alive_lo = std::numeric_limits<int>::max();
      alive_hi = -1;
      const int from = std::max(band.lo[last_row], begin);
      const int to = std::min(band.hi[last_row], written);
      for (int c = from; c <= to; ++c) {
        if (prev[c + kPad] <= ub) {
          alive_lo = std::min(alive_lo, c);
          alive_hi = c;
        }
      }
      if (alive_hi < 0) return false;  // no cell of the row at or below ub: ub was wrong
    }
  }
  return false;  // not reached: the last strip returns
}

}  // namespace

std::int64_t dtw_choice_bytes(const DtwBand& band) { return strip_layout(band).bytes; }

DtwResult run_dtw(const DtwBand& band, const DtwCostSource& costs, bool prune,
                  DtwRunStats* out_stats, std::span<const std::pair<int, int>> guide) {
  const StripLayout layout = strip_layout(band);
  // Every choice read by the backtracking was written by the run; the rest
  // of the buffer is never read, so it is left uninitialized.
  std::unique_ptr<std::uint8_t[]> choices(new std::uint8_t[static_cast<std::size_t>(layout.bytes)]);
  DtwRunStats stats;
  double ub = kInf;
  if (prune && costs.nonnegative()) {
    const double diagonal = diagonal_path_cost(band, costs);
    const double guided = guide_path_cost(band, guide, costs);
    ub = std::min(diagonal, guided);
    stats.guided = guided < diagonal;
  }
  stats.pruned = ub < kInf;
  double total = kInf;
  if (!run_strips(band, costs, ub, layout, choices.get(), total, stats)) {
    stats.rerun = true;
    run_strips(band, costs, kInf, layout, choices.get(), total, stats);
  }
  if (out_stats != nullptr) *out_stats = stats;

  DtwResult result;
  result.total_cost = total;
  result.stored_cells = band.cells;
  result.stored_bytes = layout.bytes;
  result.band_half_width = band.half_width;
  int i = band.rows - 1;
  int j = band.cols - 1;
  result.path.reserve(static_cast<std::size_t>(band.rows) + band.cols);
  result.path.emplace_back(i, j);
  while (i > 0 || j > 0) {
    assert(j >= band.lo[i] && j <= band.hi[i]);
    const int s = i / kLanes;
    const int r = i % kLanes;
    const std::int64_t at =
        layout.offset[s] + 2 * static_cast<std::int64_t>(j + r - layout.first_step[s]);
    const bool left = (choices[at + 1] >> r) & 1;
    const bool up = (choices[at] >> r) & 1;
    if (!left) --i;        // diagonal or up
    if (left || !up) --j;  // diagonal or left
    result.path.emplace_back(i, j);
  }
  std::reverse(result.path.begin(), result.path.end());
  result.input_frame_of_target.assign(static_cast<std::size_t>(band.cols), -1);
  for (const auto& [input_frame, target_frame] : result.path) {
    int& first = result.input_frame_of_target[target_frame];
    if (first < 0) first = input_frame;
  }
  return result;
}

}  // namespace motionsim::detail
