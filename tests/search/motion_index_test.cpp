// The .msidx reader against files the writer produced: exact round trips,
// lazily verified clips, and refusal of every kind of bad file with a
// one-line error naming it.

#include "motionsim/search/motion_index.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "index_test_support.h"
#include "motionsim/core/error.h"
#include "motionsim/search/index_writer.h"
#include "motionsim/search/search_library.h"
#include "search/index_format.h"
#include "search/index_hash.h"
#include "support/test_data.h"

namespace motionsim::testing {
namespace {

namespace fs = std::filesystem;

std::string read_bytes(const std::string& path) { return read_text_file(path); }
// Replaces the file rather than truncating it in place: truncating a file
// whose pages are still being written back makes the kernel wait for the
// disk, thousands of times in the truncation and flip tests.
void write_bytes(const std::string& path, const std::string& bytes) {
  std::error_code ec;
  fs::remove(path, ec);
  write_text_file(path, bytes);
}

// Runs MotionIndex::open (and verify() when it opens) on `path` and returns
// the error; fails the test when nothing is refused.
Error open_error(const std::string& path, bool verify = true) {
  try {
    const MotionIndex index = MotionIndex::open(path);
    if (verify) index.verify();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << path << " was accepted";
  return Error(ErrorKind::kInvalidArgument, "accepted");
}

void expect_refused(const std::string& path, const std::string& must_contain, bool verify = true,
                    ErrorKind kind = ErrorKind::kCorruptInput) {
  const Error e = open_error(path, verify);
  EXPECT_EQ(e.kind(), kind) << e.what();
  EXPECT_EQ(e.path(), path) << e.what();
  EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find(must_contain), std::string::npos)
      << "expected '" << must_contain << "' in: " << e.what();
}

class MotionIndexTest : public ::testing::Test {
 protected:
  void SetUp() override {
    library_ = small_library();
    path_ = dir_.file("lib.msidx");
    write_small_library(path_, library_);
  }
  TempDir dir_;
  SmallLibrary library_;
  std::string path_;
};

TEST_F(MotionIndexTest, RoundTripIsExact) {
  const MotionIndex index = MotionIndex::open(path_);
  ASSERT_EQ(index.clip_count(), library_.clips.size());
  EXPECT_EQ(index.joint_count(), 8);
  EXPECT_EQ(index.file_size(), fs::file_size(path_));
  for (std::size_t i = 0; i < index.clip_count(); ++i) {
    SCOPED_TRACE(i);
    expect_view_equals(index.clip(i), library_.clips[i]);
  }
}

TEST_F(MotionIndexTest, MetadataRoundTrips) {
  const MotionIndex index = MotionIndex::open(path_);
  const IndexMetadata& metadata = index.metadata();
  EXPECT_EQ(metadata.format_version, kIndexFormatVersion);
  EXPECT_EQ(metadata.joint_selection, "paper");
  EXPECT_EQ(metadata.joint_map, (JointMapOverrides{{"lelbow", "LeftForeArm"}, {"root", "Hips"}}));
  EXPECT_EQ(metadata.joint_labels, library_.clips[0].joint_labels);
  EXPECT_EQ(metadata.take, "Take 001");
  EXPECT_EQ(metadata.extra, (std::map<std::string, std::string>{{"note", "written by a test"}}));
  EXPECT_EQ(metadata.created_by.rfind("motionsim ", 0), 0u) << metadata.created_by;
  EXPECT_EQ(metadata.created_at.size(), 20u) << metadata.created_at;  // 2024-05-01T12:00:00Z
  EXPECT_EQ(metadata.summaries_version, search_summaries_version());
}

TEST_F(MotionIndexTest, AuxiliaryArraysRoundTripInEveryPlacement) {
  const MotionIndex index = MotionIndex::open(path_);
  ASSERT_EQ(index.arrays().size(), 4u);
  // In order of first appearance, with the placement the writer chose.
  EXPECT_EQ(index.arrays()[0].name, "extremes");
  EXPECT_TRUE(index.arrays()[0].summary);
  EXPECT_TRUE(index.arrays()[0].contiguous);
  EXPECT_EQ(index.arrays()[0].width, 6u);
  EXPECT_EQ(index.arrays()[1].name, "first_last");
  EXPECT_TRUE(index.arrays()[1].summary);
  EXPECT_FALSE(index.arrays()[1].contiguous);  // widths 2, 3, 4, 5
  EXPECT_EQ(index.arrays()[2].name, "envelope");
  EXPECT_FALSE(index.arrays()[2].summary);
  EXPECT_EQ(index.arrays()[3].name, "rare");

  for (std::size_t i = 0; i < index.clip_count(); ++i) {
    SCOPED_TRACE(i);
    for (const NamedArray& array : library_.arrays[i]) {
      EXPECT_TRUE(same_bits(index.clip_array(i, array.name), array.values)) << array.name;
    }
    if (i % 2 == 1) {
      EXPECT_TRUE(index.clip_array(i, "rare").empty());
    }
    EXPECT_TRUE(index.clip_array(i, "no such array").empty());
  }
  const std::span<const double> extremes = index.summary("extremes");
  ASSERT_EQ(extremes.size(), 6 * index.clip_count());
  for (std::size_t i = 0; i < index.clip_count(); ++i) {
    EXPECT_TRUE(same_bits(extremes.subspan(i * 6, 6), library_.arrays[i][0].values));
  }
  EXPECT_TRUE(index.summary("first_last").empty());
  EXPECT_TRUE(index.summary("envelope").empty());
}

TEST_F(MotionIndexTest, FeatureArraysAreAlignedInTheMapping) {
  const MotionIndex index = MotionIndex::open(path_);
  for (std::size_t i = 0; i < index.clip_count(); ++i) {
    const ClipView view = index.clip(i);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(view.rotations.data()) % 64, 0u);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(view.positions.data()) % 64, 0u);
    if (view.has_euler()) {
      EXPECT_EQ(reinterpret_cast<std::uintptr_t>(view.euler_deg.data()) % 64, 0u);
    }
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(index.clip_array(i, "envelope").data()) % 64, 0u);
  }
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(index.summary("extremes").data()) % 64, 0u);
}

