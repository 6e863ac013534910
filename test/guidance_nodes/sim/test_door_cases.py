# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The door cases together cover issue 12's list of doors and of what must not become a door.

The list of the doors people meet and the things that must not become doors; checked on the scenes,
not on pictures.
"""
from __future__ import annotations

import math

from guidance_nodes.sim.cases import CASES
from guidance_nodes.sim.door_cases import door_cases
from guidance_nodes.sim.generate import build_world
import numpy as np

DOOR_CASES = [c for c in CASES.values() if c.name.startswith('door')]


def _incidence_deg(door, xy) -> float:
    """Angle between the door's normal and the line of sight from xy to its centre."""
    sight = np.asarray(door.centre_xy) - np.asarray(xy)
    n = np.array([math.cos(door.normal_yaw_rad), math.sin(door.normal_yaw_rad)])
    return math.degrees(math.acos(min(1.0, abs(float(n @ sight)) / float(np.linalg.norm(sight)))))


def _walk_points(world, n: int = 10) -> list[np.ndarray]:
    return [world.pose_at(world.t0_ns + int(k * 1e9 / 3)).foot_xy for k in range(n)]


def test_the_new_cases_are_registered_with_8_to_12_captures():
    names = [c.name for c in door_cases()]
    assert all(CASES[n] is not None for n in names)
    assert len(DOOR_CASES) >= 8
    assert all(8 <= c.frames <= 12 for c in DOOR_CASES)
    assert len({c.seed for c in CASES.values()}) == len(CASES)


def test_door_cases_cover_the_doors_people_meet_and_the_distractors():
    kinds, widths, states, incidences, distances = set(), [], set(), [], []
    for case in DOOR_CASES:
        world = build_world(case)
        kinds |= {s.kind for s in world.scene.solids}
        walk = _walk_points(world)
        for door in world.scene.doors:
            widths.append(door.width_m)
            states.add(door.state)
            incidences += [_incidence_deg(door, p) for p in walk]
            distances += [math.dist(door.centre_xy, p) for p in walk]
    assert max(widths) >= 1.8 - 1e-9 and min(widths) <= 0.75
    assert states == {'closed', 'open'}
    assert max(incidences) >= 65.0
    assert min(distances) <= 1.2 and any(5.5 <= d <= 7.0 for d in distances)
    # partly hidden by a person or a chair; door joints, handles and frames
    assert {'person', 'chair', 'door_joint', 'door_handle', 'door_frame'} <= kinds
    # the things that must not become doors
    assert {'wardrobe', 'cupboard', 'cabinet', 'window_sill', 'window_frame', 'picture',
            'wall_patch'} <= kinds
