# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Room parts for the simulator's scenes.

Walls with openings, doors, windows, pictures on walls, tables, chairs and people, each turned into
the scene's solids so that cases read like a floor plan.
"""
from __future__ import annotations

from dataclasses import dataclass
import math

from guidance_nodes.sim.scene import Box
from guidance_nodes.sim.scene import Cylinder
from guidance_nodes.sim.scene import Door
from guidance_nodes.sim.scene import Material
import numpy as np


def _unit(yaw_rad: float) -> np.ndarray:
    return np.array([math.cos(yaw_rad), math.sin(yaw_rad)])


@dataclass(frozen=True)
class Opening:
    """A hole in a wall: from `start_m` along the wall, width, from sill z to top z."""

    start_m: float
    width_m: float
    sill_m: float
    top_m: float


def wall_with_openings(start_xy: tuple[float, float], end_xy: tuple[float, float], *,
                       material: Material, height_m: float, thickness_m: float = 0.12,
                       openings: tuple[Opening, ...] = ()) -> list[Box]:
    """
    Build a straight wall cut into boxes around openings.

    Its face is centred on the start-end line.
    """
    a, b = np.asarray(start_xy, float), np.asarray(end_xy, float)
    length = float(np.linalg.norm(b - a))
    yaw = math.atan2(*(b - a)[::-1])
    direction = (b - a) / length
    boxes: list[Box] = []

    def piece(s0: float, s1: float, z0: float, z1: float) -> None:
        if s1 - s0 < 1e-3 or z1 - z0 < 1e-3:
            return
        mid = a + direction * 0.5 * (s0 + s1)
        boxes.append(Box((mid[0], mid[1], 0.5 * (z0 + z1)),
                         (0.5 * (s1 - s0), 0.5 * thickness_m, 0.5 * (z1 - z0)), yaw, material,
                         'wall'))

    cursor = 0.0
    for o in sorted(openings, key=lambda o: o.start_m):
        piece(cursor, o.start_m, 0.0, height_m)
        piece(o.start_m, o.start_m + o.width_m, 0.0, o.sill_m)
        piece(o.start_m, o.start_m + o.width_m, o.top_m, height_m)
        cursor = o.start_m + o.width_m
    piece(cursor, length, 0.0, height_m)
    return boxes


def wall_point(start_xy, end_xy, along_m: float) -> tuple[np.ndarray, float]:
    """Return the point along_m from start on a wall line and the wall's yaw."""
    a, b = np.asarray(start_xy, float), np.asarray(end_xy, float)
    d = (b - a) / np.linalg.norm(b - a)
    return a + d * along_m, math.atan2(d[1], d[0])


def add_door(start_xy, end_xy, *, along_m: float, width_m: float, height_m: float,
             state: str, panel: Material, frame: Material, wall_thickness_m: float = 0.12,
             leaf_open_deg: float = 80.0, handle: Material | None = None,
             room_side: float = 1.0) -> tuple[Opening, list[Box], Door]:
    """
    Make a door in a wall.

    Returns the opening to cut, the frame, the panel (closed or swung) and its truth.

    room_side (+1/-1) says on which side of the wall (left of start->end is +1) an open leaf
    swings.
    """
    centre, yaw = wall_point(start_xy, end_xy, along_m + 0.5 * width_m)
    along = _unit(yaw)
    normal = np.array([-along[1], along[0]])
    trim_m, trim_depth_m = 0.06, 0.015
    half_depth = 0.5 * wall_thickness_m + trim_depth_m
    boxes: list[Box] = []
    for side in (-1, 1):   # jamb trims on both faces
        p = centre + along * side * (0.5 * width_m + 0.5 * trim_m)
        boxes.append(Box((p[0], p[1], 0.5 * (height_m + trim_m)),
                         (0.5 * trim_m, half_depth, 0.5 * (height_m + trim_m)), yaw, frame,
                         'door_frame'))
    boxes.append(Box((centre[0], centre[1], height_m + 0.5 * trim_m),
                     (0.5 * width_m, half_depth, 0.5 * trim_m), yaw, frame, 'door_frame'))
    panel_t = 0.04
    if state == 'closed':
        boxes.append(Box((centre[0], centre[1], 0.5 * height_m - 0.005),
                         (0.5 * width_m - 0.005, 0.5 * panel_t, 0.5 * height_m - 0.005),
                         yaw, panel, 'door_panel'))
        if handle is not None:
            for s in (-1, 1):
                p = centre + along * (0.5 * width_m - 0.09) + normal * s * (0.5 * panel_t + 0.03)
                boxes.append(Box((p[0], p[1], 1.02), (0.06, 0.012, 0.012), yaw, handle,
                                 'door_handle'))
    else:
        # The leaf turns about the hinge at the opening's start, into the room_side half-space.
        hinge = centre - along * 0.5 * width_m
        leaf_yaw = yaw + room_side * math.radians(leaf_open_deg)
        leaf_dir = _unit(leaf_yaw)
        mid = hinge + leaf_dir * 0.5 * width_m + normal * room_side * (0.5 * wall_thickness_m)
        boxes.append(Box((mid[0], mid[1], 0.5 * height_m),
                         (0.5 * width_m - 0.01, 0.5 * panel_t, 0.5 * height_m - 0.01),
                         leaf_yaw, panel, 'door_leaf'))
    opening = Opening(along_m, width_m, 0.0, height_m)
    door = Door((float(centre[0]), float(centre[1])), math.atan2(normal[1], normal[0]),
                width_m, height_m, wall_thickness_m, state)
    return opening, boxes, door


