#!/usr/bin/env python3
"""Load two takes, align them in time, print their scores, and plot the
per-frame angular distance before and after alignment.

    python3 examples/python/align_and_score.py [INPUT TARGET] [--plot FILE | --no-plot]

Without takes it uses the paper's first two Punch-and-Kick takes when the
data set is next to the clone (../shared/data/bcu-mocap/fbx), otherwise two
takes of the built-in synthetic data set. The plot needs matplotlib
(python3-matplotlib); without it the example says so and skips the plot.
"""
import argparse
import pathlib
import sys
import tempfile

import motionsim

BCU = pathlib.Path(__file__).resolve().parents[2].parent / "shared" / "data" / "bcu-mocap" / "fbx"


def default_takes(scratch):
    takes = sorted(BCU.glob("1_Punch_1_Kick_0*.fbx")) if BCU.is_dir() else []
    if len(takes) >= 2:
        return takes[0], takes[1]
    summary = motionsim.synth(scratch, movements=1, takes=2, frames=240, seed=3)
    return summary["takes"][0]["bvh"], summary["takes"][1]["bvh"]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("takes", nargs="*", help="INPUT and TARGET (BVH or FBX)")
    parser.add_argument("--plot", default="aligned_distance.png", help="where to save the plot")
    parser.add_argument("--no-plot", action="store_true")
    args = parser.parse_args()
    if len(args.takes) not in (0, 2):
        parser.error("give two takes, or none")

    with tempfile.TemporaryDirectory() as scratch:
        input_path, target_path = args.takes or default_takes(scratch)
        source = motionsim.load(input_path)
        target = motionsim.load(target_path)
        print(f"input:  {source}\ntarget: {target}")

        # Dynamic time warping of the input onto the target (the paper's eight joints).
        aligned, path = motionsim.align(source, target)
        print(f"DTW path: {len(path)} cells")

        # Scores: the input stretched uniformly (compare's default), then aligned.
        before = motionsim.compare(source, target)
        after = motionsim.compare(aligned, target, warp="none")
        print(f"\n{'metric':24}{'stretched':>12}{'aligned':>12}")
        for metric in motionsim.METRICS:
            print(f"{metric:24}{before['scores'][metric]:12.4f}{after['scores'][metric]:12.4f}")

        # Per-frame angular distance (eq. 1), mean over the eight joints.
        joints = len(before["joints"])
        stretched = motionsim.resample(source, target.frame_count)
        distance_before = motionsim.lockstep_costs(stretched, target) / joints
        distance_after = motionsim.lockstep_costs(aligned, target) / joints
        print(f"\nmean angular distance per joint and frame: {distance_before.mean():.4f} stretched, "
              f"{distance_after.mean():.4f} aligned")
        if distance_after.mean() > distance_before.mean():
            sys.exit("alignment made the clips further apart")

        if args.no_plot:
            return
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("matplotlib is not installed (apt-get install python3-matplotlib): no plot")
            return
        seconds = [f / target.fps for f in range(target.frame_count)]
        figure, axes = plt.subplots(figsize=(8, 3.5))
        axes.plot(seconds, distance_before, label="stretched uniformly")
        axes.plot(seconds, distance_after, label="aligned by DTW")
        axes.set_xlabel("target time (s)")
        axes.set_ylabel("angular distance per joint (eq. 1)")
        axes.set_title(f"{pathlib.Path(str(input_path)).stem} onto {pathlib.Path(str(target_path)).stem}")
        axes.legend()
        figure.tight_layout()
        figure.savefig(args.plot, dpi=120)
        print(f"wrote {args.plot}")


if __name__ == "__main__":
    main()
