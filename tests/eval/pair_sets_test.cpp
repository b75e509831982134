#include "motionsim/eval/pair_sets.h"

#include <gtest/gtest.h>

#include <set>
#include <utility>

namespace motionsim {
namespace {

class PairSetCounts : public ::testing::TestWithParam<int> {};

TEST_P(PairSetCounts, MatchSectionFourTwo) {
  // Section 4.2: 6, 9 and 36 pairs per movement; 2 x 2 takes per unordered
  // pair of movements (21 movements: 126, 189, 756 and 840).
  const int m = GetParam();
  const PairSets sets = build_pair_sets(m);
  EXPECT_EQ(sets.of(PairSet::kAligned).size(), static_cast<std::size_t>(6 * m));
  EXPECT_EQ(sets.of(PairSet::kNonAligned).size(), static_cast<std::size_t>(9 * m));
  EXPECT_EQ(sets.of(PairSet::kSimilar).size(), static_cast<std::size_t>(36 * m));
  EXPECT_EQ(sets.of(PairSet::kDissimilar).size(), static_cast<std::size_t>(4 * m * (m - 1) / 2));
  EXPECT_EQ(sets.pairs.size(), static_cast<std::size_t>(36 * m + 2 * m * (m - 1)));
}

INSTANTIATE_TEST_SUITE_P(Movements, PairSetCounts, ::testing::Values(1, 2, 3, 4, 21));

TEST(PairSets, PaperTotalsForTwentyOneMovements) {
  const PairSets sets = build_pair_sets(21);
  EXPECT_EQ(sets.of(PairSet::kAligned).size(), 126u);
  EXPECT_EQ(sets.of(PairSet::kNonAligned).size(), 189u);
  EXPECT_EQ(sets.of(PairSet::kSimilar).size(), 756u);
  EXPECT_EQ(sets.of(PairSet::kDissimilar).size(), 840u);
}

TEST(PairSets, MembersHaveTheRightShape) {
  const PairSets sets = build_pair_sets(3);
  for (int index : sets.of(PairSet::kAligned)) {
    const ClipPair& pair = sets.pairs[index];
    ASSERT_FALSE(is_take_clip(pair.a.clip));
    ASSERT_TRUE(is_take_clip(pair.b.clip));
    EXPECT_EQ(pair.a.movement, pair.b.movement);
    // Aligned clip with its own target.
    EXPECT_EQ(take_clip(aligned_clip_spec(pair.a.clip).target_take), pair.b.clip);
  }
  int take_pairs = 0;
  for (int index : sets.of(PairSet::kNonAligned)) {
    const ClipPair& pair = sets.pairs[index];
    EXPECT_EQ(pair.a.movement, pair.b.movement);
    ASSERT_TRUE(is_take_clip(pair.b.clip));
    if (is_take_clip(pair.a.clip)) {
      ++take_pairs;
    } else {
      // Aligned clip with the take that was neither its input nor its target.
      const AlignedClipSpec spec = aligned_clip_spec(pair.a.clip);
      EXPECT_NE(pair.b.clip, take_clip(spec.input_take));
      EXPECT_NE(pair.b.clip, take_clip(spec.target_take));
    }
  }
  EXPECT_EQ(take_pairs, 9);  // 3 per movement
  // Similar pairs are distinct unordered pairs within one movement.
  std::set<std::pair<std::pair<int, int>, std::pair<int, int>>> seen;
  for (int index : sets.of(PairSet::kSimilar)) {
    const ClipPair& pair = sets.pairs[index];
    EXPECT_EQ(pair.a.movement, pair.b.movement);
    EXPECT_LT(pair.a.clip, pair.b.clip);
    EXPECT_TRUE(
        seen.insert({{pair.a.movement, pair.a.clip}, {pair.b.movement, pair.b.clip}}).second);
  }
  // Aligned and Non-aligned pairs are Similar pairs (scored once).
  const std::set<int> similar(sets.of(PairSet::kSimilar).begin(), sets.of(PairSet::kSimilar).end());
  for (int index : sets.of(PairSet::kAligned)) EXPECT_TRUE(similar.count(index));
  for (int index : sets.of(PairSet::kNonAligned)) EXPECT_TRUE(similar.count(index));
  // Aligned and Non-aligned are disjoint.
  const std::set<int> aligned(sets.of(PairSet::kAligned).begin(), sets.of(PairSet::kAligned).end());
  for (int index : sets.of(PairSet::kNonAligned)) EXPECT_FALSE(aligned.count(index));
  // Dissimilar: first two takes of two different movements.
  for (int index : sets.of(PairSet::kDissimilar)) {
    const ClipPair& pair = sets.pairs[index];
    EXPECT_LT(pair.a.movement, pair.b.movement);
    EXPECT_TRUE(pair.a.clip == take_clip(0) || pair.a.clip == take_clip(1));
    EXPECT_TRUE(pair.b.clip == take_clip(0) || pair.b.clip == take_clip(1));
  }
}

TEST(PairSets, AlignedClipSpecsAreTheSixOrderedPairs) {
  std::set<std::pair<int, int>> specs;
  for (int k = 0; k < kAlignedPerMovement; ++k) {
    const AlignedClipSpec spec = aligned_clip_spec(k);
    EXPECT_NE(spec.input_take, spec.target_take);
    specs.insert({spec.input_take, spec.target_take});
  }
  EXPECT_EQ(specs.size(), 6u);
}

}  // namespace
}  // namespace motionsim
