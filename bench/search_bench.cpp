// Library search at scale (issue 11, item 6), on synthetic takes generated in
// memory (motionsim's own generator, the paper's eight joints, 120 fps):
//  - clip mode: 10,000 clips of 300 frames, exact top-10 with --band 0.1,
//    pruned vs the brute-force scan of the same library (results compared);
//  - growth with library size (1k, 10k, 100k clips) and query length;
//  - subsequence mode: a one-hour recording (432,000 frames) and a 240-frame
//    query; brute force on a 10-minute recording (results compared).
// Each benchmark reports its results' agreement as a counter (identical = 1).
//
// Run: build/bench/motionsim_search_bench --benchmark_filter=... (release).

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "motionsim/search/search.h"
#include "motionsim/search/search_summaries.h"
#include "motionsim/synth/synthetic_dataset.h"

namespace {

using namespace motionsim;

// Distinct takes of every movement, several takes each, as many seeds as
// needed, appended one after another to `pool` (`frames` frames each).
void append_takes(ClipFeatures& pool, int count, int frames, std::uint64_t first_seed) {
  SynthOptions options;
  options.movements = kMaxSyntheticMovements;
  options.takes = 99;
  options.frames = frames;
  options.variation.length_jitter = 0.0;  // every take exactly `frames` long
  for (int t = 0; t < count; ++t) {
    options.seed = first_seed + static_cast<std::uint64_t>(t / (options.movements * options.takes));
    const int within = t % (options.movements * options.takes);
    const SynthTake take = generate_synthetic_take(options, within % options.movements,
                                                   1 + within / options.movements);
    const ClipFeatures f = extract_clip_features(take.motion, "/bench/take.bvh");
    if (pool.rig_joint_names.empty()) {
      pool = f;
      pool.euler_deg.clear();  // not read by distance search
      continue;
    }
    pool.rotations.insert(pool.rotations.end(), f.rotations.begin(), f.rotations.end());
    pool.positions.insert(pool.positions.end(), f.positions.begin(), f.positions.end());
    pool.frame_count += f.frame_count;
  }
}

// A library as an index holds it: clip views into one pool of frames, and
// the stored summaries the angular search reads.
struct Library {
  ClipFeatures pool;
  std::vector<std::string> names;
  std::vector<ClipView> views;
  std::vector<std::vector<NamedArray>> arrays;
  std::vector<ClipSummaries> summaries;
  SearchLibrary searched() const { return SearchLibrary(views, summaries); }
};

ClipView window(const ClipFeatures& pool, int first, int frames, std::string_view name) {
  ClipView v = pool.view();
  const std::size_t joints = static_cast<std::size_t>(pool.joint_count());
  v.name = name;
  v.frame_count = frames;
  v.rotations = v.rotations.subspan(joints * 4 * first, joints * 4 * frames);
  v.positions = v.positions.subspan(joints * 3 * first, joints * 3 * frames);
  v.euler_deg = {};
  return v;
}

// Up to 10,000 clips: distinct takes of 300 frames. 100,000: windows of 300
// frames at a stride of 30 over the same 10,000 takes (memory for 100,000
// separate clips would be 13 GB).
const Library& library_of(int count) {
  static std::map<int, std::unique_ptr<Library>> cache;
  auto& slot = cache[count];
  if (slot) return *slot;
  slot = std::make_unique<Library>();
  Library& lib = *slot;
  constexpr int kFrames = 300;
  const int takes = std::min(count, 10000);
  append_takes(lib.pool, takes, kFrames, 1000);
  const int stride = count <= 10000 ? kFrames : (takes - 1) * kFrames / (count - 1);
  for (int c = 0; c < count; ++c) lib.names.push_back("clip" + std::to_string(c));
  for (int c = 0; c < count; ++c) {
    lib.views.push_back(window(lib.pool, c * stride, kFrames, lib.names[c]));
    std::vector<NamedArray> arrays = search_summaries(lib.views.back());
    // Keep what the angular search reads.
    std::erase_if(arrays,
                  [](const NamedArray& a) { return a.name.find("rot_") == std::string::npos; });
    lib.arrays.push_back(std::move(arrays));
  }
  for (const std::vector<NamedArray>& arrays : lib.arrays)
    lib.summaries.push_back(clip_summaries(arrays));
  return lib;
}

// A query that is not in the library: another seed's take of a movement.
ClipFeatures query_of(int frames, int movement = 3) {
  SynthOptions options;
  options.movements = movement + 1;
  options.takes = 1;
  options.frames = frames;
  options.seed = 424242;
  options.variation.length_jitter = 0.0;
  const std::vector<SynthTake> takes = generate_synthetic_takes(options);
  return extract_clip_features(takes[movement].motion, "/bench/query.bvh");
}

bool same(const SearchResult& a, const SearchResult& b) {
  if (a.matches.size() != b.matches.size()) return false;
  for (std::size_t r = 0; r < a.matches.size(); ++r) {
    if (a.matches[r].clip != b.matches[r].clip || a.matches[r].distance != b.matches[r].distance ||
        a.matches[r].start_frame != b.matches[r].start_frame ||
        a.matches[r].end_frame != b.matches[r].end_frame) {
      return false;
    }
  }
  return true;
}

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// CPU seconds of the whole process (all threads), for runs on a shared machine.
double process_cpu_s() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
         1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

void report(benchmark::State& state, const SearchResult& result) {
  state.counters["dtw_computed"] = static_cast<double>(result.stats.dtw_computed);
  for (const PrunedCount& p : result.stats.pruned)
    state.counters["pruned_" + p.bound] = static_cast<double>(p.count);
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

// Clip mode, pruned. Args: library size, query length.
void BM_ClipSearch(benchmark::State& state) {
  const Library& lib = library_of(static_cast<int>(state.range(0)));
  const ClipFeatures query = query_of(static_cast<int>(state.range(1)));
  SearchOptions options;
  options.k = 10;
  options.band = 0.1;
  SearchResult result;
  const double cpu0 = process_cpu_s();
  for (auto _ : state) {
    result = search_library(query.view(), lib.searched(), options);
    benchmark::DoNotOptimize(result.matches.data());
  }
  state.counters["process_cpu_s"] = (process_cpu_s() - cpu0) / state.iterations();
  report(state, result);
}
BENCHMARK(BM_ClipSearch)
    ->Args({1000, 300})
    ->Args({10000, 300})
    ->Args({100000, 300})
    ->Args({10000, 150})
    ->Args({10000, 600})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The same search, pruned and brute force in one run, results compared.
void BM_ClipSearchVsBruteForce(benchmark::State& state) {
  const Library& lib = library_of(static_cast<int>(state.range(0)));
  const ClipFeatures query = query_of(300);
  SearchOptions options;
  options.k = 10;
  options.band = 0.1;
  double pruned_s = 0.0, brute_s = 0.0, pruned_cpu = 0.0, brute_cpu = 0.0;
  bool identical = true;
  for (auto _ : state) {
    options.prune = true;
    double cpu = process_cpu_s();
    const SearchResult pruned = search_library(query.view(), lib.searched(), options);
    pruned_cpu += process_cpu_s() - cpu;
    options.prune = false;
    cpu = process_cpu_s();
    const SearchResult brute = search_library(query.view(), lib.searched(), options);
    brute_cpu += process_cpu_s() - cpu;
    pruned_s += pruned.stats.seconds;
    brute_s += brute.stats.seconds;
    identical = identical && same(pruned, brute);
  }
  state.counters["pruned_cpu_s"] = pruned_cpu / state.iterations();
  state.counters["brute_cpu_s"] = brute_cpu / state.iterations();
  state.counters["cpu_speedup"] = brute_cpu / pruned_cpu;
  state.counters["pruned_s"] = pruned_s / state.iterations();
  state.counters["brute_s"] = brute_s / state.iterations();
  state.counters["speedup"] = brute_s / pruned_s;
  state.counters["identical"] = identical ? 1 : 0;
}
BENCHMARK(BM_ClipSearchVsBruteForce)
    ->Arg(10000)
    ->Iterations(3)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

// A long recording: takes of every movement one after another.
ClipFeatures recording(int frames) {
  ClipFeatures out;
  append_takes(out, (frames + 299) / 300, 300, 7000);
  const std::size_t joints = static_cast<std::size_t>(out.joint_count());
  out.name = "recording";
  out.frame_count = frames;
  out.rotations.resize(joints * frames * 4);
  out.positions.resize(joints * frames * 3);
  return out;
}

ClipFeatures cut(const ClipFeatures& clip, int first, int frames) {
  ClipFeatures out = clip;
  out.rotations.clear();
  out.positions.clear();
  const std::size_t joints = static_cast<std::size_t>(clip.joint_count());
  out.frame_count = frames;
  out.rotations.assign(clip.rotations.begin() + joints * 4 * first,
                       clip.rotations.begin() + joints * 4 * (first + frames));
  out.positions.assign(clip.positions.begin() + joints * 3 * first,
                       clip.positions.begin() + joints * 3 * (first + frames));
  out.euler_deg.clear();
  return out;
}

// Subsequence search. Arg: recording length in frames. The query: 240
// frames of a take not in the recording.
void BM_SubsequenceSearch(benchmark::State& state) {
  const ClipFeatures long_take = recording(static_cast<int>(state.range(0)));
  const ClipFeatures query = cut(query_of(300), 30, 240);
  SearchOptions options;
  options.mode = SearchMode::kSubsequence;
  options.k = 10;
  const ClipView library[] = {long_take.view()};
  SearchResult result;
  const double cpu0 = process_cpu_s();
  for (auto _ : state) {
    result = search_library(query.view(), library, options);
    benchmark::DoNotOptimize(result.matches.data());
  }
  state.counters["process_cpu_s"] = (process_cpu_s() - cpu0) / state.iterations();
  state.counters["search_s"] = result.stats.seconds;
  state.counters["cells_pruned_fraction"] = static_cast<double>(result.stats.cells_pruned) /
                                            (result.stats.cells + result.stats.cells_pruned);
  report(state, result);
}
BENCHMARK(BM_SubsequenceSearch)
    ->Arg(72000)
    ->Arg(432000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_SubsequenceVsBruteForce(benchmark::State& state) {
  const ClipFeatures long_take = recording(static_cast<int>(state.range(0)));
  const ClipFeatures query = cut(query_of(300), 30, 240);
  // The recording cut into 1-minute clips: a library where the threshold prunes.
  std::vector<ClipFeatures> minutes;
  for (int first = 0; first + 7200 <= long_take.frame_count; first += 7200)
    minutes.push_back(cut(long_take, first, 7200));
  std::vector<ClipView> library;
  for (const ClipFeatures& m : minutes) library.push_back(m.view());
  SearchOptions options;
  options.mode = SearchMode::kSubsequence;
  options.k = 10;
  bool identical = true;
  double pruned_s = 0.0, brute_s = 0.0;
  // The whole 10-minute recording as one clip, too.
  const ClipView whole[] = {long_take.view()};
  for (auto _ : state) {
    options.prune = true;
    const SearchResult pruned_whole = search_library(query.view(), whole, options);
    options.prune = false;
    const SearchResult brute_whole = search_library(query.view(), whole, options);
    identical = identical && same(pruned_whole, brute_whole);
    options.prune = true;
    const SearchResult pruned = search_library(query.view(), library, options);
    options.prune = false;
    const SearchResult brute = search_library(query.view(), library, options);
    pruned_s += pruned.stats.seconds;
    brute_s += brute.stats.seconds;
    identical = identical && same(pruned, brute);
    state.counters["cells_pruned_fraction"] = static_cast<double>(pruned.stats.cells_pruned) /
                                              (pruned.stats.cells + pruned.stats.cells_pruned);
  }
  state.counters["pruned_s"] = pruned_s / state.iterations();
  state.counters["brute_s"] = brute_s / state.iterations();
  state.counters["identical"] = identical ? 1 : 0;
}
BENCHMARK(BM_SubsequenceVsBruteForce)
    ->Arg(72000)
    ->Iterations(2)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
