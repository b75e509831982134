// The jobs' requests: the defaults, and validate() naming every problem by
// its field (never a flag), in one refusal.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "motionsim/core/error.h"
#include "motionsim/jobs/align_job.h"
#include "motionsim/jobs/compare_job.h"
#include "motionsim/jobs/index_jobs.h"
#include "motionsim/jobs/search_job.h"
#include "motionsim/jobs/synth_job.h"
#include "motionsim/jobs/view_job.h"

namespace motionsim {
namespace {

std::vector<std::string> fields(const std::vector<RequestProblem>& problems) {
  std::vector<std::string> out;
  for (const RequestProblem& p : problems) out.push_back(p.field);
  return out;
}

TEST(SearchRequest, DefaultsAreValidAndGiveTheEngineItsDefaults) {
  const SearchRequest request;
  EXPECT_TRUE(request.validate().empty());
  const SearchOptions options = request.options();
  EXPECT_EQ(options.k, 10);
  EXPECT_EQ(options.by, DtwCost::kAngular);
  EXPECT_EQ(options.mode, SearchMode::kClip);
  EXPECT_FALSE(options.band);
  EXPECT_FALSE(options.rerank);
  EXPECT_TRUE(options.prune);
  EXPECT_TRUE(request.exclude_self);
  // The rerank shortlist: 5 x k unless given.
  EXPECT_EQ(shortlist_size(options), 50);
  SearchOptions given = options;
  given.shortlist = 7;
  EXPECT_EQ(shortlist_size(given), 7);
}

TEST(SearchRequest, EveryProblemIsNamedByItsFieldInOneRefusal) {
  SearchRequest request;
  request.k = 0;
  request.by = "velocity";
  request.band = -0.5;
  request.rerank = "angular";  // a distance, not a correlation
  request.shortlist = 0;
  request.subsequence = true;
  request.threads = -2;
  const std::vector<RequestProblem> problems = request.validate();
  EXPECT_EQ(fields(problems), (std::vector<std::string>{"k", "by", "band", "rerank", "shortlist",
                                                        "band", "rerank", "threads"}));
  EXPECT_EQ(problems[0].message, "k must be at least 1, got 0");
  EXPECT_EQ(problems[2].message, "band must be a positive fraction of the longer clip, got -0.5");
  EXPECT_EQ(problems[4].message, "shortlist must be at least k (1), got 0");  // k 0: its own
  EXPECT_EQ(problems[7].message, "threads must be 0 (all cores) or more, got -2");
  for (const RequestProblem& p : problems) EXPECT_EQ(p.message.find("--"), std::string::npos);
  try {
    (void)request.options();
    FAIL() << "options() accepted an invalid request";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
    EXPECT_EQ(e.message().rfind("k must be at least 1, got 0; unknown by 'velocity'", 0), 0u)
        << e.message();
  }
  SearchRequest shortlist_alone;
  shortlist_alone.shortlist = 12;
  EXPECT_EQ(fields(shortlist_alone.validate()), std::vector<std::string>{"shortlist"});
  EXPECT_EQ(shortlist_alone.validate()[0].message, "shortlist needs rerank");
  SearchRequest rerank;
  rerank.rerank = "kendall-displacement";
  rerank.shortlist = 12;
  EXPECT_TRUE(rerank.validate().empty());
  EXPECT_EQ(rerank.options().rerank->name(), "kendall-displacement");
  EXPECT_EQ(shortlist_size(rerank.options()), 12);
  // A shortlist shorter than k could not fill the list: refused, as index
  // evaluate refuses it; one as long as k is the shortest accepted.
  rerank.shortlist = 9;
  ASSERT_EQ(fields(rerank.validate()), std::vector<std::string>{"shortlist"});
  EXPECT_EQ(rerank.validate()[0].message, "shortlist must be at least k (10), got 9");
  rerank.shortlist = 10;
  EXPECT_TRUE(rerank.validate().empty());
}

TEST(SearchJob, NeedsQueriesOrTheIndexsOwnClipsButNotBoth) {
  SearchJob job;
  job.index = "lib.msidx";
  EXPECT_EQ(fields(job.validate()), std::vector<std::string>{"queries"});
  job.queries_from_index = true;
  EXPECT_TRUE(job.validate().empty());
  job.queries = {"q.bvh"};
  EXPECT_EQ(fields(job.validate()), std::vector<std::string>{"queries"});
  job.index.clear();
  EXPECT_EQ(fields(job.validate()), (std::vector<std::string>{"index", "queries"}));
}

TEST(IndexRequests, NameTheirMissingFieldsAndBadThreadCounts) {
  IndexBuildRequest build;
  build.threads = -1;
  EXPECT_EQ(fields(build.validate()), (std::vector<std::string>{"paths", "output", "threads"}));
  build = {};
  build.paths = {"a.bvh"};
  build.output = "lib.msidx";
  EXPECT_TRUE(build.validate().empty());
  IndexAddRequest add;
  EXPECT_EQ(fields(add.validate()), (std::vector<std::string>{"library", "paths"}));
  EXPECT_EQ(fields(IndexInfoRequest{}.validate()), std::vector<std::string>{"index"});
  try {
    (void)run_index_build(IndexBuildRequest{});
    FAIL() << "run_index_build accepted an empty request";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
    EXPECT_EQ(e.message(), "no motion file or folder given; no index file to write given");
  }
}

TEST(CompareAlignViewRequests, CheckTheirNamesAndBands) {
  CompareRequest compare;
  EXPECT_TRUE(compare.validate().empty());
  EXPECT_EQ(compare.options().metrics.size(), 19u);  // empty: all 19
  compare.metrics = {"angular", "nonsense"};
  compare.warp = "linear";
  compare.utw = "cubic";
  compare.band = 0.0;
  EXPECT_EQ(fields(compare.validate()),
            (std::vector<std::string>{"metrics", "warp", "utw", "band"}));
  EXPECT_EQ(compare.validate()[1].message, "unknown warp 'linear' (expected utw, none or dtw)");

  AlignRequest align;
  EXPECT_EQ(align.options().cost, DtwCost::kAngular);
  align.cost = "euler";
  align.band = -1.0;
  EXPECT_EQ(fields(align.validate()), (std::vector<std::string>{"cost", "band"}));

  ViewRequest view;
  EXPECT_EQ(view.options().initial, ViewWarp::kDtw);
  EXPECT_EQ(view.options().dtw.cost, DtwCost::kAngular);
  view.cost = "position";
  EXPECT_EQ(view.options().dtw.cost, DtwCost::kPosition);
  view.warp = "utw2";
  view.cost = "euclid";
  EXPECT_EQ(fields(view.validate()), (std::vector<std::string>{"warp", "cost"}));
}

TEST(SynthRequest, ModeFieldsBelongToTheirMode) {
  SynthRequest synth;
  synth.out_dir = "out";
  EXPECT_TRUE(synth.validate().empty());
  synth.sequences = 2;
  synth.transition_s = 1.0;
  EXPECT_EQ(fields(synth.validate()), (std::vector<std::string>{"sequences", "transition_s"}));
  synth = {};
  synth.out_dir = "out";
  synth.sequence_frames = 1000;
  synth.takes = 4;
  synth.exact_length = true;
  synth.sequences = 0;
  EXPECT_EQ(fields(synth.validate()),
            (std::vector<std::string>{"takes", "exact_length", "sequences"}));
}

}  // namespace
}  // namespace motionsim
