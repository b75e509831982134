// Cost of one correlation of a 1,000-sample joint-axis series, and of
// turning two 1,000-frame clips of 8 joints into series. The 19-metric
// comparison of two such takes runs 15 metrics x 3 methods over these.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

#include "correlation/inversions.h"
#include "correlation/sort_order.h"
#include "motionsim/correlation/correlation.h"
#include "motionsim/rotation/parameterisation.h"

namespace motionsim {
namespace {

constexpr int kSamples = 1000;
constexpr int kJoints = 8;

// Smooth curves like joint angles (a few slow sine components plus a little
// noise), with no exact ties.
std::vector<double> smooth_series(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, 6.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  const double p0 = phase(rng);
  const double p1 = phase(rng);
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i)
    x[i] = std::sin(0.013 * i + p0) + 0.4 * std::sin(0.051 * i + p1) + noise(rng);
  return x;
}

void bench_method(benchmark::State& state, CorrelationMethod method) {
  const std::vector<double> a = smooth_series(kSamples, 1);
  const std::vector<double> b = smooth_series(kSamples, 2);
  CorrelationWorkspace workspace;
  for (auto _ : state) benchmark::DoNotOptimize(series_score(method, a, b, workspace));
}
BENCHMARK_CAPTURE(bench_method, pearson, CorrelationMethod::kPearson);
BENCHMARK_CAPTURE(bench_method, spearman, CorrelationMethod::kSpearman);
BENCHMARK_CAPTURE(bench_method, kendall, CorrelationMethod::kKendall);

void bench_kendall_random(benchmark::State& state) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> a(kSamples);
  std::vector<double> b(kSamples);
  for (int i = 0; i < kSamples; ++i) {
    a[i] = noise(rng);
    b[i] = noise(rng);
  }
  CorrelationWorkspace workspace;
  for (auto _ : state) benchmark::DoNotOptimize(kendall_tau_b(a, b, workspace));
}
BENCHMARK(bench_kendall_random);

// The two steps behind the rank correlations, each with the alternative it
// replaced: sorting one smooth series (quantised 16-bit keys vs the 64-bit
// radix sort) and counting the inversions of a random permutation (bitset vs
// merge sort).
void bench_sort(benchmark::State& state, bool quantised, int n = kSamples) {
  const std::vector<double> x = smooth_series(n, 1);
  const detail::ValueRange range = detail::value_range(x);
  std::vector<int> order(n);
  std::vector<int> scratch(n);
  for (auto _ : state) {
    if (quantised) {
      detail::quantised_sort_order(x, range, order, scratch);
    } else {
      detail::radix_sort_order(x, order, scratch);
    }
    benchmark::DoNotOptimize(order.data());
  }
}
BENCHMARK_CAPTURE(bench_sort, quantised, true);
BENCHMARK_CAPTURE(bench_sort, radix, false);
// A short clip's series (150 frames, a Bandai take at 30 fps): the
// quantised sort's one-pass 8-bit form (detail::kOnePassSortLength).
BENCHMARK_CAPTURE(bench_sort, quantised_150, true, 150);

void bench_inversions(benchmark::State& state, bool bitset) {
  std::vector<int> permutation(kSamples);
  std::iota(permutation.begin(), permutation.end(), 0);
  std::mt19937 rng(6);
  std::shuffle(permutation.begin(), permutation.end(), rng);
  std::vector<double> values(kSamples);
  std::vector<double> scratch(kSamples);
  for (auto _ : state) {
    if (bitset) {
      benchmark::DoNotOptimize(detail::count_permutation_inversions(permutation));
    } else {
      std::copy(permutation.begin(), permutation.end(), values.begin());
      benchmark::DoNotOptimize(detail::merge_sort_count_inversions(values, scratch));
    }
  }
}
BENCHMARK_CAPTURE(bench_inversions, bitset, true);
BENCHMARK_CAPTURE(bench_inversions, merge_sort, false);

Motion random_walk_motion(unsigned seed) {
  std::vector<JointDesc> joints(kJoints);
  for (int j = 0; j < kJoints; ++j) {
    joints[j].name = "j" + std::to_string(j);
    joints[j].parent = j - 1;
  }
  auto skeleton = std::make_shared<const Skeleton>(std::move(joints), "bench");
  Motion motion(skeleton, 120.0, kSamples, true);
  std::mt19937 rng(seed);
  std::normal_distribution<double> step(0.0, 1.0);
  for (int j = 0; j < kJoints; ++j) {
    EulerAngles angles;
    for (int f = 0; f < kSamples; ++f) {
      for (int k = 0; k < 3; ++k) angles.xyz_deg[k] += step(rng);
      motion.set_euler(f, j, angles);
    }
  }
  return motion;
}

