#!/usr/bin/python3
"""DTW the way the paper's Python toolkit does it, for comparison with
bench/warp_bench.cpp (BM_DtwAngularSquare/1000).

Same problem: two 1,000-frame clips, the paper's eight joints, eq. 1 cost
(2/pi) acos |qa . qb| summed over joints, T[0][0] = C[0][0],
T[i][j] = C[i][j] + min(T[i-1][j-1], T[i-1][j], T[i][j-1]), path backtracked
from (m-1, n-1) with ties to the diagonal, then (i-1, j), then (i, j-1).
The cost matrix is vectorized with NumPy (the generous case); accumulation
and backtracking are Python loops, as in a straightforward toolkit.

Usage: /usr/bin/python3 bench/dtw_numpy.py [frames]   (Debian python3-numpy)
"""
import math
import sys
import time

import numpy as np


def wavy(frames, phase, joints=8):
    """Unit quaternions (frames, joints, 4) of smooth rotations, like the C++ bench."""
    s = np.linspace(0.0, 1.0, frames)
    q = np.empty((frames, joints, 4))
    for j in range(joints):
        jj = j + 1
        axis = np.array([1.0 + jj, 0.5 * jj - 1.0, 2.0 - 0.3 * jj])
        axis /= np.linalg.norm(axis)
        angle = np.sin(6.0 * s + phase + jj) + 0.5 * np.sin(17.0 * s * s + jj)
        q[:, j, :3] = np.sin(angle / 2)[:, None] * axis
        q[:, j, 3] = np.cos(angle / 2)
    return q


def cost_matrix(a, b):
    dots = np.abs(np.einsum("ikc,jkc->ijk", a, b))
    return (2.0 / math.pi * np.arccos(np.minimum(dots, 1.0))).sum(axis=2)


def dtw(c):
    m, n = c.shape
    t = np.full((m, n), np.inf)
    t[0, 0] = c[0, 0]
    for i in range(m):
        for j in range(n):
            if i == 0 and j == 0:
                continue
            best = math.inf
            if i > 0 and j > 0:
                best = t[i - 1, j - 1]
            if i > 0 and t[i - 1, j] < best:
                best = t[i - 1, j]
            if j > 0 and t[i, j - 1] < best:
                best = t[i, j - 1]
            t[i, j] = c[i, j] + best
    path = [(m - 1, n - 1)]
    i, j = m - 1, n - 1
    while (i, j) != (0, 0):
        options = []
        if i > 0 and j > 0:
            options.append((t[i - 1, j - 1], i - 1, j - 1))
        if i > 0:
            options.append((t[i - 1, j], i - 1, j))
        if j > 0:
            options.append((t[i, j - 1], i, j - 1))
        best = min(options, key=lambda o: o[0])  # min keeps the first of ties
        i, j = best[1], best[2]
        path.append((i, j))
    path.reverse()
    return t[m - 1, n - 1], path


def main():
    frames = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    a = wavy(frames, 0.0)
    b = wavy(frames, 0.4)
    start = time.perf_counter()
    c = cost_matrix(a, b)
    mid = time.perf_counter()
    total, path = dtw(c)
    end = time.perf_counter()
    print(f"frames {frames} x {frames}: cost matrix {1e3 * (mid - start):.1f} ms, "
          f"accumulation + path {1e3 * (end - mid):.1f} ms, total {1e3 * (end - start):.1f} ms; "
          f"total cost {total:.6f}, path length {len(path)}")


if __name__ == "__main__":
    main()
