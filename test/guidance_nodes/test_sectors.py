# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The contract's sector definition on hand-built grids, and against a literal reference."""
from __future__ import annotations

import math

from guidance_nodes.free_space import GridSpec
from guidance_nodes.sectors import bin_word
from guidance_nodes.sectors import BIN_WORDS
from guidance_nodes.sectors import distance_bin
from guidance_nodes.sectors import SECTOR_BOUNDS_DEG
from guidance_nodes.sectors import sector_free_distances
from guidance_nodes.sectors import SECTOR_NAMES
from guidance_nodes.sectors import walkable_distances
import numpy as np
import pytest

SPEC = GridSpec()
FRONT, FRONT_LEFT, LEFT = (
    SECTOR_NAMES.index('Front'), SECTOR_NAMES.index('Front-left'), SECTOR_NAMES.index('Left'),)


def centres(spec: GridSpec = SPEC) -> tuple[np.ndarray, np.ndarray]:
    x, y = spec.cell_centres()
    return np.meshgrid(x, y)


def sectors(cells: np.ndarray, spec: GridSpec = SPEC) -> np.ndarray:
    return sector_free_distances(cells, spec.resolution_m, spec.origin_xy)


def words(cells: np.ndarray, spec: GridSpec = SPEC) -> dict[str, str]:
    return {name: bin_word(d) for name, d in zip(SECTOR_NAMES, sectors(cells, spec))}


def corridor(width_m: float, *, length_m: float = 30.0) -> np.ndarray:
    """
    Make a corridor grid: free floor |y| < width/2 from x = -2 to length_m.

    Walls (occupied) either side, unknown beyond.
    """
    X, Y = centres()
    cells = np.full(X.shape, -1, np.int8)
    cells[(np.abs(Y) < width_m / 2 + 0.1) & (X < length_m)] = 100
    cells[(np.abs(Y) < width_m / 2) & (X < length_m)] = 0
    return cells


def test_a_corridor_2_6_m_wide_seen_far_is_front_max_not_front_3():
    w = words(corridor(2.6))
    assert w['Front'] == 'max'
    # The side sectors see the walls close by.
    assert w['Left'] == '3' and w['Right'] == '3'


def test_a_wall_at_2_m_gives_front_3():
    X, _Y = centres()
    cells = np.zeros(X.shape, np.int8)
    cells[X >= 2.0] = 100
    d = sectors(cells)
    assert bin_word(d[FRONT]) == '3'
    # the first wall cell's centre along the ray
    assert d[FRONT] == pytest.approx(2.025, abs=0.03)
    # Front-left's best bearing is 54 deg: its strip's right edge meets the wall last there.
    b = math.radians(54)
    assert d[FRONT_LEFT] == pytest.approx((2.025 - 0.35 * math.sin(b)) / math.cos(b), abs=0.05)
    assert d[LEFT] == pytest.approx(20.0)


def test_strip_width_matters_a_body_needs_0_7_m():
    assert words(corridor(0.8))['Front'] == 'max'
    narrow = sectors(corridor(0.6))
    assert bin_word(narrow[FRONT]) == '1'          # the walls are inside the 0.7 m strip at once
    assert narrow[FRONT] < 0.1


def test_cells_behind_and_within_0_3_m_are_ignored():
    X, Y = centres()
    cells = np.zeros(X.shape, np.int8)
    cells[X < 0] = 100                                    # a wall right behind the wearer
    cells[np.hypot(X, Y) <= 0.3] = -1                     # where the wearer stands: unseen
    assert np.allclose(sectors(cells), 20.0)
    # just outside: counts
    cells[(np.hypot(X, Y) > 0.3) & (np.hypot(X, Y) < 0.36) & (X > 0.1)] = -1
    assert sectors(cells)[FRONT] < 0.4


def test_unknown_blocks_like_occupied_and_bool_grids_work():
    X, _Y = centres()
    cells = np.zeros(X.shape, np.int8)
    cells[X >= 5.0] = -1
    assert bin_word(sectors(cells)[FRONT]) == '7'
    assert np.allclose(sectors(cells == 0), sectors(cells))


