// DTW speed: two 1,000-frame clips with the paper's eight-joint angular cost
// (cost matrix, accumulation and path, single thread), and the growth from
// 500 to 8,000 frames. Compare with bench/dtw_numpy.py for the NumPy
// toolkit-style implementation.

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/warp/dynamic_time_warp.h"
#include "motionsim/warp/uniform_time_warp.h"
#include "warp/dtw_band.h"
#include "warp/dtw_cost.h"
#include "warp/dtw_guide.h"
#include "warp/dtw_kernel.h"

namespace {

using motionsim::JointDesc;
using motionsim::JointPairing;
using motionsim::Motion;

// Root plus the paper's eight measured joints, hanging off the root.
std::shared_ptr<const motionsim::Skeleton> paper_skeleton() {
  std::vector<JointDesc> descs(9);
  const char* names[] = {"Hips",     "LeftArm",      "LeftForeArm", "LeftUpLeg", "LeftLeg",
                         "RightArm", "RightForeArm", "RightUpLeg",  "RightLeg"};
  for (int j = 0; j < 9; ++j) {
    descs[j].name = names[j];
    descs[j].parent = j == 0 ? -1 : 0;
    descs[j].rest_offset = Eigen::Vector3d(j, 10, 0);
  }
  return std::make_shared<const motionsim::Skeleton>(std::move(descs), "bench");
}

// Smooth joint rotations; `phase` shifts the clip so two clips differ
// (`speed` scales the frequencies: 1 for the clips compared below, others
// for an unrelated clip).
Motion wavy(int frames, double phase, double speed = 1.0) {
  Motion m(paper_skeleton(), 120.0, frames, false);
  for (int f = 0; f < frames; ++f) {
    const double s = static_cast<double>(f) / (frames - 1);
    for (int j = 1; j < 9; ++j) {
      const Eigen::Vector3d axis =
          Eigen::Vector3d(1.0 + j, 0.5 * j - 1.0, 2.0 - 0.3 * j).normalized();
      const double angle =
          std::sin(speed * 6.0 * s + phase + j) + 0.5 * std::sin(speed * 17.0 * s * s + j);
      m.rotation(f, j) = Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis));
    }
  }
  return m;
}

JointPairing paper_pairing() {
  JointPairing p;
  for (int j = 1; j < 9; ++j) {
    p.names.push_back(std::to_string(j));
    p.a.push_back(j);
    p.b.push_back(j);
  }
  return p;
}

// `computed`: the share of the band's cells the kernel actually computed
// (below 1 when cells above the bound -- the cost of the diagonal or of the
// coarse guide path -- were pruned; a little above 1 without pruning, from
// the skewed strips' ends), not counting the coarse DTW (1/16 of the cells).
void set_counters(benchmark::State& state, const motionsim::DtwResult& r, const Motion& a,
                  const Motion& b, const motionsim::DtwOptions& options, bool prune = true) {
  state.counters["cells/s"] = benchmark::Counter(static_cast<double>(r.stored_cells),
                                                 benchmark::Counter::kIsIterationInvariantRate);
  // What the run holds besides the inputs: two bits per stored cell for
  // backtracking, plus O(n) rows.
  state.counters["stored_MiB"] = static_cast<double>(r.stored_bytes) / (1024.0 * 1024.0);
  state.counters["path_len"] = static_cast<double>(r.path.size());
  state.counters["total_cost"] = r.total_cost;
  const motionsim::detail::DtwBand band = motionsim::detail::make_dtw_band(
      a.frame_count(), b.frame_count(), options.band, options.max_cells);
  const motionsim::detail::DtwCostTable table(a, b, paper_pairing(), options.cost);
  motionsim::detail::DtwRunStats stats;
  // As dynamic_time_warp runs it: with the coarse guide path.
  motionsim::detail::run_dtw(
      band, table, prune, &stats,
      motionsim::detail::dtw_guide_path(a, b, paper_pairing(), options, band));
  state.counters["computed"] =
      static_cast<double>(stats.cells_computed) / static_cast<double>(band.cells);
}

void BM_DtwAngular(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  const Motion a = wavy(frames, 0.0);
  const Motion b = wavy(frames + frames / 10, 0.4);
  const JointPairing p = paper_pairing();
  motionsim::DtwOptions options;
  options.max_cells = std::int64_t{1} << 30;
  motionsim::DtwResult r;
  for (auto _ : state) {
    r = motionsim::dynamic_time_warp(a, b, p, options);
    benchmark::DoNotOptimize(r.total_cost);
  }
  set_counters(state, r, a, b, options);
}
BENCHMARK(BM_DtwAngular)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DtwAngular)->RangeMultiplier(2)->Range(500, 8000)->Unit(benchmark::kMillisecond);