TEST_F(MotionIndexTest, FindsClipsBySourcePath) {
  const MotionIndex index = MotionIndex::open(path_);
  EXPECT_EQ(index.find_source("/lib/walk/Walk_02.bvh"), 1u);
  EXPECT_EQ(index.find_source("/lib/walk/../mixamo/./Jump_01.fbx"), 2u);
  EXPECT_FALSE(index.find_source("/lib/walk/Walk_09.bvh").has_value());
}

TEST_F(MotionIndexTest, ClipIndexOutOfRangeIsABug) {
  const MotionIndex index = MotionIndex::open(path_);
  EXPECT_THROW((void)index.clip(index.clip_count()), std::out_of_range);
}

TEST(MotionIndex, EmptyLibraryRoundTrips) {
  TempDir dir;
  IndexMetadata metadata;
  metadata.joint_labels = {"lshoulder", "lelbow"};
  IndexWriter writer(dir.file("empty.msidx"), metadata);
  writer.commit();
  const MotionIndex index = MotionIndex::open(dir.file("empty.msidx"));
  EXPECT_EQ(index.clip_count(), 0u);
  EXPECT_EQ(index.joint_count(), 2);
  EXPECT_NO_THROW(index.verify());
}

TEST(MotionIndex, ByteReproducibleWithSourceDateEpoch) {
  TempDir dir;
  const SmallLibrary library = small_library();
  ::setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  write_small_library(dir.file("a.msidx"), library);
  write_small_library(dir.file("b.msidx"), library);
  ::unsetenv("SOURCE_DATE_EPOCH");
  EXPECT_EQ(read_bytes(dir.file("a.msidx")), read_bytes(dir.file("b.msidx")));
  EXPECT_EQ(MotionIndex::open(dir.file("a.msidx")).metadata().created_at, "2023-11-14T22:13:20Z");
}

