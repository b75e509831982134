#!/usr/bin/env python3
"""Retrieval quality of `motionsim search` on the paper's takes (issue 11, item 7).

The 48 BCU takes are the library; each take is a query (itself excluded).
The relevant results are the other takes of its movement (the file name
without its trailing take number). For each ranking: precision@2 (the two
other takes in the top 2) and MAP (mean average precision over the full
ranking of the 47 other takes).

Rankings:
  angular   - clip-mode DTW distance, --by angular
  position  - clip-mode DTW distance, --by position
  two-stage - the angular distance's shortlist of 10 (5 x k, k = 2) reordered
              by --rerank METRIC, then the rest in distance order

Usage: bench/search_quality.py [--motionsim build/motionsim] [--data DIR]
       [--rerank kendall-displacement] [--band F] [--json]
Standard library only.
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile


def movement_of(path):
    stem = os.path.splitext(os.path.basename(path))[0].rstrip("_")
    return re.sub(r"_\d+$", "", stem)


def run_search(motionsim, query, index, flags):
    out = subprocess.run([motionsim, "search", query, "--index", index, "--json"] + flags,
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def precision_at(ranking, relevant, k):
    return sum(1 for p in ranking[:k] if p in relevant) / k


def average_precision(ranking, relevant):
    hits, total = 0, 0.0
    for rank, path in enumerate(ranking, start=1):
        if path in relevant:
            hits += 1
            total += hits / rank
    return total / len(relevant) if relevant else 0.0


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--motionsim", default=os.path.join(here, "..", "build", "motionsim"))
    parser.add_argument("--data", default=os.path.join(here, "..", "..", "shared", "data", "bcu-mocap", "fbx"))
    parser.add_argument("--rerank", action="append", default=None,
                        help="correlation metric(s) for the two-stage ranking (default: kendall-displacement)")
    parser.add_argument("--band", type=float, default=None)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    reranks = args.rerank or ["kendall-displacement"]

    files = sorted(os.path.join(args.data, f) for f in os.listdir(args.data) if f.lower().endswith(".fbx"))
    if not files:
        sys.exit(f"no FBX takes in {args.data}")
    band = ["--band", str(args.band)] if args.band else []
    with tempfile.TemporaryDirectory() as tmp:
        index = os.path.join(tmp, "bcu.msidx")
        subprocess.run([args.motionsim, "index", "build", args.data, "-o", index], check=True,
                       capture_output=True, text=True)
        n = len(files) - 1
        rankings = {"angular": [], "position": []}
        for metric in reranks:
            rankings["two-stage " + metric] = []
        relevant_sets = []
        for query in files:
            query = os.path.abspath(query)
            relevant_sets.append({os.path.abspath(f) for f in files
                                  if movement_of(f) == movement_of(query) and os.path.abspath(f) != query})
            angular = [r["path"] for r in run_search(args.motionsim, query, index, ["-k", str(n)] + band)["results"]]
            rankings["angular"].append(angular)
            rankings["position"].append(
                [r["path"] for r in run_search(args.motionsim, query, index,
                                               ["-k", str(n), "--by", "position"] + band)["results"]])
            for metric in reranks:
                top = [r["path"] for r in run_search(args.motionsim, query, index,
                                                     ["-k", "10", "--shortlist", "10", "--rerank", metric] +
                                                     band)["results"]]
                rankings["two-stage " + metric].append(top + [p for p in angular if p not in top])

    report = {}
    for name, per_query in rankings.items():
        p2 = sum(precision_at(r, rel, 2) for r, rel in zip(per_query, relevant_sets)) / len(per_query)
        ap = sum(average_precision(r, rel) for r, rel in zip(per_query, relevant_sets)) / len(per_query)
        report[name] = {"precision_at_2": p2, "map": ap}
    if args.json:
        print(json.dumps({"takes": len(files), "band": args.band, "rankings": report}, indent=2))
    else:
        print(f"{len(files)} takes, each a query against the other {len(files) - 1}"
              + (f", band {args.band}" if args.band else ""))
        print(f"{'ranking':36}{'precision@2':>12}{'MAP':>10}")
        for name, r in report.items():
            print(f"{name:36}{r['precision_at_2']:12.4f}{r['map']:10.4f}")
        best = max(report.items(), key=lambda kv: (kv[1]["map"], kv[1]["precision_at_2"]))
        print(f"best by MAP: {best[0]}")


if __name__ == "__main__":
    main()
