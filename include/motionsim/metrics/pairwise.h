#pragma once
// Scoring many pairs of clips, each exactly as compare_motions scores it: the
// all-pairs matrix of a library, a block of queries x library, or any batch
// of pairs (the unit of work motionsim.distributed sends to a cluster).
// Scores are written by pair index, so they depend neither on the thread
// count nor on how the pairs are split into batches.
//
// Orientation: matrix entry (row, column) is the column clip brought onto the
// row clip, compare_motions(column clip, row clip): the row clip plays the
// query, as library search scores a library clip against its query.

#include <span>
#include <string>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/metrics/compare.h"
#include "motionsim/skeleton/joint_map.h"

namespace motionsim {

// A clip as the pairwise functions borrow it.
struct PairwiseClip {
  const Motion* motion = nullptr;
  std::string source;           // names the clip in error messages (its path)
  JointMapOverrides joint_map;  // resolves the paper's joints on its rig
};

// One pair: clip `a` brought onto clip `b` (compare_motions(a, b)).
struct ClipPairIndex {
  int a = 0;
  int b = 0;
  friend bool operator==(const ClipPairIndex&, const ClipPairIndex&) = default;
};

// Throws Error(kIncompatible) naming the clip when it lacks a joint that
// `options.joints` selects (and Error(kInvalidArgument) for an empty selection): the
// check a batch can make on each clip once, before scoring its pairs.
void check_pairwise_clip(const PairwiseClip& clip, const CompareOptions& options);

// Scores of `pairs`, metric-minor: out[p * M + k] is
// compare_motions(clips[a], clips[b], options).scores[k].score, M the number
// of metrics (options.metrics, or all 19). The pairs run in parallel on
// oneTBB (the caller's tbb::global_control limits the threads). Throws
// Error(kInvalidArgument) for a clip index out of range, and otherwise what
// compare_motions throws, for the first failing pair in pair order.
std::vector<double> score_clip_pairs(std::span<const PairwiseClip> clips,
                                     std::span<const ClipPairIndex> pairs,
                                     const CompareOptions& options);

// The pairs of an n x n matrix in row-major order, as {a = column, b = row}:
// with `symmetric`, only the entries on and above the diagonal (column >=
// row, n (n + 1) / 2 pairs, a clip against itself included); otherwise all
// n * n.
std::vector<ClipPairIndex> matrix_pairs(int n, bool symmetric);

// The n x n matrix of one metric (options.metrics must name exactly one),
// row-major: entry (i, j) = compare_motions(clips[j], clips[i]). With
// `symmetric`, the entries above the diagonal are computed and mirrored
// below it (entry (j, i) = entry (i, j) for j > i).
std::vector<double> pairwise_matrix(std::span<const PairwiseClip> clips,
                                    const CompareOptions& options, bool symmetric = true);

// The queries x library block of one metric, row-major: entry (q, l) =
// compare_motions(library[l], queries[q]).
std::vector<double> pairwise_block(std::span<const PairwiseClip> queries,
                                   std::span<const PairwiseClip> library,
                                   const CompareOptions& options);

}  // namespace motionsim
