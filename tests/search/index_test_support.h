#pragma once
// Small libraries for the index tests: clips with and without Euler angles,
// two rigs, auxiliary arrays of every placement, and an exact comparison of
// a ClipView against the ClipFeatures it was written from.

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "metrics/synthetic_clip.h"
#include "motionsim/search/clip_features.h"
#include "motionsim/search/index_writer.h"
#include "motionsim/search/search_summaries.h"

namespace motionsim::testing {

// `frames` frames of the walking clip, stored as if loaded from `path`.
inline ClipFeatures walking_features(int frames, double phase, const std::string& path) {
  return extract_clip_features(walking_clip(frames, phase), path);
}

// A clip of another rig (other joint names and Euler orders) and without
// authored Euler angles: same labels, different rig record.
inline ClipFeatures other_rig_features(int frames, const std::string& path) {
  ClipFeatures clip = walking_features(frames, 1.3, path);
  for (std::string& name : clip.rig_joint_names) name = "mixamorig:" + name;
  for (EulerOrder& order : clip.euler_orders) order = EulerOrder::kXYZ;
  clip.euler_deg.clear();
  clip.fps = 30.0;
  return clip;
}

// Deterministic values that are not all "nice" doubles: negative zero,
// subnormals, large and small magnitudes.
inline std::vector<double> awkward_values(std::size_t count, double seed) {
  std::vector<double> values(count);
  for (std::size_t k = 0; k < count; ++k)
    values[k] = std::sin(seed + 0.37 * static_cast<double>(k)) *
                std::pow(10.0, static_cast<double>(k % 7) - 3.0);
  if (count > 0) values[0] = -0.0;
  if (count > 1) values[1] = 4.9e-324;
  return values;
}

// Every placement: a contiguous summary ("extremes", width 6 for every
// clip), a summary of varying width ("first_last"), a per-clip array of
// varying length ("envelope"), and a per-clip array only some clips have
// ("rare": for clip numbers divisible by 2).
inline std::vector<NamedArray> test_arrays(const ClipFeatures& clip, int clip_number) {
  std::vector<NamedArray> arrays;
  arrays.push_back({"extremes", awkward_values(6, clip_number), true});
  arrays.push_back({"first_last",
                    awkward_values(static_cast<std::size_t>(2 + clip_number), 10.0 + clip_number),
                    true});
  arrays.push_back(
      {"envelope",
       awkward_values(static_cast<std::size_t>(clip.frame_count) * 2, 20.0 + clip_number), false});
  if (clip_number % 2 == 0)
    arrays.push_back({"rare", awkward_values(5, 30.0 + clip_number), false});
  return arrays;
}

inline bool same_bits(std::span<const double> a, std::span<const double> b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// Zero tolerance: every double compared bit for bit.
inline void expect_view_equals(const ClipView& view, const ClipFeatures& clip) {
  EXPECT_EQ(view.name, clip.name);
  EXPECT_EQ(view.source_path, clip.source_path);
  EXPECT_EQ(std::memcmp(&view.fps, &clip.fps, sizeof(double)), 0);
  EXPECT_EQ(view.frame_count, clip.frame_count);
  EXPECT_EQ(view.joint_count, clip.joint_count());
  EXPECT_TRUE(std::equal(view.joint_labels.begin(), view.joint_labels.end(),
                         clip.joint_labels.begin(), clip.joint_labels.end()));
  EXPECT_TRUE(std::equal(view.rig_joint_names.begin(), view.rig_joint_names.end(),
                         clip.rig_joint_names.begin(), clip.rig_joint_names.end()));
  EXPECT_TRUE(std::equal(view.euler_orders.begin(), view.euler_orders.end(),
                         clip.euler_orders.begin(), clip.euler_orders.end()));
  EXPECT_TRUE(same_bits(view.rotations, clip.rotations));
  EXPECT_TRUE(same_bits(view.euler_deg, clip.euler_deg));
  EXPECT_TRUE(same_bits(view.positions, clip.positions));
  EXPECT_EQ(view.has_euler(), !clip.euler_deg.empty());
}

// The library the reader tests share: three walking clips of different
// lengths and an other-rig clip without Euler angles, with test_arrays.
struct SmallLibrary {
  std::vector<ClipFeatures> clips;
  std::vector<std::vector<NamedArray>> arrays;
};
inline SmallLibrary small_library(int frames = 12) {
  SmallLibrary library;
  library.clips.push_back(walking_features(frames, 0.0, "/lib/walk/Walk_01.bvh"));
  library.clips.push_back(walking_features(frames + 5, 0.4, "/lib/walk/Walk_02.bvh"));
  library.clips.push_back(other_rig_features(frames + 2, "/lib/mixamo/Jump_01.fbx"));
  library.clips.push_back(walking_features(frames + 1, 0.9, "/lib/walk/Walk_03.bvh"));
  for (std::size_t i = 0; i < library.clips.size(); ++i) {
    library.arrays.push_back(test_arrays(library.clips[i], static_cast<int>(i)));
  }
  return library;
}

inline IndexMetadata small_library_metadata() {
  IndexMetadata metadata;
  metadata.joint_selection = "paper";
  metadata.joint_map = {{"lelbow", "LeftForeArm"}, {"root", "Hips"}};
  metadata.take = "Take 001";
  metadata.extra = {{"note", "written by a test"}};
  return metadata;
}

inline void write_small_library(const std::string& path, const SmallLibrary& library,
                                IndexMetadata metadata = small_library_metadata()) {
  IndexWriter writer(path, std::move(metadata));
  for (std::size_t i = 0; i < library.clips.size(); ++i)
    writer.add(library.clips[i].view(), library.arrays[i]);
  writer.commit();
}

}  // namespace motionsim::testing