def test_the_grid_edge_is_unknown():
    small = GridSpec(resolution_m=0.05, x_behind_m=1.0, x_ahead_m=12.0, y_side_m=6.0)
    d = sectors(np.zeros(small.shape, np.int8), small)
    f = math.radians(18)   # Front's best bearing: the strip's right edge meets the far edge last
    assert d[FRONT] == pytest.approx((12.025 - 0.35 * math.sin(f)) / math.cos(f), abs=0.05)
    b = math.radians(54)   # Left's best bearing: its strip's outer edge leaves the grid last there
    assert d[LEFT] == pytest.approx((6.025 - 0.35 * math.cos(b)) / math.sin(b), abs=0.05)


@pytest.mark.parametrize('distance_m, word', [(0.0, '1'), (1.0, '1'), (1.0001, '3'), (3.0, '3'),
                                              (3.0001, '7'), (7.0, '7'), (7.0001, '15'),
                                              (15.0, '15'),
                                              (15.0001, 'max'), (20.0, 'max')])
def test_bins_at_their_exact_edges(distance_m, word):
    assert bin_word(distance_m) == word
    assert BIN_WORDS[distance_bin(distance_m)] == word


def reference_sectors(cells: np.ndarray, spec: GridSpec) -> np.ndarray:
    """Follow the contract's text bearing by bearing, on cell centres (slow and literal)."""
    X, Y = centres(spec)
    free = cells == 0
    walk = {}
    for b_deg in range(-90, 91):
        b = math.radians(b_deg)
        along = X * math.cos(b) + Y * math.sin(b)
        lateral = -X * math.sin(b) + Y * math.cos(b)
        strip = (
            (np.abs(lateral) <= 0.35) & (along >= 0) & (X >= 0) & (np.hypot(X, Y) > 0.3)
            & (along <= 20))
        blocked = strip & ~free
        walk[b_deg] = min(20.0, along[blocked].min()) if blocked.any() else 20.0
        # no strip cell free: no floor
        if blocked.any() and along[blocked].min() <= along[strip].min():
            walk[b_deg] = 0.0
    return np.array([max(walk[b] for b in range(lo, hi + 1)) for lo, hi in SECTOR_BOUNDS_DEG])


def test_matches_a_literal_reference_on_random_scenes():
    # strips stay inside
    spec = GridSpec(resolution_m=0.05, x_behind_m=1.0, x_ahead_m=25.0, y_side_m=25.0)
    rng = np.random.default_rng(7)
    X, Y = centres(spec)
    for _ in range(3):
        cells = np.zeros(spec.shape, np.int8)
        for _box in range(12):   # random boxes of occupied and unknown
            cx, cy = rng.uniform(-2, 18), rng.uniform(-18, 18)
            hx, hy = rng.uniform(0.05, 1.5, size=2)
            cells[(np.abs(X - cx) < hx) & (np.abs(Y - cy) < hy)] = rng.choice([100, -1])
        got = sector_free_distances(cells, spec.resolution_m, spec.origin_xy)
        np.testing.assert_allclose(got, reference_sectors(cells, spec), atol=1e-4)


def test_walkable_distances_has_one_value_per_degree_and_leaves_input_alone():
    cells = corridor(2.6)
    before = cells.copy()
    walk = walkable_distances(cells, SPEC.resolution_m, SPEC.origin_xy)
    assert walk.shape == (181,)
    assert walk[90] == pytest.approx(20.0) and walk[0] < 1.4     # straight on and 90 deg right
    np.testing.assert_array_equal(cells, before)


def test_no_floor_seen_is_0_in_every_sector():
    for no_floor in (np.full(SPEC.shape, -1, np.int8), np.full(SPEC.shape, 100, np.int8)):
        np.testing.assert_array_equal(sectors(no_floor), np.zeros(5))


def test_a_bearing_blocked_at_its_nearest_strip_cell_walks_0():
    X, Y = centres()
    cells = np.full(X.shape, -1, np.int8)
    cells[(Y > 0.0) & (np.hypot(X, Y) < 3.0)] = 0               # floor seen on the left only
    walk = walkable_distances(cells, SPEC.resolution_m, SPEC.origin_xy)
    # 90 deg right: nothing seen in its strip
    assert walk[0] == 0
    assert walk[180] == pytest.approx(3.0, abs=0.06)             # 90 deg left: to the floor's end
    # a strip edge on the floor: a few cm
    assert 0 < walk[10] < 0.15
    # no strip of Right or Left reaches it now
    cells[Y < 0.25] = -1
    d = sectors(cells)
    assert d[SECTOR_NAMES.index('Right')] == 0 and d[LEFT] == 0 and d.max() > 0
