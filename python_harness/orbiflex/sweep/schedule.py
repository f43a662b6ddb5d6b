"""The order in which a parallel sweep hands out its points: the dearest expected first.

A point's cost is known only once it has run, and on a co-design grid it varies by several times
(a stiff array mode makes LSODA take many more steps), clustered at some axis values. Handed out
in grid order, a dear point may start last and run alone while the other workers idle. The
longest-processing-time-first rule (Graham 1969: within 4/3 of the best makespan) avoids that;
:class:`CostOrder` applies it with costs estimated from the points already finished.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["CostOrder"]

#: [s] the cost recorded for a point that took less (a point refused at once): keeps its logarithm finite.
_LEAST_SECONDS = 1e-3


class CostOrder:
    """The points not handed out yet, dearest expected first.

    Costs are estimated by additive main effects in log cost: the mean log cost ``m`` of the
    finished points plus, for each axis, the mean log cost of the finished points that share the
    point's value on that axis, less ``m`` (no such point: no term). A point holding a value that
    no point handed out so far has had comes before every estimated one, the most such values
    first (its cost is unknown: running it early teaches the estimate); ties go in grid order.

    Parameters
    ----------
    axes : sequence of Axis
        The grid axes.
    points : sequence of tuple
        The points to hand out, each a tuple of values of ``axes`` (from :meth:`SweepSpec.points`).
    """

    def __init__(self, axes, points):
        self._points = list(points)
        self._value_index = np.array([[axis.values.index(value) for axis, value in zip(axes, point)]
                                      for point in self._points], dtype=int).reshape(len(self._points), len(axes))
        self._left = np.ones(len(self._points), dtype=bool)
        self._position = {point: k for k, point in enumerate(self._points)}
        self._tried = [np.zeros(len(axis.values), dtype=bool) for axis in axes]
        self._log_sum = [np.zeros(len(axis.values)) for axis in axes]
        self._count = [np.zeros(len(axis.values)) for axis in axes]
        self._finished_log_sum = 0.0
        self._finished = 0

    def __len__(self):
        """Points not handed out yet."""
        return int(np.count_nonzero(self._left))

    def pop(self):
        """Hand out the next point (the dearest expected, see the class)."""
        left = np.flatnonzero(self._left)
        if not left.size:
            raise IndexError("every point has been handed out")
        index = self._value_index[left]
        untried = sum((~tried)[index[:, i]].astype(int) for i, tried in enumerate(self._tried))
        candidates = left[untried == untried.max()]
        k = candidates[int(np.argmax(self._log_cost(self._value_index[candidates])))]
        self._left[k] = False
        for i, j in enumerate(self._value_index[k]):
            self._tried[i][j] = True
        return self._points[k]

    def record(self, point, seconds):
        """The measured cost of a finished point [s]."""
        log_cost = math.log(max(seconds, _LEAST_SECONDS))
        for i, j in enumerate(self._value_index[self._position[point]]):
            self._log_sum[i][j] += log_cost
            self._count[i][j] += 1
        self._finished_log_sum += log_cost
        self._finished += 1

    def _log_cost(self, index):
        """Estimated log cost of the points with the value indices ``index`` (rows), 0 before any finished."""
        if not self._finished:
            return np.zeros(len(index))
        mean = self._finished_log_sum / self._finished
        estimate = np.full(len(index), mean)
        for i, (total, count) in enumerate(zip(self._log_sum, self._count)):
            effect = np.divide(total, count, out=np.full_like(total, mean), where=count > 0) - mean
            estimate += effect[index[:, i]]
        return estimate
