// Per-frame time of each of the 19 metrics, single-threaded, as in Tables 2
// and 3 of the paper: on a real take pair (Walk_01 resampled by UTW onto
// Walk_02's length) when the data set and the FBX loader are there, on a
// synthetic pair built here otherwise (the run says which). Each iteration
// scores one metric from the raw clips with a fresh PairScorer, so the
// parameterisation / forward kinematics cost is counted as in the paper.
//
// Counter us_per_frame: thread CPU microseconds per frame (the console prints
// counters with SI prefixes, e.g. 412m = 0.412 us; --benchmark_format=json
// gives the plain number).
// BM_AllMetrics scores all 19 metrics of one 1,000-frame pair with one
// PairScorer (intermediates shared), the cost of `motionsim compare --all`
// after loading; target < 20 ms.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>

#include "motionsim/core/error.h"
#include "motionsim/io/load.h"
#include "motionsim/metrics/pair_scorer.h"
#include "motionsim/metrics/timing.h"
#include "motionsim/warp/uniform_time_warp.h"

namespace motionsim {
namespace {

// The paper's nine joints under Vicon names, Y up, offsets in cm.
std::shared_ptr<const Skeleton> synthetic_rig() {
  const auto joint = [](const char* name, int parent, Eigen::Vector3d offset) {
    JointDesc desc;
    desc.name = name;
    desc.parent = parent;
    desc.rest_offset = offset;
    return desc;
  };
  return std::make_shared<const Skeleton>(
      std::vector<JointDesc>{
          joint("Hips", -1, {0, 90, 0}), joint("LeftUpLeg", 0, {9.6, -5, 0}),
          joint("LeftLeg", 1, {0, -42, 0}), joint("RightUpLeg", 0, {-9.6, -5, 0}),
          joint("RightLeg", 3, {0, -42, 0}), joint("Spine", 0, {0, 20, 0}),
          joint("LeftArm", 5, {17, 25, 0}), joint("LeftForeArm", 6, {27, 0, 0}),
          joint("RightArm", 5, {-17, 25, 0}), joint("RightForeArm", 8, {-27, 0, 0})},
      "synthetic");
}

Motion synthetic_clip(int frames, double phase) {
  Motion motion(synthetic_rig(), 120.0, frames, true);
  for (int f = 0; f < frames; ++f) {
    const double t = f / 120.0;
    for (int j = 0; j < motion.joint_count(); ++j) {
      EulerAngles angles;
      angles.xyz_deg =
          Eigen::Vector3d(30 * std::sin(6.0 * t + phase + j), 10 * std::sin(8.0 * t + 2 * j),
                          8 * std::cos(5.0 * t + phase - j));
      motion.set_euler(f, j, angles);
    }
    motion.translation(f, 0) =
        Eigen::Vector3d(3 * std::sin(2 * t), 90 + 2 * std::sin(9 * t), 140 * t);
  }
  return motion;
}

struct Pair {
  Motion a, b;
  JointPairing joints;
  std::string source;
};

Pair make_pair(Motion a, Motion b, std::string source) {
  JointPairing joints = pair_joints(a.skeleton(), b.skeleton(), JointSelection{"paper"});
  return Pair{std::move(a), std::move(b), std::move(joints), std::move(source)};
}

// Walk_01 and Walk_02 brought to a common length (or to `frames` when > 0),
// or a synthetic pair when they cannot be loaded.
Pair load_pair(int frames) {
  const std::filesystem::path dir = std::filesystem::path(MOTIONSIM_SOURCE_DIR).parent_path() /
                                    "shared" / "data" / "bcu-mocap" / "fbx";
  try {
    Motion a = load_motion((dir / "Walk_01.fbx").string());
    Motion b = load_motion((dir / "Walk_02.fbx").string());
    const int n = frames > 0 ? frames : b.frame_count();
    Motion a_n = resample_uniform(a, n);
    Motion b_n = b.frame_count() == n ? std::move(b) : resample_uniform(b, n);
    return make_pair(std::move(a_n), std::move(b_n),
                     "Walk_01 (UTW) vs Walk_02, " + std::to_string(n) + " frames");
  } catch (const Error& e) {
    const int n = frames > 0 ? frames : 1000;
    std::fprintf(stderr, "metrics_bench: real data unavailable (%s); using a synthetic pair\n",
                 e.what());
    return make_pair(synthetic_clip(n, 0.0), synthetic_clip(n, 0.8),
                     "synthetic pair, " + std::to_string(n) + " frames");
  }
}

const Pair& real_pair() {
  static const Pair pair = load_pair(0);
  return pair;
}

const Pair& thousand_frame_pair() {
  static const Pair pair = load_pair(1000);
  return pair;
}

// CPU time of this thread in microseconds: the machine may be shared, and
// the paper's figures are single-threaded compute times.
double thread_cpu_us() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return now.tv_sec * 1e6 + now.tv_nsec * 1e-3;
}

void BM_Metric(benchmark::State& state, Metric metric) {
  const Pair& pair = real_pair();
  state.SetLabel(pair.source);
  const double start_us = thread_cpu_us();
  for (auto _ : state) {
    PairScorer scorer(pair.a, pair.b, pair.joints);
    benchmark::DoNotOptimize(scorer.score(metric).score);
  }
  const double elapsed_us = thread_cpu_us() - start_us;
  state.counters["us_per_frame"] =
      elapsed_us / (static_cast<double>(state.iterations()) * pair.b.frame_count());
  state.counters["paper_us_per_frame"] = paper_us_per_frame(metric);
}

void BM_AllMetrics(benchmark::State& state) {
  const Pair& pair = thousand_frame_pair();
  state.SetLabel(pair.source);
  for (auto _ : state) {
    PairScorer scorer(pair.a, pair.b, pair.joints);
    for (const Metric& metric : Metric::all()) benchmark::DoNotOptimize(scorer.score(metric).score);
  }
  state.SetItemsProcessed(state.iterations() * 19);
}

int register_benchmarks() {
  for (const Metric& metric : Metric::all()) {
    benchmark::RegisterBenchmark(("BM_Metric/" + metric.name()).c_str(), BM_Metric, metric)
        ->Unit(benchmark::kMicrosecond);
  }
  benchmark::RegisterBenchmark("BM_AllMetrics/1000_frames", BM_AllMetrics)
      ->Unit(benchmark::kMillisecond);
  return 0;
}

const int kRegistered = register_benchmarks();

}  // namespace
}  // namespace motionsim

BENCHMARK_MAIN();
