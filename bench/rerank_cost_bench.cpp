// What one shortlisted clip of a two-stage query (`--rerank METRIC`) costs,
// part by part, on a real library index (issue 22 point 1), and the ceiling
// those costs put on the pruned query's speed-up over the brute force.
//
//   motionsim_rerank_cost_bench LIB.msidx [--rerank METRIC] [--queries Q] [--repeat R]
//       [--band F] [-k K] [--score-repeat R2]
//
// One thread. Q queries spread evenly over the library's clips (each
// excluding itself), R runs of each loop (best kept). Per query:
//  - DTW: the full DTW of every candidate (its cells and path, what the
//    brute force computes per clip: ClipEngine::alignment),
//  - distance: the aligned distance of that path (detail::aligned_distance),
//  - score: the rerank's score of each of the shortlist's clips (the
//    shortlist_size(k) nearest: detail::correlations_of, with the query's
//    ScoringClip built once per query, as search_library_reranks does),
//  - query: that ScoringClip.
// The brute force computes N DTWs and distances and S scores; a pruned
// query at least S of each (its shortlist is S exact distances and paths),
// so even with bounds that cost nothing
//   speed-up <= (N (DTW + dist) + S score) / (S (DTW + dist) + S score),
// with the per-clip means of the candidates (brute) and of the shortlist
// (pruned); printed per query and over all. --score-repeat R2 runs the
// scoring loop R2 times instead of R (for a profile of the scores).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "motionsim/core/error.h"
#include "motionsim/metrics/metric.h"
#include "motionsim/metrics/scoring_clip.h"
#include "motionsim/search/motion_index.h"
#include "motionsim/search/search.h"
#include "motionsim/search/search_library.h"
#include "search/clip_engine.h"
#include "search/rerank.h"
#include "search/search_engine.h"

namespace {

using namespace motionsim;
using Clock = std::chrono::steady_clock;

struct Args {
  std::string index;
  Metric rerank = *Metric::parse("kendall-displacement");
  int queries = 10;
  int repeat = 3;
  double band = 0.1;
  int k = 10;
  int score_repeat = 0;  // 0: repeat
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(
      stderr,
      "rerank_cost_bench: %s\nusage: motionsim_rerank_cost_bench LIB.msidx "
      "[--rerank METRIC] [--queries Q] [--repeat R] [--band F] [-k K] [--score-repeat R2]\n",
      why.c_str());
  std::exit(2);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(s + " needs a value");
      return argv[++i];
    };
    if (s == "--rerank") {
      const std::optional<Metric> m = Metric::parse(value());
      if (!m || !m->is_correlation()) usage("not a correlation metric: " + std::string(argv[i]));
      a.rerank = *m;
    } else if (s == "--queries") {
      a.queries = std::atoi(value().c_str());
    } else if (s == "--repeat") {
      a.repeat = std::atoi(value().c_str());
    } else if (s == "--band") {
      a.band = std::atof(value().c_str());
    } else if (s == "--score-repeat") {
      a.score_repeat = std::atoi(value().c_str());
    } else if (s == "-k") {
      a.k = std::atoi(value().c_str());
    } else if (!s.empty() && s[0] != '-' && a.index.empty()) {
      a.index = s;
    } else {
      usage("unknown argument " + s);
    }
  }
  if (a.index.empty()) usage("no index given");
  if (a.queries < 1 || a.repeat < 1 || a.k < 1) usage("--queries, --repeat and -k must be >= 1");
  return a;
}

// The best of `repeat` runs of f(), in seconds.
template <class F>
double best_of(int repeat, F&& f) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < repeat; ++r) {
    const auto start = Clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
  }
  return best;
}

struct Costs {
  double dtw = 0, distance = 0;              // per candidate, seconds
  double dtw_short = 0, distance_short = 0;  // per shortlisted clip
  double score = 0;                          // per shortlisted clip
  double query = 0;                          // the query's ScoringClip, once
  std::size_t candidates = 0, shortlist = 0;

  double ceiling() const {
    const double n = static_cast<double>(candidates);
    const double s = static_cast<double>(shortlist);
    const double brute = n * (dtw + distance) + s * score + query;
    const double pruned = s * (dtw_short + distance_short) + s * score + query;
    return brute / pruned;
  }
};

