#include "motionsim/eval/pair_sets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "motionsim/eval/takes.h"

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
    EXPECT_EQ(pair.a.triplet, pair.b.triplet);
    // Aligned clip with its own target.
    EXPECT_EQ(take_clip(aligned_clip_spec(pair.a.clip).target_take), pair.b.clip);
  }
  int take_pairs = 0;
  for (int index : sets.of(PairSet::kNonAligned)) {
    const ClipPair& pair = sets.pairs[index];
    EXPECT_EQ(pair.a.triplet, pair.b.triplet);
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
    EXPECT_EQ(pair.a.triplet, pair.b.triplet);
    EXPECT_LT(pair.a.clip, pair.b.clip);
    EXPECT_TRUE(seen.insert({{pair.a.triplet, pair.a.clip}, {pair.b.triplet, pair.b.clip}}).second);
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
    EXPECT_LT(pair.a.triplet, pair.b.triplet);
    EXPECT_TRUE(pair.a.clip == take_clip(0) || pair.a.clip == take_clip(1));
    EXPECT_TRUE(pair.b.clip == take_clip(0) || pair.b.clip == take_clip(1));
  }
}

TEST(PairSets, AlignedClipSpecsAreTheSixOrderedPairs) {
  std::set<std::pair<int, int>> specs;
  for (int k = 0; k < kAlignedPerTriplet; ++k) {
    const AlignedClipSpec spec = aligned_clip_spec(k);
    EXPECT_NE(spec.input_take, spec.target_take);
    specs.insert({spec.input_take, spec.target_take});
  }
  EXPECT_EQ(specs.size(), 6u);
}

// The triplets of movements of `takes` takes each, as plan_evaluation lays
// them out: movement by movement, movement_triplets of each.
std::vector<int> triplet_movements(const std::vector<int>& takes) {
  std::vector<int> out;
  for (std::size_t m = 0; m < takes.size(); ++m) {
    for (std::size_t t = 0; t < movement_triplets(takes[m]).size(); ++t)
      out.push_back(static_cast<int>(m));
  }
  return out;
}

TEST(MovementTriplets, EveryTakeInATripletAndNoPairTwiceFromSeven) {
  EXPECT_TRUE(movement_triplets(2).empty());
  using T = std::array<int, 3>;
  EXPECT_EQ(movement_triplets(3), (std::vector<T>{{0, 1, 2}}));
  EXPECT_EQ(movement_triplets(4), (std::vector<T>{{0, 1, 2}, {3, 0, 1}}));
  EXPECT_EQ(movement_triplets(5), (std::vector<T>{{0, 1, 2}, {3, 4, 0}}));
  EXPECT_EQ(movement_triplets(7), (std::vector<T>{{0, 1, 2}, {3, 4, 5}, {6, 0, 3}}));
  for (int n : {3, 4, 5, 6, 7, 8, 9, 10, 11, 79}) {
    const auto triplets = movement_triplets(n);
    EXPECT_EQ(triplets.size(), static_cast<std::size_t>((n + 2) / 3)) << n;
    std::set<int> used;
    std::set<std::pair<int, int>> take_pairs;
    int repeated = 0;
    for (const auto& t : triplets) {
      EXPECT_TRUE(t[0] != t[1] && t[0] != t[2] && t[1] != t[2]) << n;
      for (int i = 0; i < 3; ++i) {
        ASSERT_GE(t[i], 0);
        ASSERT_LT(t[i], n);
        used.insert(t[i]);
        for (int j = i + 1; j < 3; ++j)
          repeated +=
              take_pairs.insert({std::min(t[i], t[j]), std::max(t[i], t[j])}).second ? 0 : 1;
      }
    }
    EXPECT_EQ(used.size(), static_cast<std::size_t>(n)) << n;  // every take used
    EXPECT_EQ(repeated, n == 4 ? 1 : 0) << n;                  // only four takes repeat one pair
  }
}

class UnevenPairSets : public ::testing::TestWithParam<std::vector<int>> {};

