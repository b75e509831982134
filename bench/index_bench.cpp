// Library index speed and size (issue 11): building from BVH files, and
// opening and verifying libraries of 1k, 10k and 100k clips.
//
// BM_IndexBuild: `build_index` over a folder of BVH takes, wall time, all
// cores (the tbb default) and one core; counter clips_per_s. The folder is
// MOTIONSIM_INDEX_BENCH_DIR when set (read recursively; e.g. 10,000 takes of
// `motionsim synth`), otherwise 256 synthetic takes of about 300 frames
// written once to a temporary folder.
//
// BM_IndexOpen/N and BM_IndexVerify/N: a library of N copies of one
// 300-frame, 8-joint clip (distinct names and paths), written through
// IndexWriter once per N to a temporary folder, with auxiliary arrays the
// size of the search engine's; counters: file bytes and bytes per clip. N = 100,000 (a 19 GB file)
// only with MOTIONSIM_INDEX_BENCH_100K=1.

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <string>

#include "motionsim/search/clip_features.h"
#include "motionsim/search/index_build.h"
#include "motionsim/search/index_writer.h"
#include "motionsim/search/motion_index.h"
#include "motionsim/synth/synthetic_dataset.h"
#include "search/index_hash.h"

#if MOTIONSIM_BENCH_HAS_ZLIB
#include <zlib.h>
#endif

