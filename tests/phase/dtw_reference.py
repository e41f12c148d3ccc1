"""The plain-Python DTW the compiled kernel is tested against (test-only: not shipped in the library).

:func:`dtw_reference`: the full DTW accumulated-cost matrix, written out as the textbook recursion.
"""

from __future__ import annotations

import numpy as np


def dtw_reference(x: np.ndarray, y: np.ndarray, squared: bool = False) -> np.ndarray:
    """Plain-Python full DTW accumulated-cost matrix, the reference the compiled kernels are tested against.

    Parameters
    ----------
    x : (N,) query, y : (M,) reference (any unit, the same for both).
    squared : local cost ``(x_i - y_j)**2`` instead of ``|x_i - y_j|``.

    Returns
    -------
    (N, M) accumulated cost; ``[-1, j]`` is the DTW distance of ``x`` against ``y[: j + 1]``.
    """
    x = [float(v) for v in x]
    y = [float(v) for v in y]
    n, m = len(x), len(y)
    inf = float("inf")
    d = [[inf] * m for _ in range(n)]
    for i in range(n):
        for j in range(m):
            c = (x[i] - y[j]) ** 2 if squared else abs(x[i] - y[j])
            if i == 0 and j == 0:
                d[i][j] = c
                continue
            best = inf
            if i > 0:
                best = min(best, d[i - 1][j])
            if j > 0:
                best = min(best, d[i][j - 1])
            if i > 0 and j > 0:
                best = min(best, d[i - 1][j - 1])
            d[i][j] = c + best
    return np.array(d)