void bench_pair_series(benchmark::State& state, Parameterisation p) {
  const Motion a = random_walk_motion(4);
  const Motion b = random_walk_motion(5);
  std::vector<int> joints(kJoints);
  for (int j = 0; j < kJoints; ++j) joints[j] = j;
  Eigen::MatrixXd out_a;
  Eigen::MatrixXd out_b;
  for (auto _ : state) {
    extract_pair_series(a, joints, b, joints, p, out_a, out_b);
    benchmark::DoNotOptimize(out_a.data());
    benchmark::DoNotOptimize(out_b.data());
  }
}
BENCHMARK_CAPTURE(bench_pair_series, euler, Parameterisation::kEuler);
BENCHMARK_CAPTURE(bench_pair_series, quaternion, Parameterisation::kQuaternion);
BENCHMARK_CAPTURE(bench_pair_series, matrix, Parameterisation::kMatrix);
BENCHMARK_CAPTURE(bench_pair_series, displacement, Parameterisation::kDisplacement);
BENCHMARK_CAPTURE(bench_pair_series, logmap, Parameterisation::kLogmap);

// All 15 correlation metrics of one pair: every parameterisation, every
// method, every joint-axis series.
void bench_fifteen_metrics(benchmark::State& state) {
  const Motion a = random_walk_motion(4);
  const Motion b = random_walk_motion(5);
  std::vector<int> joints(kJoints);
  for (int j = 0; j < kJoints; ++j) joints[j] = j;
  Eigen::MatrixXd out_a;
  Eigen::MatrixXd out_b;
  CorrelationWorkspace workspace;
  for (auto _ : state) {
    double total = 0.0;
    for (Parameterisation p : kAllParameterisations) {
      extract_pair_series(a, joints, b, joints, p, out_a, out_b);
      for (CorrelationMethod method : kAllCorrelationMethods) {
        for (Eigen::Index c = 0; c < out_a.cols(); ++c) {
          const std::span<const double> sa(out_a.col(c).data(),
                                           static_cast<std::size_t>(out_a.rows()));
          const std::span<const double> sb(out_b.col(c).data(),
                                           static_cast<std::size_t>(out_b.rows()));
          total += series_score(method, sa, sb, workspace);
        }
      }
    }
    benchmark::DoNotOptimize(total);
  }
  state.SetLabel("15 metrics, 8 joints, 1000 frames");
}
BENCHMARK(bench_fifteen_metrics)->Unit(benchmark::kMillisecond);

// One parameterisation's series of the pair, scored with one method.
void bench_scores(benchmark::State& state, Parameterisation p, CorrelationMethod method) {
  const Motion a = random_walk_motion(4);
  const Motion b = random_walk_motion(5);
  std::vector<int> joints(kJoints);
  for (int j = 0; j < kJoints; ++j) joints[j] = j;
  Eigen::MatrixXd out_a;
  Eigen::MatrixXd out_b;
  CorrelationWorkspace workspace;
  extract_pair_series(a, joints, b, joints, p, out_a, out_b);
  for (auto _ : state) {
    double total = 0.0;
    for (Eigen::Index c = 0; c < out_a.cols(); ++c) {
      const std::span<const double> sa(out_a.col(c).data(), static_cast<std::size_t>(out_a.rows()));
      const std::span<const double> sb(out_b.col(c).data(), static_cast<std::size_t>(out_b.rows()));
      total += series_score(method, sa, sb, workspace);
    }
    benchmark::DoNotOptimize(total);
  }
}
BENCHMARK_CAPTURE(bench_scores, euler_kendall, Parameterisation::kEuler,
                  CorrelationMethod::kKendall);
BENCHMARK_CAPTURE(bench_scores, matrix_kendall, Parameterisation::kMatrix,
                  CorrelationMethod::kKendall);
BENCHMARK_CAPTURE(bench_scores, matrix_spearman, Parameterisation::kMatrix,
                  CorrelationMethod::kSpearman);
BENCHMARK_CAPTURE(bench_scores, matrix_pearson, Parameterisation::kMatrix,
                  CorrelationMethod::kPearson);

}  // namespace
}  // namespace motionsim

BENCHMARK_MAIN();