namespace {

namespace fs = std::filesystem;
using namespace motionsim;

// A temporary folder removed at exit.
class ScratchDir {
 public:
  ScratchDir() {
    std::random_device device;
    path_ = fs::temp_directory_path() / ("motionsim-index-bench-" + std::to_string(device()));
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

ScratchDir& scratch() {
  static ScratchDir dir;
  return dir;
}

std::string bvh_folder() {
  if (const char* dir = std::getenv("MOTIONSIM_INDEX_BENCH_DIR"); dir != nullptr && *dir != '\0')
    return dir;
  static const std::string generated = [] {
    SynthOptions options;
    options.movements = 8;
    options.takes = 32;
    options.frames = 300;
    const std::string out = (scratch().path() / "takes").string();
    write_synthetic_dataset(options, out);
    return out;
  }();
  return generated;
}

void BM_IndexBuild(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  std::optional<tbb::global_control> limit;
  if (threads > 0)
    limit.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const std::string folder = bvh_folder();
  const std::string output = (scratch().path() / "build.msidx").string();
  IndexBuildOptions options;
  options.recursive = true;
  std::size_t clips = 0;
  std::uint64_t bytes = 0;
  for (auto _ : state) {
    const IndexBuildReport report = build_index({folder}, output, options);
    clips = report.clip_count;
    bytes = report.bytes;
    state.PauseTiming();
    fs::remove(output);
    state.ResumeTiming();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * clips));
  state.counters["clips"] = static_cast<double>(clips);
  state.counters["clips_per_s"] =
      benchmark::Counter(static_cast<double>(clips), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["index_MB"] = static_cast<double>(bytes) / 1e6;
}
// 0: all cores (tbb's default), 1: one.
BENCHMARK(BM_IndexBuild)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

// One 300-frame clip of the synthetic walk, 8 paper joints.
const ClipFeatures& bench_clip() {
  static const ClipFeatures clip = [] {
    SynthOptions options;
    options.movements = 1;
    options.takes = 1;
    options.frames = 300;
    options.variation = SynthVariation::none();
    const SynthTake take = generate_synthetic_take(options, 0, 1);
    return extract_clip_features(take.motion, "/bench/Walk_01.bvh");
  }();
  return clip;
}

// The library of `clips` clips, written once.
const std::string& library_of(std::int64_t clips) {
  static std::map<std::int64_t, std::string> written;
  auto found = written.find(clips);
  if (found != written.end()) return found->second;
  const std::string path =
      (scratch().path() / ("lib-" + std::to_string(clips) + ".msidx")).string();
  const ClipFeatures& clip = bench_clip();
  // Auxiliary arrays the size of the search engine's (search_summaries,
  // "search.v1"): two whole-clip boxes as summaries (8 J + 6 J values) and
  // two 16-frame segment box arrays beside the features (19 x 8 J, 19 x 6 J).
  const std::size_t joints = static_cast<std::size_t>(clip.joint_count());
  const std::size_t segments = static_cast<std::size_t>((clip.frame_count + 15) / 16);
  const std::vector<NamedArray> arrays = {
      {"bench.rot_box", std::vector<double>(8 * joints, 0.5), true},
      {"bench.pos_box", std::vector<double>(6 * joints, 1.5), true},
      {"bench.rot_seg", std::vector<double>(segments * 8 * joints, 0.25), false},
      {"bench.pos_seg", std::vector<double>(segments * 6 * joints, 2.5), false},
  };
  IndexWriter writer(path, {});
  std::string name;
  std::string source;
  for (std::int64_t i = 0; i < clips; ++i) {
    name = "Clip_" + std::to_string(i);
    source = "/bench/library/" + name + ".bvh";
    ClipView view = clip.view();
    view.name = name;
    view.source_path = source;
    writer.add(view, arrays);
  }
  writer.commit();
  return written.emplace(clips, path).first->second;
}

bool skip_100k(benchmark::State& state) {
  const char* enabled = std::getenv("MOTIONSIM_INDEX_BENCH_100K");
  if (state.range(0) >= 100000 && (enabled == nullptr || std::string(enabled) != "1")) {
    state.SkipWithError("100,000 clips write a 19 GB file: set MOTIONSIM_INDEX_BENCH_100K=1");
    return true;
  }
  return false;
}

void BM_IndexOpen(benchmark::State& state) {
  if (skip_100k(state)) return;
  const std::string& path = library_of(state.range(0));
  std::uint64_t bytes = 0;
  for (auto _ : state) {
    const MotionIndex index = MotionIndex::open(path);
    bytes = index.file_size();
    benchmark::DoNotOptimize(index.clip_count());
  }
  state.counters["file_MB"] = static_cast<double>(bytes) / 1e6;
  state.counters["bytes_per_clip"] =
      static_cast<double>(bytes) / static_cast<double>(state.range(0));
}
BENCHMARK(BM_IndexOpen)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

// Verifying one clip's data (the cost a search pays once per clip it reads).
void BM_IndexVerifyClip(benchmark::State& state) {
  const std::string& path = library_of(1000);
  std::size_t i = 0;
  std::optional<MotionIndex> index;
  for (auto _ : state) {
    if (i % 1000 == 0) {
      state.PauseTiming();
      index.emplace(MotionIndex::open(path));  // fresh: every clip unverified
      state.ResumeTiming();
    }
    index->verify_clip(i % 1000);
    ++i;
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * 192000);
}
BENCHMARK(BM_IndexVerifyClip)->Unit(benchmark::kMicrosecond);

// verify(): every clip, in parallel (what `index info --verify` does).
void BM_IndexVerifyAll(benchmark::State& state) {
  if (skip_100k(state)) return;
  const std::string& path = library_of(state.range(0));
  for (auto _ : state) {
    const MotionIndex index = MotionIndex::open(path);
    index.verify();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_IndexVerifyAll)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();

// The checksum alone on one clip block's worth of bytes (192,000: 300
// frames x 8 joints x 10 doubles), in memory: XXH64 as the format uses, and
// zlib's crc32 for comparison.
std::vector<unsigned char> clip_sized_bytes() {
  std::vector<unsigned char> bytes(192000);
  for (std::size_t i = 0; i < bytes.size(); ++i)
    bytes[i] = static_cast<unsigned char>(i * 2654435761u >> 13);
  return bytes;
}

void BM_ChecksumXxh64(benchmark::State& state) {
  const std::vector<unsigned char> bytes = clip_sized_bytes();
  for (auto _ : state) benchmark::DoNotOptimize(detail::xxhash64(bytes.data(), bytes.size()));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
}
BENCHMARK(BM_ChecksumXxh64)->Unit(benchmark::kMicrosecond);

#if MOTIONSIM_BENCH_HAS_ZLIB
void BM_ChecksumCrc32(benchmark::State& state) {
  const std::vector<unsigned char> bytes = clip_sized_bytes();
  for (auto _ : state)
    benchmark::DoNotOptimize(crc32(0L, bytes.data(), static_cast<uInt>(bytes.size())));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
}
BENCHMARK(BM_ChecksumCrc32)->Unit(benchmark::kMicrosecond);
#endif

}  // namespace

BENCHMARK_MAIN();
