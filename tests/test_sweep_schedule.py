"""The order a parallel sweep hands out its points (orbiflex.sweep.schedule): each point once, and
dear points early enough that none runs alone at the end (simulated workers, known costs)."""
from __future__ import annotations

import heapq
import itertools

import pytest

from orbiflex.sweep.codesign import Axis
from orbiflex.sweep.schedule import CostOrder

#: A 4 x 4 grid like the benchmark's (FLT gain against the array frequency).
AXES = (Axis("controller.kp_bar", (36e4, 49e4, 64e4, 100e4), (36e4, 49e4, 64e4, 100e4)),
        Axis("plant.solar_array.frequency", (0.1, 0.2, 0.29, 1.0), (0.1, 0.2, 0.29, 1.0), unit="Hz"))
POINTS = list(itertools.product(*(axis.values for axis in AXES)))


def _stiff_column_cost(point):
    """[s] every point 1 s but the stiff array's (1 Hz), 4 s: LSODA's steps follow the fastest mode."""
    return 4.0 if point[1] == 1.0 else 1.0


def _makespan(next_point, finished, workers, cost):
    """When the last point ends, ``workers`` taking ``next_point()`` (None: no more) whenever free
    and reporting ``finished(point, seconds)``."""
    free = [(0.0, worker, None) for worker in range(workers)]
    end = 0.0
    while free:
        now, worker, point = heapq.heappop(free)
        if point is not None:
            finished(point, cost(point))
            end = max(end, now)
        following = next_point()
        if following is not None:
            heapq.heappush(free, (now + cost(following), worker, following))
    return end


def test_every_point_is_handed_out_once_values_not_run_yet_first():
    order = CostOrder(AXES, POINTS)
    first = [order.pop() for _ in range(4)]
    assert first == [(36e4, 0.1), (49e4, 0.2), (64e4, 0.29), (100e4, 1.0)]   # every value of both axes once
    rest = [order.pop() for _ in range(len(order))]
    assert sorted(first + rest) == sorted(POINTS) and len(order) == 0
    with pytest.raises(IndexError):
        order.pop()


def test_two_workers_end_together_where_grid_order_leaves_a_dear_point_alone():
    """16 points, the four of one column 4x dearer: 28 s of work, 14 s on two workers at best.
    In grid order the last point (a dear one) starts with 3 s of the other worker's work left:
    16 s. Dearest expected first: the dear column runs as soon as its first point has shown its cost."""
    order = CostOrder(AXES, POINTS)
    grid = iter(POINTS)
    total = sum(map(_stiff_column_cost, POINTS))
    assert _makespan(lambda: next(grid, None), lambda point, seconds: None, 2, _stiff_column_cost) == 16.0
    assert _makespan(lambda: order.pop() if order else None, order.record, 2, _stiff_column_cost) == total / 2