void print(const char* label, const Costs& c) {
  std::printf("%-14s %5zu %4zu %8.1f %7.1f %8.1f %7.1f %7.1f %7.1f %7.2f\n", label, c.candidates,
              c.shortlist, 1e6 * c.dtw, 1e6 * c.distance, 1e6 * c.dtw_short, 1e6 * c.distance_short,
              1e6 * c.score, 1e6 * c.query, c.ceiling());
}

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parse(argc, argv);
  const MotionIndex index = MotionIndex::open(args.index);
  index.verify();  // checksums paid once, outside the timings
  const SearchLibrary library(index);
  const std::size_t clips = index.clip_count();

  SearchOptions options;
  options.k = args.k;
  options.band = args.band;
  options.threads = 1;
  options.prune = false;
  const auto shortlist = static_cast<std::size_t>(shortlist_size(options));
  const Metric metrics[] = {args.rerank};
  std::printf(
      "library %s: %zu clips, %d queries, k %d (shortlist %zu), band %.3g, by angular, rerank %s, "
      "1 thread, best of %d\n\n",
      args.index.c_str(), clips, args.queries, args.k, shortlist, args.band,
      args.rerank.name().c_str(), args.repeat);
  std::printf("%-14s %5s %4s %8s %7s %8s %7s %7s %7s %7s\n", "query", "N", "S", "dtw_us", "dist_us",
              "dtwS_us", "distS_us", "score_us", "query_us", "ceiling");

  Costs total;
  for (int qi = 0; qi < args.queries; ++qi) {
    const int q = static_cast<int>((2 * static_cast<std::size_t>(qi) + 1) * clips /
                                   (2 * static_cast<std::size_t>(args.queries)));
    const ClipView& query = library.features(static_cast<std::size_t>(q));
    detail::check_euler(query, args.rerank);
    options.exclude = {q};
    detail::clip_mode::ClipEngine engine(query, library, options);
    std::vector<int> candidates;
    for (int c = 0; c < static_cast<int>(clips); ++c)
      if (c != q) candidates.push_back(c);

    Costs costs;
    costs.candidates = candidates.size();
    std::vector<std::vector<int>> paths(clips);
    std::vector<double> time_dtw(clips), time_distance(clips), distance(clips);
    for (const int c : candidates) {
      const ClipView& clip = library.features(static_cast<std::size_t>(c));
      time_dtw[c] = best_of(args.repeat, [&] { paths[c] = engine.alignment(c); });
      time_distance[c] = best_of(args.repeat, [&] {
        distance[c] = detail::aligned_distance(clip, query, paths[c], options.by);
      });
      costs.dtw += time_dtw[c];
      costs.distance += time_distance[c];
    }
    costs.dtw /= static_cast<double>(candidates.size());
    costs.distance /= static_cast<double>(candidates.size());

    // The shortlist: the nearest by distance (ties: clip index).
    std::vector<int> order = candidates;
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return distance[a] < distance[b]; });
    order.resize(std::min(shortlist, order.size()));
    costs.shortlist = order.size();

    const PoseTrack query_track = clip_track(query);
    std::optional<ScoringClip> query_scoring;
    costs.query = best_of(args.repeat, [&] { query_scoring.emplace(query_track, metrics); });
    double checksum = 0;
    for (const int c : order) {
      costs.dtw_short += time_dtw[c];
      costs.distance_short += time_distance[c];
      const ClipView& clip = library.features(static_cast<std::size_t>(c));
      costs.score += best_of(args.score_repeat > 0 ? args.score_repeat : args.repeat, [&] {
        checksum +=
            detail::correlations_of(clip, paths[c], query_track, metrics, &*query_scoring).front();
      });
    }
    const auto s = static_cast<double>(order.size());
    costs.dtw_short /= s;
    costs.distance_short /= s;
    costs.score /= s;
    if (!(checksum == checksum)) std::printf("(a score is NaN)\n");

    char label[32];
    std::snprintf(label, sizeof label, "clip %d", q);
    print(label, costs);
    total.candidates = costs.candidates;
    total.shortlist = costs.shortlist;
    for (double Costs::*part : {&Costs::dtw, &Costs::distance, &Costs::dtw_short,
                                &Costs::distance_short, &Costs::score, &Costs::query}) {
      total.*part += costs.*part / args.queries;
    }
  }
  std::printf("\n");
  print("(mean)", total);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "rerank_cost_bench: %s\n", e.what());
  return 1;
}
