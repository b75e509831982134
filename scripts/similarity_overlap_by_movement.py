#!/usr/bin/env python3
"""Where a metric's similarity overlap comes from (docs/synth.md, "Similarity").

Reads the scores.csv of `motionsim evaluate --report DIR` and, for each metric
asked for, splits the Similar-vs-Dissimilar overlap (docs/evaluation.md, eq. 8)
into the shares of the movements: U counts the (Similar, Dissimilar) score
pairs in the wrong order (ties half), overlap = U / (n_similar n_dissimilar).
Each wrong-order pair is charged once to the Dissimilar pair's two movements
and once to the Similar pair's movement, so both lists sum to the overlap.
Also prints, per movement, the median Similar score, and with --pair A:B the
mean score of the Dissimilar pairs between movements A and B.

    motionsim evaluate TAKES --bootstrap 0 --no-timing --report out
    scripts/similarity_overlap_by_movement.py out/scores.csv \
        --metrics kendall-displacement,angular,position --pair Wave:WaveLow

Movement names are the clip names without the trailing take number (the
default grouping of `evaluate`); a clip "A->B" is named by its input A.
"""
import argparse
import bisect
import collections
import csv
import re
import statistics
import sys

DISTANCES = {"angular", "position", "velocity", "pointcloud"}


def movement(clip):
    return re.sub(r"_?\d+_?$", "", clip.split("->")[0])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scores", help="scores.csv of motionsim evaluate --report")
    parser.add_argument("--metrics", default="kendall-displacement,pearson-matrix,angular,position")
    parser.add_argument("--top", type=int, default=6, help="rows per list")
    parser.add_argument("--pair", action="append", default=[], help="A:B, two movements to compare")
    args = parser.parse_args()
    metrics = args.metrics.split(",")
    similar = collections.defaultdict(list)
    dissimilar = collections.defaultdict(list)
    with open(args.scores, newline="") as f:
        for row in csv.DictReader(f):
            if row["metric"] not in metrics:
                continue
            item = (float(row["score"]), movement(row["a"]), movement(row["b"]))
            if row["set"] == "similar":
                similar[row["metric"]].append(item)
            elif row["set"] == "dissimilar":
                dissimilar[row["metric"]].append(item)
    for metric in metrics:
        s, d = similar[metric], dissimilar[metric]
        if not s or not d:
            print(f"{metric}: no similar or dissimilar scores", file=sys.stderr)
            return 2
        sign = -1.0 if metric in DISTANCES else 1.0  # oriented: higher = more similar
        s_sorted = sorted(sign * x[0] for x in s)
        d_sorted = sorted(sign * x[0] for x in d)
        total = len(s) * len(d)
        by_pair, by_movement = collections.Counter(), collections.Counter()
        u = 0.0
        for score, a, b in d:  # Similar scores below (or tied with) a Dissimilar one
            v = sign * score
            lo, hi = bisect.bisect_left(s_sorted, v), bisect.bisect_right(s_sorted, v)
            k = lo + 0.5 * (hi - lo)
            u += k
            by_pair[" / ".join(sorted((a, b)))] += k
        for score, a, _ in s:  # Dissimilar scores above (or tied with) a Similar one
            v = sign * score
            lo, hi = bisect.bisect_left(d_sorted, v), bisect.bisect_right(d_sorted, v)
            by_movement[a] += len(d_sorted) - hi + 0.5 * (hi - lo)
        print(f"{metric}: similarity overlap {u / total:.4f} ({len(s)} similar, {len(d)} dissimilar pairs)")
        print("  Dissimilar movement pairs scored as similar as Similar pairs:")
        for name, k in by_pair.most_common(args.top):
            print(f"    {k / total:.4f}  {name}")
        print("  Similar pairs scored as dissimilar as Dissimilar pairs, by movement:")
        for name, k in by_movement.most_common(args.top):
            print(f"    {k / total:.4f}  {name}")
        medians = collections.defaultdict(list)
        for score, a, _ in s:
            medians[a].append(score)
        print("  median Similar score: " +
              ", ".join(f"{m} {statistics.median(v):.3f}" for m, v in sorted(medians.items())))
        print(f"  Dissimilar scores: median {statistics.median(x[0] for x in d):.3f}")
        for spec in args.pair:
            a, b = spec.split(":")
            cross = [x[0] for x in d if {x[1], x[2]} == {a, b}]
            if cross:
                print(f"  {a} / {b}: mean Dissimilar score {statistics.mean(cross):.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
