#include "motionsim/report/table1.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace motionsim {
namespace {

// Two movements and one metric, every score a number that tells where it
// came from: set s, member i scores 100 s + i; the raw score of pair p is -p.
EvaluationResult labelled_result() {
  EvaluationResult result;
  result.sets = build_pair_sets(2);
  result.movements = {{"Walk", {"Walk_01", "Walk_02", "Walk_03"}, {}},
                      {"Run", {"Run_01", "Run_02", "Run_03"}, {}}};
  for (int m = 0; m < 2; ++m) {
    std::array<std::string, kClipsPerTriplet> names;
    for (int c = 0; c < kClipsPerTriplet; ++c)
      names[c] = result.movements[m].name + "#" + std::to_string(c);
    result.clip_names.push_back(names);
  }
  MetricResult metric;
  metric.metric = *Metric::parse("kendall-euler");
  for (PairSet set : kAllPairSets) {
    const int s = static_cast<int>(set);
    for (std::size_t i = 0; i < result.sets.of(set).size(); ++i)
      metric.scores[s].push_back(100.0 * s + i);
  }
  for (std::size_t p = 0; p < result.sets.pairs.size(); ++p)
    metric.raw.push_back(-static_cast<double>(p));
  result.metrics.push_back(metric);
  return result;
}

TEST(ScoreRecords, OnePerMemberOfEverySetInOrder) {
  const EvaluationResult result = labelled_result();
  const std::vector<ScoreRecord> records = score_records(result);
  // 6m + 9m + 36m + 4 C(m, 2) for m = 2.
  ASSERT_EQ(records.size(), 12u + 18u + 72u + 4u);
  std::size_t k = 0;
  for (PairSet set : kAllPairSets) {
    const std::vector<int>& members = result.sets.of(set);
    for (std::size_t i = 0; i < members.size(); ++i, ++k) {
      const ScoreRecord& r = records[k];
      const ClipPair& pair = result.sets.pairs[members[i]];
      EXPECT_EQ(r.set, set);
      EXPECT_EQ(r.metric, "kendall-euler");
      EXPECT_EQ(r.a, result.clip_name(pair.a));
      EXPECT_EQ(r.b, result.clip_name(pair.b));
      EXPECT_EQ(r.score, 100.0 * static_cast<int>(set) + i);
      EXPECT_EQ(r.raw_score, -static_cast<double>(members[i]));
    }
  }
}

TEST(ScoreRecords, AreTheRowsOfTheCsv) {
  const EvaluationResult result = labelled_result();
  const std::vector<ScoreRecord> records = score_records(result);
  std::istringstream csv(scores_csv(result));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "set,a,b,metric,score,raw_score");
  for (const ScoreRecord& r : records) {
    ASSERT_TRUE(std::getline(csv, line));
    std::ostringstream expected;
    expected.precision(17);
    expected << pair_set_name(r.set) << ',' << r.a << ',' << r.b << ',' << r.metric << ','
             << r.score << ',' << r.raw_score;
    EXPECT_EQ(line, expected.str());
  }
  EXPECT_FALSE(std::getline(csv, line));
}

}  // namespace
}  // namespace motionsim
