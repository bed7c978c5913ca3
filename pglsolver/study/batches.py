"""A study's points cut into batches of about equal cost (one solve job each).

A batch's points are solved one after the other in one process (``resources.batch_size``
points on average). Cut in grid order, neighbouring points share a batch, and neighbouring
points cost alike: a batch of points that all run to their cap can take ten times the mean,
and if it starts last, one core works on it alone while the others idle. :func:`balanced`
deals the points out instead, most expensive first, each to the batch with the least predicted
work (the longest-processing-time rule), so every batch gets a cross-section of the grid: its
expensive and its cheap points. The prediction is the run's cap
(:func:`pglsolver.study.resources.run_seconds`): where every point has the same cap the deal is
round-robin in grid order (point i to batch i mod K), where caps and steps differ (a numerics
rule) the batches also even out the caps. A hysteresis chain solves each point after the one
before it: batches of one, in chain order.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence


def balanced(costs: Sequence[float], size: int) -> list[list[int]]:
    """The indices of ``costs`` in ``ceil(n / size)`` batches of about equal total cost.

    Most expensive first (ties in index order), each to the batch with the least total so far
    (ties to the lowest batch); each batch lists its indices in increasing order. ``size`` ≥ 1.
    """
    if size < 1:
        raise ValueError(f"size={size!r}: a batch holds at least one point")
    n = len(costs)
    k = math.ceil(n / size)
    if k == 0:
        return []
    heap = [(0.0, b) for b in range(k)]
    batches: list[list[int]] = [[] for _ in range(k)]
    for i in sorted(range(n), key=lambda i: (-float(costs[i]), i)):
        total, b = heapq.heappop(heap)
        batches[b].append(i)
        heapq.heappush(heap, (total + float(costs[i]), b))
    return [sorted(b) for b in batches if b]
