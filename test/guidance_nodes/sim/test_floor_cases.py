# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The floor cases of issue 13.

Unlike the Table IV ones, floor cases by name, rigs worn low and high.
"""
from __future__ import annotations

from guidance_nodes.sim.cases import CASES
from guidance_nodes.sim.floor_cases import FLOOR_CASES
from guidance_nodes.sim.generate import build_world
import numpy as np


def test_floor_cases_are_registered_and_named_as_floor_cases():
    assert len(FLOOR_CASES) >= 6
    for case in FLOOR_CASES:
        assert CASES[case.name] is case
        assert case.name.startswith('indoor') and case.purpose.startswith('indoor')
        assert 8 <= case.frames <= 10
    assert len({c.seed for c in CASES.values()}) == len(CASES)


def test_the_rigs_are_worn_low_and_high_pitched_30_to_60_deg():
    walks = [build_world(case).walk for case in FLOOR_CASES]
    heights = np.array([w.height_m for w in walks])
    pitches = np.array([w.pitch_deg for w in walks])
    assert np.sum((heights >= 0.7) & (heights <= 0.9)) >= 2
    assert np.sum((heights >= 1.6) & (heights <= 1.7)) >= 2
    assert pitches.min() <= 30 and pitches.max() >= 60 and np.all((pitches >= 30)
                                                                  & (pitches <= 60))


def test_the_wide_room_is_8_to_12_m_wide():
    scene = build_world(CASES['indoor5_wide_room']).scene
    walls = [s for s in scene.solids if s.kind == 'wall']
    ys = np.array([s.centre[1] for s in walls])
    assert 8.0 <= ys.max() - ys.min() <= 12.0
