// The retrieval benchmark (jobs/retrieval_job.h) on a small index of
// generated takes with known labels (3 movements x 4 takes): counts, the
// rankings against what the search job returns for the same queries, the
// measures recomputed here from those lists, determinism across threads,
// the stratified sample, the bootstrap, and the refusals.

#include "motionsim/jobs/retrieval_job.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "motionsim/core/error.h"
#include "motionsim/eval/takes.h"
#include "motionsim/jobs/index_jobs.h"
#include "motionsim/jobs/search_job.h"
#include "motionsim/jobs/synth_job.h"
#include "support/test_data.h"

namespace motionsim::testing {
namespace {

class RetrievalJob : public ::testing::Test {
 protected:
  // 3 generated movements x 4 takes into `folder`, indexed into `index`.
  static void build_takes_index(const std::string& folder, const std::string& index) {
    SynthRequest synth;
    synth.out_dir = folder;
    synth.synth.movements = 3;
    synth.synth.frames = 60;
    synth.takes = 4;
    run_synth(synth);
    IndexBuildRequest build;
    build.paths = {folder};
    build.output = index;
    run_index_build(build);
  }
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    build_takes_index(dir_->file("takes"), index_path());
    for (const auto& entry : std::filesystem::directory_iterator(dir_->file("takes"))) {
      if (entry.path().extension() == ".bvh") files_.push_back(entry.path().filename().string());
    }
    std::sort(files_.begin(), files_.end());
    // movement: the generated movement (every ranking is perfect on these
    // takes); mixed: three labels dealt round the files, each holding takes
    // of every movement, so the rankings score between 0 and 1 and their
    // order matters; other: one label for all.
    std::string manifest = "file,movement,mixed,other\n";
    for (std::size_t i = 0; i < files_.size(); ++i) {
      manifest += files_[i] + "," + movement_of(files_[i]) + "," + mixed_label(i) + ",same\n";
    }
    write_text_file(labels_path(), manifest);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string mixed_label(std::size_t file) { return std::string(1, char('A' + file % 3)); }
  static std::string index_path() { return dir_->file("lib.msidx"); }
  static std::string labels_path() { return dir_->file("labels.csv"); }
  static RetrievalRequest request() {
    RetrievalRequest r;
    r.index = index_path();
    r.labels = labels_path();
    r.k = 3;
    r.bootstrap = 200;
    return r;
  }
  static const RankingRetrieval& ranking(const RetrievalResult& result, const std::string& name) {
    for (const RankingRetrieval& r : result.rankings)
      if (r.name == name) return r;
    throw std::runtime_error("no ranking " + name);
  }
  static TempDir* dir_;
  static std::vector<std::string> files_;
};
TempDir* RetrievalJob::dir_ = nullptr;
std::vector<std::string> RetrievalJob::files_;

TEST_F(RetrievalJob, CountsAndRankings) {
  ASSERT_EQ(files_.size(), 12u);
  const RetrievalResult result = run_retrieval(request());
  EXPECT_EQ(result.clips, 12u);
  EXPECT_EQ(result.labelled, 12u);
  EXPECT_EQ(result.queries, 12u);
  EXPECT_FALSE(result.sampled);
  EXPECT_EQ(result.classes, 3u);
  EXPECT_EQ(result.k, 3);
  EXPECT_EQ(result.shortlist, 15);  // search.h's default, 5 x k
  ASSERT_EQ(result.rankings.size(), 17u);
  EXPECT_EQ(result.rankings[0].name, "angular");
  EXPECT_EQ(result.rankings[1].name, "position");
  EXPECT_EQ(result.rankings[2].name, "rerank:pearson-euler");
  for (const RankingRetrieval& r : result.rankings) {
    ASSERT_EQ(r.classes.size(), 3u);
    for (const ClassRetrieval& c : r.classes) {
      EXPECT_EQ(c.clips, 4);
      EXPECT_EQ(c.queries, 4);
    }
  }
  EXPECT_TRUE(result.warnings.empty());
}

// The measures recomputed from the search job's own answers for every
// query: the angular, position and a rerank ranking are what `search`
// returns, and the means are over queries.
TEST_F(RetrievalJob, RankingsAreWhatSearchReturns) {
  const SearchIndex index(index_path());
  for (const std::string column : {"movement", "mixed"}) {
    SCOPED_TRACE(column);
    RetrievalRequest request_ = request();
    request_.label_column = column;
    const RetrievalResult result = run_retrieval(request_);
    std::map<std::string, std::string> label_of;
    for (std::size_t i = 0; i < files_.size(); ++i)
      label_of[files_[i]] = column == "movement" ? movement_of(files_[i]) : mixed_label(i);
    auto label = [&](const std::string& path) {
      return label_of.at(std::filesystem::path(path).filename().string());
    };
    struct Case {
      std::string name;
      SearchRequest search;
    };
    std::vector<Case> cases(3);
    cases[0].name = "angular";
    cases[1].name = "position";
    cases[1].search.by = "position";
    cases[2].name = "rerank:kendall-displacement";
    cases[2].search.rerank = "kendall-displacement";
    for (Case& c : cases) {
      SCOPED_TRACE(c.name);
      c.search.k = 3;
      double precision = 0.0, recall = 0.0, map = 0.0;
      std::map<std::string, double> class_map;
      for (std::size_t q = 0; q < index.size(); ++q) {
        const SearchReport report = index.search(index.query_clip(q), c.search);
        const std::string own = label(report.query);
        // 3 relevant clips per query (4 per label less itself), cutoff 3.
        int hits = 0;
        double ap = 0.0;
        for (std::size_t r = 0; r < report.results.size(); ++r) {
          if (label(report.results[r].path) != own) continue;
          ++hits;
          ap += static_cast<double>(hits) / static_cast<double>(r + 1);
        }
        precision += hits / 3.0;
        recall += hits / 3.0;
        map += ap / 3.0;
        class_map[own] += ap / 3.0 / 4.0;
      }
      const RankingRetrieval& got = ranking(result, c.name);
      EXPECT_NEAR(got.precision.value, precision / 12.0, 1e-12);
      EXPECT_NEAR(got.recall.value, recall / 12.0, 1e-12);
      EXPECT_NEAR(got.map.value, map / 12.0, 1e-12);
      if (column == "mixed") {
        EXPECT_LT(got.map.value, 0.9);  // not a trivially perfect ranking
        EXPECT_GT(got.map.value, 0.0);
      }
      for (const ClassRetrieval& cls : got.classes)
        EXPECT_NEAR(cls.map, class_map.at(cls.label), 1e-12) << cls.label;
    }
  }
}

TEST_F(RetrievalJob, DeterministicWhateverTheThreads) {
  RetrievalRequest one = request();
  one.label_column = "mixed";
  one.threads = 1;
  RetrievalRequest two = one;
  two.threads = 2;
  RetrievalResult a = run_retrieval(one);
  RetrievalResult b = run_retrieval(two);
  a.seconds = b.seconds = 0.0;
  EXPECT_EQ(retrieval_json(a), retrieval_json(b));
}

TEST_F(RetrievalJob, BootstrapIntervalsAndTurningThemOff) {
  RetrievalRequest mixed = request();
  mixed.label_column = "mixed";
  const RetrievalResult with = run_retrieval(mixed);
  for (const RankingRetrieval& r : with.rankings) {
    for (const RetrievalValue* v : {&r.precision, &r.recall, &r.map}) {
      ASSERT_TRUE(std::isfinite(v->ci.low)) << r.name;
      EXPECT_LE(v->ci.low, v->ci.high);
      // Resampling 3 classes: each replicate mean lies between the lowest
      // and highest class mean, so the interval does too.
      EXPECT_GE(v->ci.low, 0.0);
      EXPECT_LE(v->ci.high, 1.0);
    }
    double lowest = 1.0, highest = 0.0;
    for (const ClassRetrieval& c : r.classes) {
      lowest = std::min(lowest, c.map);
      highest = std::max(highest, c.map);
    }
    EXPECT_GE(r.map.ci.low, lowest - 1e-12) << r.name;
    EXPECT_LE(r.map.ci.high, highest + 1e-12) << r.name;
  }
  RetrievalRequest off = mixed;
  off.bootstrap = 0;
  const RetrievalResult without = run_retrieval(off);
  EXPECT_TRUE(std::isnan(without.rankings[0].map.ci.low));
  EXPECT_EQ(without.rankings[0].map.value, with.rankings[0].map.value);
  const nlohmann::json json = nlohmann::json::parse(retrieval_json(without));
  EXPECT_TRUE(json["rankings"][0]["map"]["low"].is_null());
}

TEST_F(RetrievalJob, StratifiedSampleIsSeeded) {
  RetrievalRequest r = request();
  r.queries = 6;
  r.bootstrap = 0;
  const RetrievalResult a = run_retrieval(r);
  EXPECT_EQ(a.queries, 6u);
  EXPECT_TRUE(a.sampled);
  for (const ClassRetrieval& c : a.rankings[0].classes) EXPECT_EQ(c.queries, 2) << c.label;
  // The queries named: two takes of each movement.
  ASSERT_EQ(a.query_clips.size(), 6u);
  std::map<std::string, int> per_movement;
  for (const std::string& name : a.query_clips) ++per_movement[movement_of(name)];
  for (const auto& [movement, count] : per_movement) EXPECT_EQ(count, 2) << movement;
  EXPECT_EQ(per_movement.size(), 3u);
  RetrievalResult again = run_retrieval(r);
  RetrievalResult first = a;
  first.seconds = again.seconds = 0.0;
  EXPECT_EQ(retrieval_json(first), retrieval_json(again));
  // More queries than clips: every clip.
  r.queries = 100;
  EXPECT_EQ(run_retrieval(r).queries, 12u);
}

TEST_F(RetrievalJob, OneClassEverywhere) {
  // Every clip relevant to every query: precision, recall at k = 3 of 11
  // relevant, and MAP are 1, 3/11 and 1.
  RetrievalRequest r = request();
  r.label_column = "other";
  r.bootstrap = 0;
  const RetrievalResult result = run_retrieval(r);
  EXPECT_EQ(result.classes, 1u);
  for (const RankingRetrieval& ranking : result.rankings) {
    EXPECT_DOUBLE_EQ(ranking.precision.value, 1.0) << ranking.name;
    EXPECT_DOUBLE_EQ(ranking.recall.value, 3.0 / 11.0) << ranking.name;
    EXPECT_DOUBLE_EQ(ranking.map.value, 1.0) << ranking.name;
  }
}

TEST_F(RetrievalJob, RefusesABadRequestInFieldTerms) {
  RetrievalRequest r = request();
  r.k = 0;
  r.shortlist = -1;
  r.queries = 0;
  r.bootstrap = -2;
  r.band = -0.5;
  r.threads = -1;
  std::set<std::string> fields;
  for (const RequestProblem& p : r.validate()) fields.insert(p.field);
  EXPECT_EQ(fields,
            (std::set<std::string>{"k", "shortlist", "queries", "band", "bootstrap", "threads"}));
  EXPECT_THROW(run_retrieval(r), Error);
  RetrievalRequest empty;
  std::set<std::string> missing;
  for (const RequestProblem& p : empty.validate()) missing.insert(p.field);
  EXPECT_EQ(missing, (std::set<std::string>{"index", "labels"}));
}

TEST_F(RetrievalJob, RefusesABadColumnNamingTheManifest) {
  RetrievalRequest r = request();
  r.label_column = "nope";
  try {
    run_retrieval(r);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kCorruptInput);
    EXPECT_NE(std::string(e.what()).find("nope"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("labels.csv"), std::string::npos) << e.what();
  }
}

TEST_F(RetrievalJob, UnlabelledClipsAreRefusedOrLeftOut) {
  // A manifest without the first file, and with a file the index lacks.
  std::string text = "file,movement\n";
  for (std::size_t i = 1; i < files_.size(); ++i)
    text += files_[i] + "," + movement_of(files_[i]) + "\n";
  text += "not_in_index_01.bvh,Ghost\n";
  write_text_file(dir_->file("partial.csv"), text);
  RetrievalRequest r = request();
  r.labels = dir_->file("partial.csv");
  r.bootstrap = 0;
  try {
    run_retrieval(r);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kCorruptInput);
    EXPECT_NE(std::string(e.what()).find(files_[0]), std::string::npos) << e.what();
  }
  r.ignore_unlabelled = true;
  const RetrievalResult result = run_retrieval(r);
  EXPECT_EQ(result.labelled, 11u);
  EXPECT_EQ(result.queries, 11u);
  EXPECT_FALSE(result.warnings.empty());
  // The unlabelled clip is never a candidate: with one class of 3 clips,
  // each of its queries has 2 relevant clips.
  for (const RankingRetrieval& ranking : result.rankings) {
    for (const ClassRetrieval& c : ranking.classes) {
      if (c.label == movement_of(files_[0])) {
        EXPECT_EQ(c.clips, 3);
      }
    }
  }
}

TEST_F(RetrievalJob, AClassOfOneClipIsNoQueryButStaysACandidate) {
  std::string text = "file,movement\n" + files_[0] + ",Solo\n";
  for (std::size_t i = 1; i < files_.size(); ++i)
    text += files_[i] + "," + movement_of(files_[i]) + "\n";
  write_text_file(dir_->file("solo.csv"), text);
  RetrievalRequest r = request();
  r.labels = dir_->file("solo.csv");
  r.bootstrap = 0;
  const RetrievalResult result = run_retrieval(r);
  EXPECT_EQ(result.labelled, 12u);
  EXPECT_EQ(result.queries, 11u);
  EXPECT_EQ(result.classes, 3u);
  ASSERT_EQ(result.warnings.size(), 1u);
  EXPECT_EQ(result.warnings[0].kind, "single-clip-class");
  EXPECT_EQ(result.warnings[0].names, std::vector<std::string>{"Solo"});
  EXPECT_EQ(std::count(result.query_clips.begin(), result.query_clips.end(),
                       std::filesystem::path(files_[0]).stem().string()),
            0);
}

TEST_F(RetrievalJob, DocumentsCarryEveryRanking) {
  const RetrievalResult result = run_retrieval(request());
  const nlohmann::json json = nlohmann::json::parse(retrieval_json(result));
  EXPECT_EQ(json["rankings"].size(), 17u);
  EXPECT_EQ(json["queries"], 12);
  EXPECT_EQ(json["rankings"][0]["classes"].size(), 3u);
  const std::string text = retrieval_text(result);
  EXPECT_NE(text.find("rerank:kendall-displacement"), std::string::npos);
  EXPECT_NE(text.find("MAP@3 by class"), std::string::npos);
  const std::string html = retrieval_html(result);
  EXPECT_NE(html.find("<details>"), std::string::npos);
  write_retrieval_report(result, dir_->file("report"));
  for (const char* name : {"retrieval.json", "retrieval.txt", "report.html"})
    EXPECT_TRUE(std::filesystem::exists(dir_->path() / "report" / name)) << name;
}

// The three steps the distributed run takes: the queries scored in ranges,
// in any order and on their own index, then finished, give run_retrieval's
// result (its document without the run's seconds).
TEST_F(RetrievalJob, PlanScoreInRangesAndFinishIsTheRun) {
  RetrievalRequest r = request();
  r.label_column = "mixed";  // rankings between 0 and 1, so that the order matters
  r.queries = 9;
  RetrievalResult whole = run_retrieval(r);
  const SearchIndex index(r.index);
  const RetrievalPlan plan = plan_retrieval(r, index);
  ASSERT_EQ(plan.work.queries.size(), 9u);
  std::vector<QueryRetrieval> scores(9);
  for (std::size_t begin : {6u, 0u, 4u}) {  // [6, 9), [0, 4), [4, 6), each on an index of its own
    const std::size_t end = begin == 6 ? 9 : begin == 0 ? 4 : 6;
    const SearchIndex own(r.index);
    const std::vector<QueryRetrieval> part = score_retrieval_queries(plan.work, own, begin, end, 1);
    ASSERT_EQ(part.size(), end - begin);
    std::copy(part.begin(), part.end(), scores.begin() + static_cast<std::ptrdiff_t>(begin));
  }
  RetrievalResult finished = finish_retrieval(plan, scores);
  finished.seconds = whole.seconds = 0.0;
  EXPECT_EQ(retrieval_json(finished), retrieval_json(whole));
}

TEST_F(RetrievalJob, ScoringRefusesARangeOrAnIndexNotOfThePlan) {
  const SearchIndex index(index_path());
  const RetrievalPlan plan = plan_retrieval(request(), index);
  EXPECT_THROW(score_retrieval_queries(plan.work, index, 3, 13, 1), Error);
  EXPECT_THROW(score_retrieval_queries(plan.work, index, 5, 4, 1), Error);
  // Another index of the same size: its clips' paths differ.
  build_takes_index(dir_->file("other_takes"), dir_->file("other.msidx"));
  const SearchIndex other(dir_->file("other.msidx"));
  ASSERT_EQ(other.size(), index.size());
  try {
    score_retrieval_queries(plan.work, other, 0, 1, 1);
    ADD_FAILURE() << "work of another index accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIncompatible);
    EXPECT_NE(std::string(e.what()).find("another index"), std::string::npos) << e.what();
  }
  // Work that would read outside the index or its classes (it may come
  // from another process).
  RetrievalWork bad = plan.work;
  bad.queries.back() = 12;
  EXPECT_THROW(score_retrieval_queries(bad, index, 0, 1, 1), Error);
  bad = plan.work;
  bad.class_of_clip[0] = 3;
  EXPECT_THROW(score_retrieval_queries(bad, index, 0, 1, 1), Error);
  bad = plan.work;
  bad.shortlist = 1;
  EXPECT_THROW(score_retrieval_queries(bad, index, 0, 1, 1), Error);
  // Finishing needs every query with every ranking.
  std::vector<QueryRetrieval> scores =
      score_retrieval_queries(plan.work, index, 0, plan.work.queries.size(), 1);
  EXPECT_NO_THROW(finish_retrieval(plan, scores));
  scores.back().pop_back();
  EXPECT_THROW(finish_retrieval(plan, scores), Error);
  scores.pop_back();
  EXPECT_THROW(finish_retrieval(plan, scores), Error);
}

}  // namespace
}  // namespace motionsim::testing