// ---- lazily verified clips --------------------------------------------------------

// Byte offset of clip i's data block, read from the file's own directory.
std::uint64_t clip_data_offset(const std::string& bytes, std::size_t clip) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const auto sections = detail::load_le<std::uint32_t>(p + detail::kHeaderSectionCount);
  for (std::uint32_t s = 0; s < sections; ++s) {
    const unsigned char* entry = p + detail::kHeaderSize + s * detail::kSectionEntrySize;
    if (detail::load_le<std::uint32_t>(entry) ==
        static_cast<std::uint32_t>(detail::SectionKind::kClips)) {
      const auto offset = detail::load_le<std::uint64_t>(entry + detail::kSectionOffset);
      return detail::load_le<std::uint64_t>(p + offset + clip * detail::kClipRecordSize +
                                            detail::kClipDataOffset);
    }
  }
  ADD_FAILURE() << "no clip directory";
  return 0;
}

TEST_F(MotionIndexTest, ACorruptedClipIsFoundOnFirstAccessAndNamed) {
  std::string bytes = read_bytes(path_);
  bytes[clip_data_offset(bytes, 1) + 100] ^= 0x10;  // inside clip 1's rotations
  write_bytes(path_, bytes);

  const MotionIndex index = MotionIndex::open(path_);  // small sections only: opens
  EXPECT_NO_THROW((void)index.clip(0));
  EXPECT_NO_THROW((void)index.clip_unverified(1));
  for (int attempt = 0; attempt < 2; ++attempt) {
    try {
      (void)index.clip(1);
      ADD_FAILURE() << "corrupted clip accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.path(), path_);
      EXPECT_NE(std::string(e.what()).find("clip 1 'Walk_02'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
    }
  }
  // The other parts of clip 1 have checksums of their own.
  EXPECT_NO_THROW((void)index.clip_array(1, "envelope"));
  EXPECT_NO_THROW(index.verify_clip(1, kClipPositions | kClipEuler | kClipArrays));
  EXPECT_NO_THROW((void)index.clip_array(1, "extremes"));  // summaries were verified on open
  EXPECT_NO_THROW((void)index.clip(2));
  expect_refused(path_, "clip 1 'Walk_02' data checksum mismatch (rotations)");
}

// Where part `part` (ClipPart order) of clip i's block lies in the file.
std::pair<std::uint64_t, std::uint64_t> clip_part_in_file(const std::string& path, std::size_t i,
                                                          int part) {
  const std::string bytes = read_bytes(path);
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const MotionIndex index = MotionIndex::open(path);
  const ClipView view = index.clip_unverified(i);
  const auto sections = detail::load_le<std::uint32_t>(p + detail::kHeaderSectionCount);
  std::uint64_t data_size = 0;
  for (std::uint32_t s = 0; s < sections; ++s) {
    const unsigned char* entry = p + detail::kHeaderSize + s * detail::kSectionEntrySize;
    if (detail::load_le<std::uint32_t>(entry) ==
        static_cast<std::uint32_t>(detail::SectionKind::kClips)) {
      const auto offset = detail::load_le<std::uint64_t>(entry + detail::kSectionOffset);
      data_size = detail::load_le<std::uint64_t>(p + offset + i * detail::kClipRecordSize +
                                                 detail::kClipDataSize);
    }
  }
  const detail::ClipBlockLayout layout = detail::clip_block_layout(
      static_cast<std::uint64_t>(view.frame_count) * view.joint_count, view.has_euler());
  const detail::ClipPartRange range = detail::clip_part_range(layout, data_size, part);
  return {clip_data_offset(bytes, i) + range.at, range.size};
}

TEST_F(MotionIndexTest, EachPartOfAClipIsCheckedOnItsOwnWhenFirstRead) {
  // A flipped byte in one part (rotations, Euler angles, positions, per-clip
  // arrays) of clip 1: the index opens, the other parts read, that part and
  // everything that reads it is refused, naming the clip and the part.
  const std::string original = read_bytes(path_);
  const ClipParts bits[] = {kClipRotations, kClipEuler, kClipPositions, kClipArrays};
  const char* names[] = {"(rotations)", "(Euler angles)", "(positions)", "(auxiliary arrays)"};
  for (int part = 0; part < detail::kClipParts; ++part) {
    SCOPED_TRACE(names[part]);
    write_bytes(path_, original);
    const auto [at, size] = clip_part_in_file(path_, 1, part);
    ASSERT_GT(size, 16u);
    std::string bytes = original;
    bytes[at + size / 2] ^= 0x20;
    write_bytes(path_, bytes);
    const MotionIndex index = MotionIndex::open(path_);
    EXPECT_NO_THROW(index.verify_clip(1, kAllClipParts & ~bits[part]));
    EXPECT_NO_THROW((void)index.clip(0));
    try {
      index.verify_clip(1, bits[part]);
      ADD_FAILURE() << "corrupted part accepted";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("clip 1 'Walk_02' data checksum mismatch " + std::string(names[part])),
                std::string::npos)
          << what;
    }
    EXPECT_THROW((void)index.clip(1), Error);
    EXPECT_EQ(part == 3, [&] {
      try {
        (void)index.clip_array(1, "envelope");
      } catch (const Error&) {
        return true;
      }
      return false;
    }());
    // A search reads (and so checks) what its DTW cost reads: rotations for
    // angular, positions for position; the rerank's metrics read everything.
    const SearchLibrary library(index);
    EXPECT_EQ(part == 0, [&] {
      try {
        (void)library.features(1, DtwCost::kAngular);
      } catch (const Error&) {
        return true;
      }
      return false;
    }());
    EXPECT_EQ(part == 2, [&] {
      try {
        (void)library.features(1, DtwCost::kPosition);
      } catch (const Error&) {
        return true;
      }
      return false;
    }());
    EXPECT_THROW((void)library.features(1), Error);
    expect_refused(path_, "clip 1 'Walk_02' data checksum mismatch " + std::string(names[part]));
  }
}

TEST_F(MotionIndexTest, EverySectionButTheClipDataIsCheckedOnOpen) {
  const std::string original = read_bytes(path_);
  const MotionIndex index = MotionIndex::open(path_);
  int flipped = 0;
  for (const IndexSectionInfo& section : index.sections()) {
    if (!section.checked_on_open || section.size == 0) continue;
    SCOPED_TRACE(section.name);
    std::string bytes = original;
    bytes[section.offset + section.size / 2] ^= 0x01;
    write_bytes(path_, bytes);
    expect_refused(path_, section.name + " section checksum mismatch", /*verify=*/false);
    ++flipped;
  }
  EXPECT_EQ(flipped, 6);  // metadata, rigs, arrays, clips, strings, aux (summaries: per array)
}

// Offset of the first section of `kind` in `bytes`.
std::uint64_t section_offset(const std::string& bytes, detail::SectionKind kind) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const auto sections = detail::load_le<std::uint32_t>(p + detail::kHeaderSectionCount);
  for (std::uint32_t s = 0; s < sections; ++s) {
    const unsigned char* entry = p + detail::kHeaderSize + s * detail::kSectionEntrySize;
    if (detail::load_le<std::uint32_t>(entry) == static_cast<std::uint32_t>(kind))
      return detail::load_le<std::uint64_t>(entry + detail::kSectionOffset);
  }
  ADD_FAILURE() << "no section of kind " << static_cast<int>(kind);
  return 0;
}

