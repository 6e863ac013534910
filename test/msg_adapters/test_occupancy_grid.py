# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""OccupancyGrid <-> cells (rows along +y, columns along +x, origin at cell (0, 0)'s corner)."""
from __future__ import annotations

from msg_adapters import grid_to_occupancy
from msg_adapters import make_header
from msg_adapters import MessageError
from msg_adapters import occupancy_to_grid
from msg_adapters import stamp_to_ns
import numpy as np
import pytest


def test_roundtrip(types, transport):
    rng = np.random.default_rng(5)
    cells = rng.choice(np.array([-1, 0, 100, 37], np.int8), size=(30, 20))
    msg = grid_to_occupancy(cells, 0.05, (0.0, -0.5), make_header(77, 'user_footprint',
                                                                  types=types),
                            types=types)
    assert (msg.info.width, msg.info.height) == (20, 30)
    assert stamp_to_ns(msg.info.map_load_time) == 77
    # Row-major: cell (row 1, col 0) is data[width]: one cell further along +y.
    assert msg.data[20] == cells[1, 0] and msg.data[1] == cells[0, 1]
    got, resolution_m, origin_xy = occupancy_to_grid(transport(msg, types))
    assert got.dtype == np.int8 and np.array_equal(got, cells)
    assert resolution_m == pytest.approx(0.05) and origin_xy == (0.0, -0.5)


def test_integer_cells_are_converted(types):
    msg = grid_to_occupancy(np.array([[0, 100], [-1, 50]], np.int64), 0.1, (1, 2),
                            make_header(0, 'm', types=types), types=types)
    assert occupancy_to_grid(msg)[0].tolist() == [[0, 100], [-1, 50]]


def test_malformed(types):
    header = make_header(0, 'm', types=types)
    with pytest.raises(MessageError, match=r'-1\.\.100, got -1\.\.101'):
        grid_to_occupancy(np.array([[101, -1]]), 0.05, (0, 0), header, types=types)
    with pytest.raises(MessageError, match='integer'):
        grid_to_occupancy(np.zeros((2, 2), np.float32), 0.05, (0, 0), header, types=types)
    with pytest.raises(MessageError, match='resolution'):
        grid_to_occupancy(np.zeros((2, 2), np.int8), 0.0, (0, 0), header, types=types)
    msg = grid_to_occupancy(np.zeros((3, 4), np.int8), 0.05, (0, 0), header, types=types)
    msg.data = types.sequence(np.zeros(11, np.int8), np.int8)
    with pytest.raises(MessageError, match='occupancy grid 4x3: data has 11 cells, expected 12'):
        occupancy_to_grid(msg)
    msg = grid_to_occupancy(np.zeros((3, 4), np.int8), 0.05, (0, 0), header, types=types)
    msg.info.origin.orientation.z, msg.info.origin.orientation.w = 0.7071, 0.7071
    with pytest.raises(MessageError, match='rotated origins'):
        occupancy_to_grid(msg)
