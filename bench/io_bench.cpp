// Loading the paper's 48 FBX takes (../shared/data/bcu-mocap/fbx).
//
//   motionsim_io_bench --benchmark_repetitions=1
//
// BM_LoadFbxTake/<file>: read_fbx_file on one take (file read, record walk,
// zlib arrays, object graph, curves, node transforms, Motion), one per take:
// the figure is the median over the 48. BM_LoadAllTakesParallel:
// all 48 through load_motion in a oneTBB parallel_for, as evaluate loads.
// Without the data the program registers nothing and says so.

#include <benchmark/benchmark.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "motionsim/io/fbx.h"
#include "motionsim/io/load.h"

namespace {

namespace fs = std::filesystem;

std::vector<std::string> take_files() {
  const fs::path dir =
      fs::path(MOTIONSIM_SOURCE_DIR).parent_path() / "shared" / "data" / "bcu-mocap" / "fbx";
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".fbx") out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

void load_one(benchmark::State& state, const std::string& path) {
  int frames = 0;
  for (auto _ : state) {
    const motionsim::Motion motion = motionsim::read_fbx_file(path);
    frames = motion.frame_count();
    benchmark::DoNotOptimize(motion.all_rotations().data());
  }
  state.counters["frames"] = frames;
}

void load_all_parallel(benchmark::State& state, const std::vector<std::string>& files) {
  for (auto _ : state) {
    std::vector<int> frames(files.size());
    tbb::parallel_for(std::size_t{0}, files.size(), [&](std::size_t i) {
      frames[i] = motionsim::load_motion(files[i]).frame_count();
    });
    benchmark::DoNotOptimize(frames.data());
  }
  state.counters["takes"] = static_cast<double>(files.size());
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> files = take_files();
  if (files.empty())
    std::fprintf(stderr, "io_bench: ../shared/data/bcu-mocap/fbx not found; nothing to measure\n");
  for (const std::string& file : files) {
    benchmark::RegisterBenchmark(("BM_LoadFbxTake/" + fs::path(file).filename().string()).c_str(),
                                 [file](benchmark::State& state) { load_one(state, file); })
        ->Unit(benchmark::kMillisecond);
  }
  if (!files.empty()) {
    benchmark::RegisterBenchmark(
        "BM_LoadAllTakesParallel",
        [files](benchmark::State& state) { load_all_parallel(state, files); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