bool throws_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error&) {
    return true;
  }
  return false;
}

TEST(MotionIndexSummaries, EachSummaryArrayIsCheckedOnItsOwnWhenFirstRead) {
  // The search's own arrays (rot/pos boxes and segment boxes, all summaries):
  // a flipped value in one of them is refused when that array is first read
  // (by an angular search for rot_*, a position search for pos_*), not on open.
  TempDir dir;
  const std::string path = dir.file("lib.msidx");
  const SmallLibrary small = small_library(40);
  {
    IndexWriter writer(path, small_library_metadata());
    for (const ClipFeatures& clip : small.clips) writer.add(clip.view());
    writer.commit();
  }
  const std::string original = read_bytes(path);
  const char* names[] = {"search.v1.rot_box", "search.v1.pos_box", "search.v1.rot_seg",
                         "search.v1.pos_seg"};
  for (const char* name : names) {
    SCOPED_TRACE(name);
    std::size_t id = 0, arrays = 0;
    {
      const MotionIndex index = MotionIndex::open(path);
      ASSERT_TRUE(index.array_id(name).has_value());
      id = *index.array_id(name);
      arrays = index.arrays().size();
      ASSERT_TRUE(index.arrays()[id].summary);
    }
    // Clip 2's values of the array, from its auxiliary entry.
    const std::uint64_t entry = section_offset(original, detail::SectionKind::kAux) +
                                (2 * arrays + id) * detail::kAuxEntrySize;
    const auto* p = reinterpret_cast<const unsigned char*>(original.data());
    const auto at = detail::load_le<std::uint64_t>(p + entry);
    std::string bytes = original;
    bytes[at + 3] ^= 0x08;
    write_bytes(path, bytes);
    const MotionIndex index = MotionIndex::open(path);  // not read on open
    const bool angular = std::string(name).find(".rot_") != std::string::npos;
    const SearchLibrary library(index);
    EXPECT_EQ(throws_error([&] { (void)library.summaries(0, DtwCost::kAngular); }), angular);
    EXPECT_EQ(throws_error([&] { (void)library.summaries(0, DtwCost::kPosition); }), !angular);
    EXPECT_TRUE(throws_error([&] { (void)library.summaries(0); }));
    EXPECT_TRUE(throws_error([&] { (void)index.clip_array(0, id); }));
    EXPECT_NO_THROW((void)index.clip(2));  // the clip's own data is intact
    expect_refused(path, "summary array '" + std::string(name) + "' checksum mismatch");
  }
}

