#pragma once
// The MAP of one sorted pool under many weightings (the bootstrap: the same
// pool, one weighting per replicate), bit for bit equal to
// mean_average_precision_sorted on each weighting.
//
// mean_average_precision_sorted drops the weight-0 scores, then walks from
// each query outward in blocks: the maximal runs, in walk order, of
// neighbours of one set, each handed whole (its total weight) to the rank
// arithmetic. The walk order is a merge of the two sides by distance (left
// first on equal distance); dropping scores keeps the relative order of the
// others. So a query's blocks under any weighting are its blocks in the FULL
// pool with the weight-0 blocks removed and neighbouring blocks of one set
// merged. MapWalkPlan records, once, each query's full-pool blocks as the
// walk's (left, right) cursor after each block; a weighting then costs one
// prefix sum of the weights and O(1) per block (two prefix-sum lookups, no
// data-dependent branch), no filtering, no search, no allocation once the
// workspace has grown.
//
// Memory is bounded: at most `max_boundaries` cursors (8 bytes each) are
// stored over all queries (at most max_boundaries / size per query); a query
// whose walk goes past its stored blocks continues with the full-pool block
// search, on the fly. The default budget (256 MB) holds every block of the
// pools of a library of thousands of takes, so their bootstraps do not fall
// off a cliff onto the on-the-fly search. Pools with a non-finite score are
// not planned: the plan then calls mean_average_precision_sorted itself.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace motionsim::detail {

// Per-thread scratch of MapWalkPlan::mean_average_precision; it grows to the
// largest pool and weight total seen and is then reused.
struct MapWorkspace {
  std::vector<long long> prefix;  // prefix sums of the weights
  std::vector<double>
      harmonic;  // harmonic[k] = 1 + 1/2 + ... + 1/k, the same recurrence as the walk's
  std::vector<long long> note_other, note_own;  // one query's walk, see complete_walk
  std::vector<std::int32_t> present;            // the scores of weight > 0
};

class MapWalkPlan {
 public:
  static constexpr std::size_t kDefaultMaxBoundaries = 32'000'000;  // 256 MB

  // `values` ascending, `in_a` 0 or 1 per score (as mean_average_precision_sorted).
  MapWalkPlan(std::span<const double> values, std::span<const std::uint8_t> in_a,
              std::size_t max_boundaries = kDefaultMaxBoundaries);

  // Equals mean_average_precision_sorted(values, in_a, weights) bit for bit
  // (NaN when every weight is <= 0). `weights` has one entry per score.
  double mean_average_precision(std::span<const int> weights, MapWorkspace& workspace) const;

  std::size_t size() const { return values_.size(); }
  // Stored cursors over all queries, and the queries whose stored blocks
  // stop before the end of their walk (they continue on the fly).
  std::size_t boundary_count() const { return boundaries_.size(); }
  std::size_t truncated_queries() const;
  bool planned() const { return planned_; }

 private:
  // The walk's cursor after a block: the scores walked so far on the left
  // start at `left_end` (the next left score is left_end - 1), on the right
  // they end before `right`. Walked weight = prefix[right] - prefix[left_end]
  // (the query itself included).
  struct Boundary {
    std::uint32_t left_end;
    std::uint32_t right;
  };

  // One full-pool block of query p from cursor (left, right), as the walk of
  // mean_average_precision_sorted finds it; returns the block's set.
  int advance(std::int64_t p, std::int64_t& left, std::int64_t& right) const;

  // The precision sum of query p from its stored blocks when they cover its
  // whole walk; `copies` (< n) own copies already taken.
  double complete_walk(std::int64_t p, long long n, long long copies, double precision_sum,
                       std::span<const long long> prefix, std::span<const double> harmonic,
                       MapWorkspace& workspace) const;

  std::vector<double> values_;
  std::vector<std::uint8_t> in_a_;
  std::vector<std::int32_t> run_begin_, run_end_;  // runs of consecutive scores of one set
  // Query p's are [offset_[p], offset_[p + 1]): the first of p's set, then
  // alternating.
  std::vector<Boundary> boundaries_;
  std::vector<std::size_t> offset_;
  std::vector<std::uint8_t> complete_;  // query p's stored blocks reach the end of its walk
  std::size_t max_blocks_ = 0;          // the longest stored block list
  bool planned_ = false;
};

}  // namespace motionsim::detail
