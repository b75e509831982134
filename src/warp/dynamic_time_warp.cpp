#include "motionsim/warp/dynamic_time_warp.h"

#include <limits>
#include <string>

#include "motionsim/core/error.h"
#include "warp/dtw_band.h"
#include "warp/dtw_cost.h"
#include "warp/dtw_guide.h"
#include "warp/dtw_kernel.h"

namespace motionsim {
namespace {

// A caller's cost matrix as the kernel's cost source.
class MatrixCosts final : public detail::DtwCostSource {
 public:
  explicit MatrixCosts(const Eigen::MatrixXd& cost)
      : cost_(cost), nonnegative_(cost.minCoeff() >= 0.0) {}
  void fill_strip(int row0, int t0, int steps, double* out) const override {
    const int rows = static_cast<int>(cost_.rows());
    const int cols = static_cast<int>(cost_.cols());
    for (int s = 0; s < steps; ++s) {
      for (int r = 0; r < detail::kDtwLanes; ++r) {
        const int row = row0 + r;
        const int col = t0 + s - r;
        out[detail::kDtwLanes * s + r] =
            row < rows && col >= 0 && col < cols ? cost_(row, col) : 0.0;
      }
    }
  }
  void fill_cells(const int* rows, const int* cols, int count, double* out) const override {
    for (int c = 0; c < count; ++c) out[c] = cost_(rows[c], cols[c]);
  }
  bool nonnegative() const override { return nonnegative_; }

 private:
  const Eigen::MatrixXd& cost_;
  bool nonnegative_;
};

}  // namespace

std::string_view dtw_cost_name(DtwCost cost) {
  switch (cost) {
    case DtwCost::kAngular:
      return "angular";
    case DtwCost::kPosition:
      return "position";
  }
  return "angular";
}

std::optional<DtwCost> parse_dtw_cost(std::string_view name) {
  if (name == "angular") return DtwCost::kAngular;
  if (name == "position") return DtwCost::kPosition;
  return std::nullopt;
}

DtwResult dynamic_time_warp(const Motion& input, const Motion& target, const JointPairing& joints,
                            const DtwOptions& options) {
  // The band (and the memory check) first: a refusal must not cost the
  // time and memory of the cost tables.
  const detail::DtwBand band = detail::make_dtw_band(input.frame_count(), target.frame_count(),
                                                     options.band, options.max_cells);
  const detail::DtwCostTable table(input, target, joints, options.cost);
  return detail::run_dtw(band, table, true, nullptr,
                         detail::dtw_guide_path(input, target, joints, options, band));
}

DtwResult dtw_from_cost_matrix(const Eigen::MatrixXd& cost, const DtwOptions& options) {
  if (cost.rows() < 1 || cost.cols() < 1) throw_invalid_argument("DTW cost matrix is empty");
  if (cost.rows() > std::numeric_limits<int>::max() ||
      cost.cols() > std::numeric_limits<int>::max()) {
    throw_resource_limit({}, "DTW cost matrix is too large");
  }
  if (!cost.allFinite()) throw_invalid_argument("DTW cost matrix has a NaN or infinite entry");
  const detail::DtwBand band =
      detail::make_dtw_band(static_cast<int>(cost.rows()), static_cast<int>(cost.cols()),
                            options.band, options.max_cells);
  return detail::run_dtw(band, MatrixCosts(cost));
}

std::vector<double> lockstep_frame_costs(const Motion& a, const Motion& b,
                                         const JointPairing& joints, DtwCost cost) {
  if (a.frame_count() != b.frame_count()) {
    throw_incompatible("lock-step cost needs clips of equal length, got " +
                       std::to_string(a.frame_count()) + " and " + std::to_string(b.frame_count()) +
                       " frames");
  }
  const detail::DtwCostTable table(a, b, joints, cost);
  std::vector<double> costs(static_cast<std::size_t>(a.frame_count()));
  for (int f = 0; f < a.frame_count(); ++f)
    table.fill_row(f, f, f, &costs[static_cast<std::size_t>(f)]);
  return costs;
}

double mean_lockstep_cost(const Motion& a, const Motion& b, const JointPairing& joints,
                          DtwCost cost) {
  const std::vector<double> costs = lockstep_frame_costs(a, b, joints, cost);
  double total = 0.0;
  for (double cell : costs) total += cell;
  return total / (static_cast<double>(a.frame_count()) * joints.size());
}

}  // namespace motionsim