TEST_F(MotionIndexTest, ThePaddingBetweenSummaryArraysMustBeZero) {
  // Three clips: "extremes" holds 6 values per clip, 144 bytes, then 48 bytes
  // of padding before "first_last" (each array starts at a multiple of 64).
  SmallLibrary three = library_;
  three.clips.resize(3);
  three.arrays.resize(3);
  write_small_library(path_, three);
  const std::string original = read_bytes(path_);
  std::size_t id = 0, arrays = 0;
  {
    const MotionIndex index = MotionIndex::open(path_);
    id = *index.array_id("extremes");
    arrays = index.arrays().size();
  }
  const auto* p = reinterpret_cast<const unsigned char*>(original.data());
  const std::uint64_t entry = section_offset(original, detail::SectionKind::kAux) +
                              (2 * arrays + id) * detail::kAuxEntrySize;
  const std::uint64_t end = detail::load_le<std::uint64_t>(p + entry) +
                            detail::load_le<std::uint64_t>(p + entry + 8) * sizeof(double);
  ASSERT_NE(end % 64, 0u);
  std::string bytes = original;
  ASSERT_EQ(bytes[end], '\0');
  bytes[end] = 1;
  write_bytes(path_, bytes);
  expect_refused(path_, "between summary arrays", /*verify=*/false);
}

