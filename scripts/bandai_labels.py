#!/usr/bin/env python3
"""Writes the labels manifest of a Bandai Namco Research Motion dataset folder.

The dataset (CC BY-NC 4.0) keeps its labels in its file names,
dataset-N_{content}_{style}_{NNN}.bvh (contents use hyphens, never
underscores). This writes the manifest `motionsim evaluate --labels` reads:
file,content,style,content_style, one row per BVH file of FOLDER, file
names bare (matched against the inputs). The data folder is only read.

    scripts/bandai_labels.py FOLDER OUT.csv
"""
import csv
import os
import re
import sys
import tempfile

NAME = re.compile(r"^dataset-\d+_([^_]+)_([^_]+)_\d+\.bvh$", re.IGNORECASE)


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__.strip().splitlines()[-1].strip())
    folder, out = argv[1], argv[2]
    try:
        names = sorted(n for n in os.listdir(folder) if n.lower().endswith(".bvh"))
    except OSError as error:
        sys.exit(f"bandai_labels: {folder}: {error.strerror}")
    rows, odd = [], []
    for name in names:
        match = NAME.match(name)
        if not match:
            odd.append(name)
            continue
        content, style = match.groups()
        rows.append((name, content, style, f"{content}_{style}"))
    if odd:
        sys.exit(f"bandai_labels: {folder}: {len(odd)} file names not of the form "
                 f"dataset-N_content_style_NNN.bvh: {', '.join(odd[:3])}")
    if not rows:
        sys.exit(f"bandai_labels: {folder}: no .bvh file")
    if os.path.realpath(os.path.dirname(os.path.abspath(out))) == os.path.realpath(folder):
        sys.exit("bandai_labels: refusing to write into the data folder")
    # Atomic: a temporary file beside the output, renamed over it.
    directory = os.path.dirname(os.path.abspath(out))
    with tempfile.NamedTemporaryFile("w", newline="", dir=directory, delete=False,
                                     suffix=".tmp") as handle:
        writer = csv.writer(handle)
        writer.writerow(("file", "content", "style", "content_style"))
        writer.writerows(rows)
    os.replace(handle.name, out)
    print(f"bandai_labels: {len(rows)} takes -> {out}", file=sys.stderr)


if __name__ == "__main__":
    main(sys.argv)