def add_window(start_xy, end_xy, *, along_m: float, width_m: float, sill_m: float,
               top_m: float, frame: Material, pane: Material,
               wall_thickness_m: float = 0.12) -> tuple[Opening, list[Box]]:
    """Make a window: the opening, a sill board and a bright pane in the outer half of the wall."""
    centre, yaw = wall_point(start_xy, end_xy, along_m + 0.5 * width_m)
    along = _unit(yaw)
    normal = np.array([-along[1], along[0]])
    boxes = [Box((centre[0], centre[1], sill_m + 0.015), (0.5 * width_m + 0.05,
                                                          0.5 * wall_thickness_m + 0.04, 0.015),
                 yaw, frame, 'window_sill')]
    pane_c = centre - normal * 0.3 * wall_thickness_m
    boxes.append(Box((pane_c[0], pane_c[1], 0.5 * (sill_m + top_m)),
                     (0.5 * width_m, 0.01, 0.5 * (top_m - sill_m)), yaw, pane, 'window_pane'))
    mid_bar = Box((pane_c[0], pane_c[1], 0.5 * (sill_m + top_m)),
                  (0.025, 0.03, 0.5 * (top_m - sill_m)), yaw, frame, 'window_frame')
    return Opening(along_m, width_m, sill_m, top_m), boxes + [mid_bar]


def on_wall(start_xy, end_xy, *, along_m: float, width_m: float, z0: float, z1: float,
            depth_m: float, material: Material, kind: str, side: float = 1.0,
            wall_thickness_m: float = 0.12) -> Box:
    """
    Make a box against a wall face: pictures, patches, wardrobes.

    side +1 = left of start->end.
    """
    centre, yaw = wall_point(start_xy, end_xy, along_m + 0.5 * width_m)
    along = _unit(yaw)
    normal = np.array([-along[1], along[0]]) * side
    c = centre + normal * (0.5 * wall_thickness_m + 0.5 * depth_m)
    return Box((c[0], c[1], 0.5 * (z0 + z1)), (0.5 * width_m, 0.5 * depth_m, 0.5 * (z1 - z0)),
               yaw, material, kind)


def add_table(centre_xy, *, size_xy: tuple[float, float], yaw_rad: float, height_m: float,
              top: Material, legs: Material, leg_m: float = 0.035) -> list[Box]:
    """Make a table: a 3 cm top on four thin legs; the floor under the top is not walkable."""
    c = np.asarray(centre_xy, float)
    along, across = _unit(yaw_rad), _unit(yaw_rad + math.pi / 2)
    boxes = [Box((c[0], c[1], height_m - 0.015), (0.5 * size_xy[0], 0.5 * size_xy[1], 0.015),
                 yaw_rad, top, 'table_top')]
    for sx in (-1, 1):
        for sy in (-1, 1):
            p = c + along * sx * (0.5 * size_xy[0]
                                  - 0.06) + across * sy * (0.5 * size_xy[1] - 0.06)
            boxes.append(Box((p[0], p[1], 0.5 * (height_m - 0.03)),
                             (0.5 * leg_m, 0.5 * leg_m, 0.5 * (height_m - 0.03)), yaw_rad, legs,
                             'table_leg'))
    return boxes


def add_chair(centre_xy, *, yaw_rad: float, seat: Material, legs: Material) -> list[Box]:
    """Make a chair: seat at 0.45 m, thin legs and a back rest on the -x side (in its own yaw)."""
    c = np.asarray(centre_xy, float)
    along, across = _unit(yaw_rad), _unit(yaw_rad + math.pi / 2)
    boxes = [Box((c[0], c[1], 0.45), (0.22, 0.22, 0.02), yaw_rad, seat, 'chair')]
    for sx in (-1, 1):
        for sy in (-1, 1):
            p = c + along * sx * 0.19 + across * sy * 0.19
            boxes.append(Box((p[0], p[1], 0.215), (0.015, 0.015, 0.215), yaw_rad, legs,
                             'chair_leg'))
    b = c - along * 0.205
    boxes.append(Box((b[0], b[1], 0.7), (0.02, 0.21, 0.23), yaw_rad, seat, 'chair'))
    for sy in (-1, 1):
        p = b + across * sy * 0.19
        boxes.append(Box((p[0], p[1], 0.68), (0.015, 0.015, 0.22), yaw_rad, legs, 'chair_leg'))
    return boxes


def add_person(centre_xy, *, height_m: float, clothes: Material, trousers: Material,
               skin: Material, yaw_rad: float = 0.0) -> list[Cylinder]:
    """Make a standing person as cylinders: two legs, torso, head."""
    c = np.asarray(centre_xy, float)
    across = _unit(yaw_rad + math.pi / 2)
    hip = 0.47 * height_m
    out: list[Cylinder] = []
    for s in (-1, 1):
        p = c + across * s * 0.1
        out.append(Cylinder((p[0], p[1]), 0.075, 0.0, hip, trousers, 'person'))
    out.append(Cylinder((c[0], c[1]), 0.19, hip, 0.82 * height_m, clothes, 'person'))
    out.append(Cylinder((c[0], c[1]), 0.1, 0.84 * height_m, height_m, skin, 'person'))
    return out