// Exactly 1000 x 1000 frames, the figure quoted in docs/dtw.md.
void BM_DtwAngularSquare(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  const Motion a = wavy(frames, 0.0);
  const Motion b = wavy(frames, 0.4);
  const JointPairing p = paper_pairing();
  motionsim::DtwResult r;
  for (auto _ : state) {
    r = motionsim::dynamic_time_warp(a, b, p);
    benchmark::DoNotOptimize(r.total_cost);
  }
  set_counters(state, r, a, b, {});
}
BENCHMARK(BM_DtwAngularSquare)->Arg(1000)->Unit(benchmark::kMillisecond);

// The same DTW with pruning off: every cell computed, the kernel's cost
// when the diagonal path's cost prunes nothing.
void BM_DtwAngularSquareNoPruning(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  const Motion a = wavy(frames, 0.0);
  const Motion b = wavy(frames, 0.4);
  const motionsim::detail::DtwBand band = motionsim::detail::make_dtw_band(
      frames, frames, std::nullopt, motionsim::DtwOptions{}.max_cells);
  motionsim::DtwResult r;
  for (auto _ : state) {
    const motionsim::detail::DtwCostTable table(a, b, paper_pairing(),
                                                motionsim::DtwCost::kAngular);
    r = motionsim::detail::run_dtw(band, table, false);
    benchmark::DoNotOptimize(r.total_cost);
  }
  set_counters(state, r, a, b, {}, false);
}
BENCHMARK(BM_DtwAngularSquareNoPruning)->Arg(1000)->Unit(benchmark::kMillisecond);

// Two unrelated clips (different tempo and phase): the diagonal path is a
// poor bound, so little is pruned.
void BM_DtwAngularUnrelated(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  const Motion a = wavy(frames, 0.0);
  const Motion b = wavy(frames, 2.0, 1.7);
  const JointPairing p = paper_pairing();
  motionsim::DtwResult r;
  for (auto _ : state) {
    r = motionsim::dynamic_time_warp(a, b, p);
    benchmark::DoNotOptimize(r.total_cost);
  }
  set_counters(state, r, a, b, {});
}
BENCHMARK(BM_DtwAngularUnrelated)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_DtwAngularBanded(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  const Motion a = wavy(frames, 0.0);
  const Motion b = wavy(frames, 0.4);
  const JointPairing p = paper_pairing();
  motionsim::DtwOptions options;
  options.band = 0.1;
  motionsim::DtwResult r;
  for (auto _ : state) {
    r = motionsim::dynamic_time_warp(a, b, p, options);
    benchmark::DoNotOptimize(r.total_cost);
  }
  set_counters(state, r, a, b, options);
}
BENCHMARK(BM_DtwAngularBanded)
    ->RangeMultiplier(2)
    ->Range(1000, 8000)
    ->Unit(benchmark::kMillisecond);

// The coarse guide path alone (every fourth frame: 1/16 of the cells), the
// part of BM_DtwAngularSquare that pays for its tighter pruning bound.
void BM_DtwGuidePath(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  const Motion a = wavy(frames, 0.0);
  const Motion b = wavy(frames, 0.4);
  const motionsim::DtwOptions options;
  const motionsim::detail::DtwBand band =
      motionsim::detail::make_dtw_band(frames, frames, std::nullopt, options.max_cells);
  for (auto _ : state) {
    const auto guide = motionsim::detail::dtw_guide_path(a, b, paper_pairing(), options, band);
    benchmark::DoNotOptimize(guide.data());
  }
}
BENCHMARK(BM_DtwGuidePath)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_DtwPosition(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  const Motion a = wavy(frames, 0.0);
  const Motion b = wavy(frames, 0.4);
  const JointPairing p = paper_pairing();
  motionsim::DtwOptions options;
  options.cost = motionsim::DtwCost::kPosition;
  motionsim::DtwResult r;
  for (auto _ : state) {
    r = motionsim::dynamic_time_warp(a, b, p, options);
    benchmark::DoNotOptimize(r.total_cost);
  }
  set_counters(state, r, a, b, options);
}
BENCHMARK(BM_DtwPosition)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_ResampleUniform(benchmark::State& state) {
  const Motion a = wavy(1000, 0.0);
  for (auto _ : state) {
    Motion r = motionsim::resample_uniform(a, 1377);
    benchmark::DoNotOptimize(r.rotation(5, 1));
  }
}
BENCHMARK(BM_ResampleUniform)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
