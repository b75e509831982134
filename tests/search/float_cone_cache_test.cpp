// The library's float copy of its cones: the stored values as floats, made
// once per clip whichever thread asks first, refused for a span of the
// wrong size; and a library searched again (which reads the copy) answers
// as it did the first time and as the brute force.

#include "search/float_cone_cache.h"

#include <gtest/gtest.h>

#include <random>
#include <thread>
#include <vector>

#include "motionsim/search/search.h"
#include "motionsim/search/search_summaries.h"
#include "search/search_bounds.h"
#include "search_test_support.h"

namespace motionsim {
namespace {

using testing::random_clip;

std::vector<double> stored_cones(const ClipView& clip) {
  for (const NamedArray& a : search_summaries(clip))
    if (a.name == detail::kRotConeName) return a.values;
  return {};
}

TEST(FloatConeCache, HoldsTheStoredConesAsFloatsOncePerClip) {
  std::mt19937_64 rng(71);
  std::vector<ClipFeatures> clips;
  for (int c = 0; c < 9; ++c) clips.push_back(random_clip(rng, 20 + 13 * c, 3, "c"));
  std::vector<ClipView> views;
  for (const ClipFeatures& c : clips) views.push_back(c.view());
  std::vector<std::vector<double>> cones;
  for (const ClipView& v : views) cones.push_back(stored_cones(v));

  detail::FloatConeCache cache(views);
  EXPECT_FALSE(cache.count_search());  // the first search
  EXPECT_TRUE(cache.count_search());
  EXPECT_EQ(cache.bytes(), 0u);  // nothing allocated before a clip is asked for
  // A span of another size (not this clip's cones) is refused.
  EXPECT_TRUE(cache.get(0, std::span<const double>(cones[0]).first(6)).empty());

  // Every clip asked for by four threads at once: the same copy for all.
  std::vector<std::vector<std::span<const float>>> seen(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = 0; i < views.size(); ++i) seen[t].push_back(cache.get(i, cones[i]));
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (std::size_t i = 0; i < views.size(); ++i) {
    const std::span<const float> kept = cache.get(i, cones[i]);
    ASSERT_EQ(kept.size(), cones[i].size()) << i;
    for (std::size_t k = 0; k < kept.size(); ++k) {
      ASSERT_EQ(kept[k], static_cast<float>(cones[i][k]));
      ASSERT_EQ(static_cast<double>(kept[k]), cones[i][k]);  // exact: stored floats
    }
    for (int t = 0; t < 4; ++t) {
      // A thread that met the copy being made got none, and converted its own.
      if (!seen[t][i].empty()) {
        EXPECT_EQ(seen[t][i].data(), kept.data());
      }
    }
  }
  EXPECT_GT(cache.bytes(), 0u);
}

TEST(FloatConeCache, ALibrarySearchedAgainAnswersTheSame) {
  std::mt19937_64 rng(72);
  std::vector<ClipFeatures> library;
  for (int c = 0; c < 24; ++c)
    library.push_back(random_clip(rng, 40 + 3 * c, 4, "c" + std::to_string(c)));
  std::vector<std::vector<NamedArray>> stored;
  for (const ClipFeatures& c : library) stored.push_back(search_summaries(c.view()));
  std::vector<ClipSummaries> summaries;
  for (const std::vector<NamedArray>& arrays : stored) summaries.push_back(clip_summaries(arrays));
  std::vector<ClipView> views;
  for (const ClipFeatures& c : library) views.push_back(c.view());
  const SearchLibrary kept(views, summaries);
  SearchOptions options;
  options.k = 5;
  options.band = 0.2;
  SearchOptions brute = options;
  brute.prune = false;
  for (int q : {3, 11, 20}) {
    options.exclude = {q};
    brute.exclude = {q};
    const SearchResult first = search_library(library[q].view(), kept, options);
    const SearchResult again = search_library(library[q].view(), kept, options);
    const SearchResult expected = search_library(library[q].view(), kept, brute);
    ASSERT_EQ(again.matches.size(), expected.matches.size());
    ASSERT_EQ(first.matches.size(), expected.matches.size());
    for (std::size_t r = 0; r < expected.matches.size(); ++r) {
      EXPECT_EQ(first.matches[r].clip, expected.matches[r].clip) << q << " " << r;
      EXPECT_EQ(again.matches[r].clip, expected.matches[r].clip) << q << " " << r;
      EXPECT_EQ(again.matches[r].distance, expected.matches[r].distance) << q << " " << r;
    }
  }
}

}  // namespace
}  // namespace motionsim