TEST_F(MotionIndexTest, RefusesAVersion1FileSayingHowToRebuildIt) {
  std::string bytes = read_bytes(path_);
  bytes[detail::kHeaderVersion] = 1;
  write_bytes(path_, bytes);
  expect_refused(path_,
                 "motionsim index format version 1, which this build no longer reads (it reads "
                 "version 2); rebuild it from its source files with `motionsim index build`",
                 /*verify=*/false);
}

TEST_F(MotionIndexTest, VerificationFromManyThreadsAgrees) {
  std::string bytes = read_bytes(path_);
  bytes[clip_data_offset(bytes, 3) + 8] ^= 0x01;
  write_bytes(path_, bytes);
  const MotionIndex index = MotionIndex::open(path_);
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (std::size_t i = 0; i < index.clip_count(); ++i) {
        try {
          index.verify_clip(i);
        } catch (const Error&) {
          failures.fetch_add(1);
        }
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(failures.load(), 4);  // clip 3, once per thread
}

// ---- refusals ---------------------------------------------------------------------

// A library as small as can hold every section kind (two clips of two and
// one frames, both rigs, arrays of every placement): the truncation and flip
// tests open it once per byte.
std::string tiny_library_bytes(const TempDir& dir) {
  SmallLibrary library;
  library.clips.push_back(walking_features(2, 0.0, "/lib/a.bvh"));
  library.clips.push_back(other_rig_features(1, "/lib/b.bvh"));
  for (int i = 0; i < 2; ++i) library.arrays.push_back(test_arrays(library.clips[i], i));
  write_small_library(dir.file("tiny.msidx"), library);
  return read_bytes(dir.file("tiny.msidx"));
}

TEST_F(MotionIndexTest, RefusesEveryTruncation) {
  const std::string bytes = tiny_library_bytes(dir_);
  const std::string cut = dir_.file("cut.msidx");
  for (std::size_t length = 0; length < bytes.size(); ++length) {
    SCOPED_TRACE(length);
    write_bytes(cut, bytes.substr(0, length));
    expect_refused(cut, length == 0 ? "empty file" : "truncated motionsim index", /*verify=*/false);
  }
}

TEST_F(MotionIndexTest, RefusesEveryByteFlip) {
  // Every byte is covered by a checksum (header, sections, clip blocks) or
  // must be zero padding, so no flip goes unnoticed by open + verify.
  const std::string bytes = tiny_library_bytes(dir_);
  const std::string flipped = dir_.file("flipped.msidx");
  for (std::size_t at = 0; at < bytes.size(); ++at) {
    SCOPED_TRACE(at);
    std::string copy = bytes;
    copy[at] = static_cast<char>(copy[at] ^ 0x5a);
    write_bytes(flipped, copy);
    const Error e = open_error(flipped);
    // A flip in the byte-order mark or the version may read as a format
    // this build does not read (big-endian, a newer version): unsupported.
    const bool format_field =
        (at >= detail::kHeaderByteOrder && at < detail::kHeaderByteOrder + 4) ||
        (at >= detail::kHeaderVersion && at < detail::kHeaderVersion + 4);
    if (format_field && e.kind() == ErrorKind::kUnsupported) continue;
    EXPECT_EQ(e.kind(), ErrorKind::kCorruptInput) << e.what();
    EXPECT_EQ(e.path(), flipped);
  }
}

TEST_F(MotionIndexTest, RefusesTrailingBytes) {
  write_bytes(path_, read_bytes(path_) + std::string(64, '\0'));
  expect_refused(path_, "but its header declares");
}

TEST_F(MotionIndexTest, RefusesAFutureVersionNamingBothVersions) {
  std::string bytes = read_bytes(path_);
  bytes[detail::kHeaderVersion] = 3;
  write_bytes(path_, bytes);
  expect_refused(path_, "format version 3; this build reads version 2", true,
                 ErrorKind::kUnsupported);
}

TEST_F(MotionIndexTest, RefusesBigEndianFiles) {
  std::string bytes = read_bytes(path_);
  const char big[4] = {1, 2, 3, 4};
  std::memcpy(bytes.data() + detail::kHeaderByteOrder, big, 4);
  write_bytes(path_, bytes);
  expect_refused(path_, "big-endian", true, ErrorKind::kUnsupported);
}

TEST(MotionIndexRefusals, MissingEmptyDirectoryAndForeignFiles) {
  TempDir dir;
  expect_refused(dir.file("missing.msidx"), "no such file", true, ErrorKind::kNotFound);
  expect_refused(dir.path().string(), "is a directory");
  write_bytes(dir.file("empty.msidx"), "");
  expect_refused(dir.file("empty.msidx"), "empty file");
  write_bytes(dir.file("motion.msidx"), read_text_file(test_data("two_bone_zxy.bvh")));
  expect_refused(dir.file("motion.msidx"), "not a motionsim index");
  write_bytes(dir.file("zip.msidx"), std::string("PK\x03\x04", 4) + std::string(200, 'x'));
  expect_refused(dir.file("zip.msidx"), "not a motionsim index");
  write_bytes(dir.file("short.msidx"), "\x89MS");
  expect_refused(dir.file("short.msidx"), "truncated");
  ASSERT_EQ(::mkfifo(dir.file("fifo.msidx").c_str(), 0600), 0);
  expect_refused(dir.file("fifo.msidx"), "not a regular file");  // and does not block
  expect_refused("/dev/null", "not a regular file");
}

TEST(MotionIndexRefusals, RefusesAHeaderWithAValidChecksumButImpossibleSections) {
  // A hand-made header whose checksum is right but whose section table
  // points past the end: the bounds checks, not the checksum, must refuse it.
  TempDir dir;
  std::string bytes(detail::kHeaderSize + detail::kSectionEntrySize, '\0');
  auto* p = reinterpret_cast<unsigned char*>(bytes.data());
  std::memcpy(p, detail::kIndexMagic, 8);
  detail::store_le<std::uint32_t>(p + detail::kHeaderByteOrder, detail::kByteOrderMark);
  detail::store_le<std::uint32_t>(p + detail::kHeaderVersion, kIndexFormatVersion);
  detail::store_le<std::uint32_t>(p + detail::kHeaderHeaderSize, 64);
  detail::store_le<std::uint32_t>(p + detail::kHeaderSectionCount, 1);
  detail::store_le<std::uint64_t>(p + detail::kHeaderFileSize, bytes.size());
  detail::store_le<std::uint32_t>(p + detail::kHeaderJointCount, 8);
  unsigned char* entry = p + detail::kHeaderSize;
  detail::store_le<std::uint32_t>(entry, 1);
  detail::store_le<std::uint64_t>(entry + detail::kSectionOffset, 128);
  detail::store_le<std::uint64_t>(entry + detail::kSectionSize, 1u << 30);
  detail::store_le<std::uint64_t>(p + detail::kHeaderChecksum, detail::xxhash64(p, bytes.size()));
  write_bytes(dir.file("bad.msidx"), bytes);
  expect_refused(dir.file("bad.msidx"), "outside the file");
}

TEST_F(MotionIndexTest, ReplacingTheFileLeavesAnOpenIndexIntact) {
  // Writers rename a new file over the old one; a reader holding the old
  // mapping keeps reading the old clips.
  const MotionIndex before = MotionIndex::open(path_);
  struct stat old_info {};
  ASSERT_EQ(::stat(path_.c_str(), &old_info), 0);
  SmallLibrary other = small_library(20);
  write_small_library(path_, other);
  struct stat new_info {};
  ASSERT_EQ(::stat(path_.c_str(), &new_info), 0);
  EXPECT_NE(old_info.st_ino, new_info.st_ino);
  expect_view_equals(before.clip(1), library_.clips[1]);
  expect_view_equals(MotionIndex::open(path_).clip(1), other.clips[1]);
}

}  // namespace
}  // namespace motionsim::testing
