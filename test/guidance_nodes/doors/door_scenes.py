# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Synthetic fisheye renders for the door tests.

A small ray caster of vertical rectangles (walls, doors with frame trims, a hole into a dark room,
windows, patches, pictures) and boxes (wardrobes) on a floor, ray-cast from the camera models;
shared by the door tests and the door_detection node's test (not a test module itself).
"""
from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field
from dataclasses import replace
import math
from pathlib import Path

import cv2
from guidance_nodes.doors.picture import draw_view
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.floor_frame import footprint_transform
from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.rig import rig_from_dict
import numpy as np

WALL = (200, 212, 222)
FLOOR = (110, 125, 140)
DOOR = (50, 85, 140)
TRIM = (235, 238, 240)
DARK = (22, 22, 26)


@dataclass
class Rect:
    """A vertical rectangle from xy0 to xy1 between heights z0 and z1 (user_footprint)."""

    xy0: tuple
    xy1: tuple
    z0: float
    z1: float
    bgr: tuple
    hole: bool = False          # a hole in its wall: rays pass into a dark room


@dataclass
class Scene:
    walls: list = field(default_factory=list)   # (xy0, xy1), 2.6 m tall
    rects: list = field(default_factory=list)
    boxes: list = field(default_factory=list)   # (corners (4, 2) counter-clockwise, height, bgr)


def make_rig(width: int = 640, height: int = 480):
    scale = width / 1280
    return rig_from_dict({
        'depth': {'width': 640, 'height': 480, 'fx': 570.3, 'fy': 570.3, 'cx': 319.5, 'cy': 239.5},
        'fisheye': {'width': width, 'height': height, 'fov_deg': 182, 'model': 'equidistant',
                    'fx': 330.0 * scale, 'fy': 330.0 * scale,
                    'cx': (width - 1) / 2, 'cy': (height - 1) / 2, 'k': [0.0, 0.0, 0.0, 0.0]},
        'extrinsics': {'R': np.eye(3).tolist(), 't': [0.0, -0.06, 0.0]}})


def chest_plane(pitch_deg: float = 45.0, height_m: float = 1.3) -> FloorPlane:
    p = math.radians(pitch_deg)
    return FloorPlane(normal=np.array([0.0, -math.cos(p), -math.sin(p)]), offset=height_m)


def _hit_rect(o, d, xy0, xy1, z0, z1):
    a, b = np.asarray(xy0, float), np.asarray(xy1, float)
    length = np.linalg.norm(b - a)
    along = (b - a) / length
    normal = np.array([-along[1], along[0]])
    denom = d[:, :2] @ normal
    with np.errstate(divide='ignore', invalid='ignore'):
        t = ((a - o[:2]) @ normal) / denom
    p = o + t[:, None] * d
    s = (p[:, :2] - a) @ along
    hit = (t > 1e-6) & (s >= 0) & (s <= length) & (p[:, 2] >= z0) & (p[:, 2] <= z1)
    return np.where(hit, t, np.inf)


def render(scene: Scene, rig, plane: FloorPlane, *,
           seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(bgr, floor mask) of the scene; the mask is the lit floor (not the dark room's)."""
    model = fisheye_model(rig.fisheye)
    rays, valid = model.pixel_rays()
    T = invert_transform(rig.T_fisheye_depth @ footprint_transform(plane))
    d = rays.reshape(-1, 3).astype(np.float64) @ T[:3, :3].T
    o = T[:3, 3]
    with np.errstate(divide='ignore', invalid='ignore'):
        t_floor = np.where(-o[2] / d[:, 2] > 0, -o[2] / d[:, 2], np.inf)
    t_wall = np.full(len(d), np.inf)
    for xy0, xy1 in scene.walls:
        t_wall = np.minimum(t_wall, _hit_rect(o, d, xy0, xy1, 0.0, 2.6))
    t_hole = np.full(len(d), np.inf)
    for r in (r for r in scene.rects if r.hole):
        th = _hit_rect(o, d, r.xy0, r.xy1, r.z0, r.z1)
        with np.errstate(invalid='ignore'):
            through = np.isfinite(th) & (np.abs(th - t_wall) < 0.02)
        t_hole, t_wall = np.where(through, th, t_hole), np.where(through, np.inf, t_wall)
    colour = np.zeros((len(d), 3))
    best = np.full(len(d), np.inf)

    def take(t, bgr):
        nonlocal best
        closer = t < best
        best = np.where(closer, t, best)
        colour[closer] = bgr
        return closer

    floor = take(t_floor, FLOOR) & ~(t_floor > t_hole)
    colour[(t_floor > t_hole) & (best == t_floor)] = DARK
    floor &= ~take(t_wall, WALL)
    behind = np.isfinite(t_hole) & ~np.isfinite(best)
    colour[behind], best[behind] = DARK, t_hole[behind] + 3.0
    for r in (r for r in scene.rects if not r.hole):
        tr = _hit_rect(o, d, r.xy0, r.xy1, r.z0, r.z1)
        floor &= ~take(np.where(np.isfinite(tr) & (tr <= best + 0.02), tr - 0.01, np.inf), r.bgr)
    for corners, height, bgr in scene.boxes:
        c = np.asarray(corners, float)
        for i in range(4):
            shade = 0.8 if i % 2 else 1.0
            floor &= ~take(_hit_rect(o, d, c[i], c[(i + 1) % 4], 0.0, height),
                           tuple(shade * np.array(bgr)))
    rng = np.random.default_rng(seed)
    img = (colour + rng.normal(0, 3.0, colour.shape)) * np.clip(1 - 0.03 * np.minimum(best, 20),
                                                                0.6, 1)[:, None]
    img[~valid.ravel()] = 0
    img = np.clip(img, 0, 255).astype(np.uint8).reshape(model.height, model.width, 3)
    mask = np.where(floor & valid.ravel(), 255,
                    0).astype(np.uint8).reshape(model.height, model.width)
    return img, mask


