#pragma once
// The retrieval benchmark by label (`motionsim index evaluate`, docs/search.md
// "Retrieval benchmark"): every labelled clip of an index (or a seeded,
// class-stratified sample) as a query against the rest, ranked by the
// angular and the position distance and by the two-stage rerank (the angular
// shortlist, found once per query, reranked by each of the 15 correlation
// metrics); per ranking, precision@k, recall@k and MAP (AP@k, search/
// retrieval_metrics.h) per class and over all queries, with bootstrap
// intervals that resample classes (eval/bootstrap.h).
//
// Every front end goes through here: the request and its checks, the run,
// the result, its JSON document, its table and its HTML page.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "motionsim/eval/bootstrap.h"
#include "motionsim/eval/labels.h"
#include "motionsim/eval/warnings.h"
#include "motionsim/jobs/request.h"
#include "motionsim/search/retrieval_metrics.h"

namespace motionsim {

class SearchIndex;  // motionsim/jobs/search_job.h

struct RetrievalRequest {
  std::string index;   // the library index (.msidx)
  std::string labels;  // manifest (eval/labels.h)
  std::string label_column = std::string(kDefaultLabelColumn);
  bool ignore_unlabelled = false;  // unlisted clips left out (queries and candidates)
  int k = 10;                      // list length, >= 1
  std::optional<int> shortlist;    // rerank shortlist, >= k; default search.h shortlist_size
  std::optional<int> queries;      // a class-stratified sample of this many queries, >= 1
  std::uint64_t seed = 1;          // the sample and the bootstrap
  std::optional<double> band;      // Sakoe-Chiba band of every ranking's DTW
  int bootstrap = 1000;            // resamples of the classes; 0: no intervals
  int threads = 0;                 // 0: all cores; results do not depend on it

  // Every problem of the request, in field order (empty: valid).
  std::vector<RequestProblem> validate() const;
};

// A mean with its bootstrap interval (NaN bounds without bootstrap).
struct RetrievalValue {
  double value = 0.0;
  ConfidenceInterval ci{std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::quiet_NaN()};
};

struct ClassRetrieval {
  std::string label;
  int clips = 0;    // labelled clips of the class in the index
  int queries = 0;  // of them asked as queries
  double precision = 0.0;
  double recall = 0.0;
  double map = 0.0;
};

struct RankingRetrieval {
  std::string name;  // "angular", "position" or "rerank:<metric>"
  // Means over every query (each query weighs the same), intervals from
  // resampling the classes.
  RetrievalValue precision;
  RetrievalValue recall;
  RetrievalValue map;
  std::vector<ClassRetrieval> classes;  // in label order
};

struct RetrievalResult {
  std::string index;
  std::string labels;
  std::string label_column;
  int k = 0;
  int shortlist = 0;
  std::optional<double> band;
  std::size_t clips = 0;                 // clips of the index
  std::size_t labelled = 0;              // of them labelled (the candidates)
  std::size_t queries = 0;               // asked
  std::size_t classes = 0;               // labels with at least one query
  bool sampled = false;                  // queries is a sample
  std::vector<std::string> query_clips;  // the queries\' clip names, in index order
  int bootstrap = 0;
  std::uint64_t seed = 0;
  std::vector<RankingRetrieval>
      rankings;  // angular, position, then rerank metrics in Table 1 order
  std::vector<EvaluationWarning> warnings;
  double seconds = 0.0;  // the whole run
};

// Progress of the queries: begin(total) once, then advance(1) per query
// answered (from any thread).
struct RetrievalProgress {
  std::function<void(std::size_t)> begin;
  std::function<void(std::size_t)> advance;
};

// Throws Error(kInvalidArgument) listing every problem of the request, the manifest
// reader's and label_takes' errors (naming the manifest), MotionIndex::open's,
// and Error(kCorruptInput) when no class has two labelled clips.
RetrievalResult run_retrieval(const RetrievalRequest& request,
                              const RetrievalProgress* progress = nullptr);

// The same run in three steps, for a front end that spreads the queries
// over machines (the distributed `index evaluate`): plan once, score any
// range of the plan's queries wherever the index is (each query on one
// thread, so the scores do not depend on where or in which order they were
// computed), finish from every query's scores in plan order. run_retrieval
// is these three steps.

// What scoring a query needs besides the index: what a worker is given.
struct RetrievalWork {
  std::size_t clips = 0;             // clips of the index it was planned on
  std::uint64_t clip_digest = 0;     // of their names and frame counts (retrieval_clip_digest)
  int k = 10;                        // list length
  int shortlist = 0;                 // the rerank shortlist
  std::optional<double> band;        // every ranking's DTW band
  int cutoff = 0;                    // entries scored per list: min(k, labelled - 1)
  std::vector<std::string> metrics;  // rerank metrics, in ranking order
  std::vector<int> class_of_clip;    // per index clip; -1: unlabelled (never a candidate)
  std::vector<int> class_size;       // labelled clips per class
  std::vector<int> queries;          // the query clips, in index order
};

// A planned run: its work and its result as far as it is known before any
// query is scored (request, counts, query names, warnings; no rankings).
struct RetrievalPlan {
  RetrievalWork work;
  RetrievalResult result;
  std::vector<std::string> class_labels;  // per class, sorted
};

// A digest of the index's clips (names, source paths, frame counts): the
// index a work was planned on, checked by score_retrieval_queries.
std::uint64_t retrieval_clip_digest(const SearchIndex& index);

// One query's scores per ranking: angular, position, then the reranks in
// RetrievalWork::metrics order.
using QueryRetrieval = std::vector<RetrievalScores>;

// The request checked, the manifest read and matched to the index's clips,
// the queries chosen: run_retrieval's errors.
RetrievalPlan plan_retrieval(const RetrievalRequest& request, const SearchIndex& index);

// The scores of queries [begin, end) of `work` (positions in work.queries),
// `threads` at a time (0: all cores). Throws Error(kInvalidArgument) for a
// range outside the plan's queries and Error(kIncompatible) for work
// planned on another index (other clips, or the same clips in another order).
std::vector<QueryRetrieval> score_retrieval_queries(const RetrievalWork& work,
                                                    const SearchIndex& index, std::size_t begin,
                                                    std::size_t end, int threads,
                                                    const RetrievalProgress* progress = nullptr);

// The result from every query's scores, in plan order (per class, overall,
// bootstrapped). Throws Error(kInvalidArgument) when `scores` does not hold
// one entry per query with one score per ranking. `seconds` is left to the
// caller.
RetrievalResult finish_retrieval(const RetrievalPlan& plan, std::span<const QueryRetrieval> scores);

std::string retrieval_json(const RetrievalResult& result, int indent = 2);
std::string retrieval_text(const RetrievalResult& result);
// A self-contained page (inline CSS, no scripts): the overall table per
// ranking and, folded per ranking, its classes.
std::string retrieval_html(const RetrievalResult& result);
// Writes retrieval.json, retrieval.txt and report.html into `dir` (created
// if missing), each atomically. Throws Error(kOutput) when it cannot.
void write_retrieval_report(const RetrievalResult& result, const std::string& dir);

}  // namespace motionsim
