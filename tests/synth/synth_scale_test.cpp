// The synthetic data set at scale: the default set's bytes are unchanged,
// files do not depend on the thread count, the take generator equals
// generate_synthetic_take, 32 movements x 313 takes are 10,016 distinct
// takes, and exact-length takes differ from the others only in length.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "motionsim/core/error.h"
#include "motionsim/synth/synthetic_dataset.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

namespace fs = std::filesystem;

// FNV-1a, 64 bits.
std::uint64_t fnv1a(const void* data, std::size_t size,
                    std::uint64_t hash = 0xcbf29ce484222325ULL) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= bytes[i];
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

// Every file of a folder, sorted by name: name, NUL, content, NUL.
std::uint64_t folder_hash(const fs::path& dir, int* out_files = nullptr) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  const char nul = '\0';
  for (const std::string& name : names) {
    const std::string content = testing::read_text_file(dir / name);
    hash = fnv1a(name.data(), name.size(), hash);
    hash = fnv1a(&nul, 1, hash);
    hash = fnv1a(content.data(), content.size(), hash);
    hash = fnv1a(&nul, 1, hash);
  }
  if (out_files != nullptr) *out_files = static_cast<int>(names.size());
  return hash;
}

TEST(SynthScale, DefaultSetIsByteForByteWhatItWas) {
  // The hash of `motionsim synth --out DIR` (no other flags), glibc. Changed
  // on purpose by the similarity calibration (branch synth2: ThreeJumps,
  // WaveLow in the default set of 9, per-movement trunk posture, ThreeJumps'
  // drift; docs/synth.md "Similarity"); the previous value, 0x8cd426b4681a02fc,
  // was the calibrated generator's of main at 29a0ee1. Recalibrating the
  // default variation changes it on purpose: then update this number with the
  // new set's hash.
  testing::TempDir dir;
  write_synthetic_dataset(SynthOptions{}, dir.path().string());
  int files = 0;
  const std::uint64_t hash = folder_hash(dir.path(), &files);
  EXPECT_EQ(files, 55);  // 9 movements x 3 takes x (BVH + warp) + manifest
  EXPECT_EQ(hash, 0x32cb679892a0ef61ULL) << std::hex << hash;
}

TEST(SynthScale, FilesDoNotDependOnTheThreadCount) {
  SynthOptions options;
  options.movements = 4;
  options.takes = 5;
  options.frames = 40;
  testing::TempDir one, all;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    write_synthetic_dataset(options, one.path().string());
  }
  write_synthetic_dataset(options, all.path().string());
  EXPECT_EQ(folder_hash(one.path()), folder_hash(all.path()));
}

void expect_same_take(const SynthTake& a, const SynthTake& b) {
  EXPECT_EQ(a.file_stem(), b.file_stem());
  EXPECT_EQ(a.canonical_time_of_frame, b.canonical_time_of_frame);
  EXPECT_EQ(a.parameters.take_seed, b.parameters.take_seed);
  ASSERT_EQ(a.motion.frame_count(), b.motion.frame_count());
  for (std::size_t i = 0; i < a.motion.all_euler().size(); ++i) {
    ASSERT_EQ(a.motion.all_euler()[i].xyz_deg, b.motion.all_euler()[i].xyz_deg) << i;
    ASSERT_EQ(a.motion.all_translations()[i], b.motion.all_translations()[i]) << i;
  }
}

TEST(SynthScale, GeneratorMakesTheSameTakesAsOneByOne) {
  SynthOptions options;
  options.movements = 32;
  options.takes = 400;
  options.frames = 50;
  const SynthTakeGenerator generator(options);
  for (const auto& [m, t] :
       {std::pair{0, 1}, std::pair{7, 3}, std::pair{31, 400}, std::pair{12, 257}}) {
    expect_same_take(generator.take(m, t), generate_synthetic_take(options, m, t));
  }
  // A take is the same whatever --takes says.
  SynthOptions fewer = options;
  fewer.takes = 300;
  expect_same_take(generator.take(5, 300), generate_synthetic_take(fewer, 5, 300));
  EXPECT_THROW(generator.take(32, 1), Error);
  EXPECT_THROW(generator.take(0, 0), Error);
}

TEST(SynthScale, TenThousandDistinctTakes) {
  // 32 movements x 313 takes (the smallest length keeps this quick): every
  // take's data differs from every other's.
  SynthOptions options;
  options.movements = 32;
  options.takes = 313;
  options.frames = 10;
  const SynthTakeGenerator generator(options);
  std::set<std::uint64_t> hashes;
  std::set<std::string> names;
  for (int m = 0; m < options.movements; ++m) {
    for (int t = 1; t <= options.takes; ++t) {
      const SynthTake take = generator.take(m, t);
      const auto euler = take.motion.all_euler();
      hashes.insert(fnv1a(euler.data(), euler.size() * sizeof(EulerAngles)));
      names.insert(take.file_stem());
    }
  }
  EXPECT_EQ(hashes.size(), 10016u);
  EXPECT_EQ(names.size(), 10016u);
  EXPECT_EQ(generator.take(0, 313).file_stem(), "Walk_313");
}

TEST(SynthScale, ExactLengthChangesOnlyTheLength) {
  SynthOptions options;
  options.frames = 80;
  SynthOptions exact = options;
  exact.variation.length_jitter = 0.0;  // what --exact-length sets
  for (int m = 0; m < options.movements; ++m) {
    const SynthTake varied = generate_synthetic_take(options, m, 2);
    const SynthTake fixed = generate_synthetic_take(exact, m, 2);
    EXPECT_EQ(fixed.motion.frame_count(), 80);
    EXPECT_EQ(fixed.parameters.length_factor, 1.0);
    // Everything drawn after the length is drawn alike.
    EXPECT_EQ(fixed.parameters.time_warp_coefficients, varied.parameters.time_warp_coefficients);
    EXPECT_EQ(fixed.parameters.gamma, varied.parameters.gamma);
    EXPECT_EQ(fixed.parameters.amplitude, varied.parameters.amplitude);
    EXPECT_EQ(fixed.parameters.noise_deg, varied.parameters.noise_deg);
  }
}

TEST(SynthScale, RefusesTooManyTakes) {
  SynthOptions options;
  options.takes = kMaxSyntheticTakes + 1;
  EXPECT_THROW(validate_synth_options(options), Error);
  options.takes = kMaxSyntheticTakes;
  EXPECT_NO_THROW(validate_synth_options(options));
}

}  // namespace
}  // namespace motionsim