def framed_door(scene: Scene, xy0, xy1, *, height: float = 2.05, bgr=DOOR,
                trim_m: float = 0.06) -> None:
    """Build a closed door panel with trims around it on a wall (xy0 -> xy1 along the wall)."""
    a, b = np.asarray(xy0, float), np.asarray(xy1, float)
    along = (b - a) / np.linalg.norm(b - a)
    scene.rects.append(Rect(tuple(a - trim_m * along), tuple(a), 0.0, height + trim_m, TRIM))
    scene.rects.append(Rect(tuple(b), tuple(b + trim_m * along), 0.0, height + trim_m, TRIM))
    scene.rects.append(Rect(tuple(a), tuple(b), height, height + trim_m, TRIM))
    scene.rects.append(Rect(tuple(a), tuple(b), 0.0, height, bgr))


def doors_scene() -> tuple[Scene, list[tuple[tuple[float, float], float]]]:
    """Front wall 3 m ahead: a closed door and a window with a sill; left wall: an open door."""
    s = Scene(walls=[((3.0, 5.0), (3.0, -5.0)), ((-1.0, 2.5), (3.0, 2.5)),
                     ((3.0, -2.5), (-1.0, -2.5))])
    framed_door(s, (3.0, 1.05), (3.0, 0.15))
    s.rects.append(Rect((3.0, -0.6), (3.0, -1.6), 0.9, 2.0, (235, 205, 170)))       # window
    s.rects.append(Rect((1.0, 2.5), (1.9, 2.5), 0.0, 2.05, DARK, hole=True))        # open door
    truth = [((3.0, 0.6), 0.0), ((1.45, 2.5), math.pi / 2)]
    return s, truth


def distractors_scene() -> Scene:
    """Door-like things that are not doors: a wardrobe, patches of door colour, a picture."""
    s = Scene(walls=[((3.0, 5.0), (3.0, -5.0)), ((-1.0, 2.5), (3.0, 2.5)),
                     ((3.0, -2.5), (-1.0, -2.5))])
    # a door-coloured wardrobe 1.0 wide, 0.6 deep, 2.05 tall against the front wall
    s.boxes.append(([(2.4, 0.2), (3.0, 0.2), (3.0, 1.2), (2.4, 1.2)], 2.05, DOOR))
    s.rects.append(Rect((3.0, -0.3), (3.0, -1.3), 0.0, 1.2, DOOR))     # door-coloured, too low
    s.rects.append(Rect((3.0, -1.6), (3.0, -2.4), 1.2, 1.8, (60, 60, 160)))   # a picture
    s.rects.append(Rect((0.3, 2.5), (1.2, 2.5), 0.45, 1.75, DOOR))     # patch, off the floor
    # 1.9 m wide: wider than a door
    s.rects.append(Rect((2.4, -2.5), (0.5, -2.5), 0.0, 2.05, DOOR))
    return s


def turned(scene: Scene, yaw_rad: float) -> Scene:
    """
    Return the scene turned about the wearer's vertical axis.

    As if the wearer had turned the other way.
    """
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)

    def rot(xy):
        return (c * xy[0] - s * xy[1], s * xy[0] + c * xy[1])
    return Scene(walls=[(rot(a), rot(b)) for a, b in scene.walls],
                 rects=[replace(r, xy0=rot(r.xy0), xy1=rot(r.xy1)) for r in scene.rects],
                 boxes=[([rot(p) for p in corners], h, bgr) for corners, h, bgr in scene.boxes])


RIG = make_rig()
PLANE = chest_plane()


def save_picture(directory: Path, name: str, result) -> None:
    """Save the vertical view of a detection, drawn, as directory/test_<name>.png (for people)."""
    directory.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(directory / f'test_{name}.png'), draw_view(result))