TEST_P(UnevenPairSets, CountsAndInvariants) {
  const std::vector<int> takes = GetParam();
  const std::vector<int> movement_of = triplet_movements(takes);
  const PairSets sets = build_pair_sets(movement_of);
  const auto k = static_cast<std::size_t>(movement_of.size());
  EXPECT_EQ(sets.triplet_movement, movement_of);
  EXPECT_EQ(sets.of(PairSet::kAligned).size(), 6 * k);
  EXPECT_EQ(sets.of(PairSet::kNonAligned).size(), 9 * k);
  EXPECT_EQ(sets.of(PairSet::kSimilar).size(), 36 * k);
  // Dissimilar: 4 max(k_p, k_q) per pair of movements, brute force.
  std::vector<std::size_t> per_movement(takes.size());
  for (int m : movement_of) ++per_movement[m];
  std::size_t expected = 0;
  for (std::size_t p = 0; p < takes.size(); ++p)
    for (std::size_t q = p + 1; q < takes.size(); ++q)
      expected += 4 * std::max(per_movement[p], per_movement[q]);
  EXPECT_EQ(sets.of(PairSet::kDissimilar).size(), expected);
  EXPECT_EQ(sets.pairs.size(), 36 * k + expected);
  // Within-triplet sets never cross triplets; Dissimilar pairs always cross
  // movements, a's movement before b's, first two takes of each triplet.
  for (PairSet set : {PairSet::kAligned, PairSet::kNonAligned, PairSet::kSimilar}) {
    for (int index : sets.of(set))
      EXPECT_EQ(sets.pairs[index].a.triplet, sets.pairs[index].b.triplet);
  }
  std::map<std::pair<int, int>, std::set<int>> met;  // (triplet, other movement) -> meetings
  std::set<std::pair<std::pair<int, int>, std::pair<int, int>>> distinct;
  for (int index : sets.of(PairSet::kDissimilar)) {
    const ClipPair& pair = sets.pairs[index];
    EXPECT_LT(sets.movement_of(pair.a), sets.movement_of(pair.b));
    EXPECT_TRUE(pair.a.clip == take_clip(0) || pair.a.clip == take_clip(1));
    EXPECT_TRUE(pair.b.clip == take_clip(0) || pair.b.clip == take_clip(1));
    met[{pair.a.triplet, sets.movement_of(pair.b)}].insert(pair.b.triplet);
    met[{pair.b.triplet, sets.movement_of(pair.a)}].insert(pair.a.triplet);
    distinct.insert({{pair.a.triplet, pair.a.clip}, {pair.b.triplet, pair.b.clip}});
  }
  // Every triplet meets every other movement.
  for (std::size_t t = 0; t < k; ++t) {
    for (std::size_t m = 0; m < takes.size(); ++m) {
      if (static_cast<int>(m) == movement_of[t]) continue;
      EXPECT_TRUE(met.count({static_cast<int>(t), static_cast<int>(m)})) << t << " " << m;
    }
  }
  // No Dissimilar pair twice: meetings of a pair of movements differ in at
  // least one triplet.
  EXPECT_EQ(distinct.size(), sets.of(PairSet::kDissimilar).size());
}

INSTANTIATE_TEST_SUITE_P(TakeCounts, UnevenPairSets,
                         ::testing::Values(std::vector<int>{4, 3}, std::vector<int>{5, 7, 3},
                                           std::vector<int>{79, 4, 5, 7},
                                           std::vector<int>{3, 3, 3}));

TEST(UnevenPairSets, ThreeTakesEachIsThePapersDesign) {
  // One triplet per movement gives exactly build_pair_sets(m), pair for pair.
  const PairSets paper = build_pair_sets(16);
  const PairSets design = build_pair_sets(triplet_movements(std::vector<int>(16, 3)));
  EXPECT_EQ(design.pairs, paper.pairs);
  EXPECT_EQ(design.members, paper.members);
  EXPECT_EQ(design.of(PairSet::kAligned).size(), 96u);
  EXPECT_EQ(design.of(PairSet::kNonAligned).size(), 144u);
  EXPECT_EQ(design.of(PairSet::kSimilar).size(), 576u);
  EXPECT_EQ(design.of(PairSet::kDissimilar).size(), 480u);
}

TEST(UnevenPairSets, LinearInTakesForFixedMovements) {
  // Ten movements: pairs per take stay bounded as the takes grow 10-fold.
  const auto pairs_for = [](int takes_each) {
    return build_pair_sets(triplet_movements(std::vector<int>(10, takes_each))).pairs.size();
  };
  const double small = static_cast<double>(pairs_for(30)) / (30 * 10);
  const double large = static_cast<double>(pairs_for(300)) / (300 * 10);
  EXPECT_NEAR(large, small, 1e-9);  // 10 triplets -> 100: exactly 10x the pairs
}

}  // namespace
}  // namespace motionsim
