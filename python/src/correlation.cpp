// correlation: pearson, spearman, kendall on NumPy arrays
// (motionsim/correlation/correlation.h).

#include "motionsim/correlation/correlation.h"

#include "bindings.h"

namespace motionsim::python {
namespace {

py::object correlate(CorrelationMethod method, py::object x, py::object y) {
  const auto a = to_float_array(x, "x", {}, ErrorKind::kInvalidArgument);
  const auto b = to_float_array(y, "y", {}, ErrorKind::kInvalidArgument);
  if (a.ndim() != b.ndim() || a.ndim() < 1 || a.ndim() > 2 ||
      !std::equal(a.shape(), a.shape() + a.ndim(), b.shape())) {
    throw_invalid_argument("x and y must be 1-D or 2-D arrays of the same shape, got " +
                           shape_string(a) + " and " + shape_string(b));
  }
  const std::size_t rows = a.ndim() == 1 ? 1 : static_cast<std::size_t>(a.shape(0));
  const std::size_t columns = static_cast<std::size_t>(a.shape(a.ndim() - 1));
  py::array_t<double> out(static_cast<py::ssize_t>(rows));
  const std::span<const double> sa(a.data(), static_cast<std::size_t>(a.size()));
  const std::span<const double> sb(b.data(), static_cast<std::size_t>(b.size()));
  const std::span<double> so(out.mutable_data(), rows);
  {
    py::gil_scoped_release release;
    correlate_rows(method, sa, sb, columns, so);
  }
  if (a.ndim() == 1) return py::float_(so[0]);
  return out;
}

constexpr const char* kCommon = R"doc(
Parameters
----------
x, y : array_like, 1-D of shape (n,) or 2-D of shape (rows, n)
    Real numbers; 2-D arrays are correlated row by row (row r of x with row r
    of y).

Returns
-------
float for 1-D input, (rows,) float64 ndarray for 2-D input.
NaN where a series has no two different values, holds a NaN, or has fewer
than two samples.

Raises
------
UsageError
    x and y differ in shape, or are not 1-D or 2-D.
)doc";

}  // namespace

void bind_correlation(py::module_& module) {
  module.def(
      "pearson",
      [](py::object x, py::object y) { return correlate(CorrelationMethod::kPearson, x, y); },
      py::arg("x"), py::arg("y"),
      (std::string("Pearson's correlation coefficient r (as scipy.stats.pearsonr's statistic).\n") +
       kCommon)
          .c_str());
  module.def(
      "spearman",
      [](py::object x, py::object y) { return correlate(CorrelationMethod::kSpearman, x, y); },
      py::arg("x"), py::arg("y"),
      (std::string("Spearman's rank correlation rho: Pearson of the average ranks, ties sharing "
                   "the mean of their\n"
                   "ranks (as scipy.stats.spearmanr).\n") +
       kCommon)
          .c_str());
  module.def(
      "kendall",
      [](py::object x, py::object y) { return correlate(CorrelationMethod::kKendall, x, y); },
      py::arg("x"), py::arg("y"),
      (std::string("Kendall's tau-b, with ties, in O(n log n) (as scipy.stats.kendalltau(x, y, "
                   "variant='b')).\n") +
       kCommon)
          .c_str());
}

}  // namespace motionsim::python
