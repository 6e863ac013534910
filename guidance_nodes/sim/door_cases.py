# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Door cases beyond the paper's five (issue 12, "The doors people meet").

They are registered in cases.CASES.

door6..door10 add what door1..door5 lack: double doors (1.6 and 1.8 m), doors seen obliquely up
to 70 deg, doors at 1 m and 6 m, doors partly hidden by a person or a chair, a jamb against a
room corner, panels of low contrast with the wall inside wide architraves, open doors to a dark
and to a lit room; and things that must not become doors: floor-length windows with a frame at
the bottom, the gap between two tall cabinets, wardrobes, cupboards, windows with a sill,
paintings and door-coloured wall patches.

`door_cases()` builds the Case list that cases.py registers.
"""
from __future__ import annotations

import math

from guidance_nodes.sim import palette as P
from guidance_nodes.sim.case_spec import Case
from guidance_nodes.sim.layout import SceneBuilder
from guidance_nodes.sim.layout import srgb
from guidance_nodes.sim.motion import Walk
from guidance_nodes.sim.room_parts import add_chair
from guidance_nodes.sim.room_parts import add_person
from guidance_nodes.sim.room_parts import wall_point
from guidance_nodes.sim.scene import Box
from guidance_nodes.sim.scene import DarkRegion
from guidance_nodes.sim.scene import Light
from guidance_nodes.sim.scene import Lighting
from guidance_nodes.sim.scene import Material
from guidance_nodes.sim.scene import Scene
import numpy as np

# Materials of these cases only (palette.py holds the shared ones).
# dE ~10 on beige
DOOR_BEIGE = Material('door_beige', srgb(200, 184, 156), 'paint', contrast=0.03, specular=0.15)
DOOR_PALE_GREY = Material('door_pale_grey', srgb(172, 174, 172), 'paint', contrast=0.03,
                          specular=0.15)
DOOR_GREEN = Material('door_green', srgb(70, 110, 90), 'paint', contrast=0.03, specular=0.2)
DOOR_WALNUT = Material('door_walnut', srgb(110, 76, 50), 'wood', contrast=0.15, specular=0.1)
ARCHITRAVE_DARK = Material('architrave_dark', srgb(80, 56, 40), 'wood', contrast=0.1)
ARCHITRAVE_WHITE = Material('architrave_white', srgb(246, 246, 242), 'paint', contrast=0.02,
                            specular=0.2)
LEAF_GAP = Material('leaf_gap', srgb(40, 38, 36), 'plain', ir_albedo=0.2)
WINDOW_FRAME_DARK = Material('window_frame_dark', srgb(70, 72, 76), 'plain', specular=0.4)
CABINET_GREY = Material('cabinet_grey', srgb(120, 124, 130), 'paint', contrast=0.03, specular=0.2)
WARM_WHITE_PAINT = Material('warm_white_paint', srgb(236, 230, 218), 'paint', contrast=0.04)
SAGE_PAINT = Material('sage_paint', srgb(182, 192, 170), 'paint', contrast=0.04)

CLOSED, OPEN = 'closed', 'open'
ARCHITRAVE_DEPTH_M = 0.02     # proud of the wall face (the door's own trim is 1.5 cm)


def _lamps(xs, y: float, z: float, intensity: float, *, colour=(0.85, 0.95, 1.0),
           falloff_m: float = 2.4) -> tuple[Light, ...]:
    """Ceiling lamps along x (point lights with shadows)."""
    return tuple(Light('point', colour, intensity, position=(x, y, z), falloff_m=falloff_m)
                 for x in xs)


def _daylight(direction, intensity: float) -> Light:
    d = np.asarray(direction, float)
    return Light('directional', (0.95, 0.98, 1.0), intensity,
                 direction=tuple(d / np.linalg.norm(d)))


def _room(b: SceneBuilder, x0: float, y0: float, x1: float, y1: float, *, material: Material,
          height_m: float) -> tuple[int, int, int, int]:
    """
    Four walls and a ceiling.

    Returns the walls (left y1, right y0, front x1, back x0), each drawn from its low-x (or low-y)
    end.
    """
    left = b.wall((x0, y1), (x1, y1), material=material, height_m=height_m)
    right = b.wall((x0, y0), (x1, y0), material=material, height_m=height_m)
    front = b.wall((x1, y0), (x1, y1), material=material, height_m=height_m)
    back = b.wall((x0, y0), (x0, y1), material=material, height_m=height_m)
    b.ceiling(x0, y0, x1, y1, z_m=height_m, material=P.CEILING)
    return left, right, front, back


def _side_room(b: SceneBuilder, x0: float, x1: float, y_wall: float, y_far: float, *,
               material: Material,
               height_m: float) -> None:
    """
    Build a room beside a corridor behind its wall at y_wall, seen through an open door.

    It has walls at x0, x1 and y_far, and a ceiling.
    """
    b.wall((x0, y_wall), (x0, y_far), material=material, height_m=height_m)
    b.wall((x0, y_far), (x1, y_far), material=material, height_m=height_m)
    b.wall((x1, y_far), (x1, y_wall), material=material, height_m=height_m)
    b.ceiling(x0, min(y_wall, y_far), x1, max(y_wall, y_far), z_m=height_m, material=P.CEILING)


def _face(b: SceneBuilder, wall: int, along_m: float,
          side: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """
    Return a point on a wall's face, its along and normal directions and the wall's yaw.

    side +1: the face left of the wall's start->end line.
    """
    w = b.walls[wall]
    point, yaw = wall_point(w.start, w.end, along_m)
    along = np.array([math.cos(yaw), math.sin(yaw)])
    normal = np.array([-along[1], along[0]]) * side
    return point + normal * 0.5 * w.thickness_m, along, normal, yaw


def _architrave(b: SceneBuilder, wall: int, along_m: float, width_m: float, height_m: float, *,
                side: float, material: Material, band_m: float = 0.1) -> None:
    """Build a wide frame (architrave) round a door opening on one face of the wall."""
    face, along, normal, yaw = _face(b, wall, along_m, side)
    out = normal * 0.5 * ARCHITRAVE_DEPTH_M
    for s0, s1, z0, z1 in ((-band_m, 0.0, 0.0, height_m + band_m),
                           (width_m, width_m + band_m, 0.0, height_m + band_m),
                           (0.0, width_m, height_m, height_m + band_m)):
        c = face + along * 0.5 * (s0 + s1) + out
        b.add([Box((c[0], c[1], 0.5 * (z0 + z1)), (0.5 * (s1 - s0), 0.5 * ARCHITRAVE_DEPTH_M, 0.5
                                                   * (z1 - z0)),
                   yaw, material, 'door_frame')])


def _double_door(b: SceneBuilder, wall: int, along_m: float, width_m: float, height_m: float, *,
                 panel: Material, frame: Material) -> None:
    """
    Build a closed double door.

    One opening of two leaves with the joint between them and a handle on each leaf, on both faces.
    """
    b.door(wall, along_m, width_m, height_m, CLOSED, panel=panel, frame=frame)
    for side in (-1.0, 1.0):
        face, along, normal, yaw = _face(b, wall, along_m + 0.5 * width_m, side)
        joint = face - normal * (0.5 * b.walls[wall].thickness_m - 0.021)   # on the leaves' face
        b.add([Box((joint[0], joint[1], 0.5 * height_m), (0.006, 0.003, 0.5 * height_m - 0.01),
                   yaw,
                   LEAF_GAP, 'door_joint')])
        for s in (-1.0, 1.0):
            h = joint + along * s * 0.09 + normal * 0.03
            b.add([Box((h[0], h[1], 1.02), (0.06, 0.012, 0.012), yaw, P.HANDLE, 'door_handle')])


def _french_window(b: SceneBuilder, wall: int, along_m: float, width_m: float, *, side: float,
                   frame_m: float = 0.12, top_m: float = 2.2) -> None:
    """
    Build a floor-length window.

    The pane from frame_m up, a dark frame across its foot and up its sides (on the room's face).
    """
    b.window(wall, along_m, width_m, frame_m, top_m, frame=WINDOW_FRAME_DARK, pane=P.WINDOW_PANE)
    face, along, normal, yaw = _face(b, wall, along_m, side)
    c = face + along * 0.5 * width_m + normal * 0.01
    b.add([Box((c[0], c[1], 0.5 * frame_m), (0.5 * width_m, 0.01, 0.5 * frame_m), yaw,
               WINDOW_FRAME_DARK,
               'window_frame')])
    for s in (0.0, width_m):
        e = face + along * s + normal * 0.01
        b.add([Box((e[0], e[1], 0.5 * top_m), (0.03, 0.01, 0.5 * top_m), yaw, WINDOW_FRAME_DARK,
                   'window_frame')])


# ----------------------------------------------------------------------------- the cases

def _x(x_m: float, x0_m: float = -1.5) -> float:
    """Distance along a wall drawn from x0_m of the point at x_m (the cases place things by x)."""
    return x_m - x0_m


def _door6_double_lobby(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Lobby under lamps.

    A 1.8 m double door ahead, a 1.6 m double door in the left wall seen at 50-70 deg, a single
    door; a floor-length window with a frame at its foot, a wardrobe.
    """
    h = 2.8
    light = Lighting(ambient_bgr=(0.2, 0.2, 0.2), lights=_lamps((0.5, 3.5, 6.0), 0.0, h - 0.05,
                                                                1.4),
                     exposure=1.15, noise_sigma=2.0)
    b = SceneBuilder('door6_double_lobby', floor=P.TERRAZZO, lighting=light)
    left, right, front, _back = _room(b, -1.5, -2.2, 7.5, 2.2, material=P.LIGHT_GREY_PAINT,
                                      height_m=h)
    # y -0.6 .. 1.2
    _double_door(b, front, 1.6, 1.8, 2.1, panel=P.DOOR_GREY_BLUE, frame=P.FRAME_STEEL)
    _double_door(b, left, _x(5.0), 1.6, 2.1, panel=P.DOOR_OAK, frame=P.FRAME_WHITE)
    b.door(left, _x(0.9), 0.9, 2.05, CLOSED, panel=P.DOOR_WHITE, frame=P.FRAME_STEEL,
           handle=P.HANDLE)
    _french_window(b, right, _x(3.0), 1.4, side=1.0)
    b.on_wall(right, _x(5.5), 1.0, 0.0, 2.05, depth_m=0.6, material=P.WARDROBE_OAK,
              kind='wardrobe', side=1)
    b.on_wall(right, _x(0.0), 1.0, 1.1, 1.8, depth_m=0.02, material=P.PICTURE, kind='picture',
              side=1)
    walk = Walk(((0.0, -0.5), (2.2, -0.7), (4.2, -0.5)), speed_mps=1.0,
                start_m=float(rng.uniform(0, 0.2)))
    return b.build(), walk


def _door7_people_chairs(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Corridor by daylight.

    A door half hidden by a person standing before it, one behind a chair, an open door to a lit
    room; the gap between two tall cabinets, a painting.
    """
    h = 2.6
    light = Lighting(ambient_bgr=(0.36, 0.35, 0.33),
                     lights=(_daylight((0.3, 0.6, -0.6), 0.8),)
                     + _lamps((7.6,), -3.0, h - 0.05, 1.6, falloff_m=2.5),
                     exposure=1.2, noise_sigma=2.0)
    b = SceneBuilder('door7_people_chairs', floor=P.GREY_TILES, lighting=light)
    left, right, _front, _back = _room(b, -1.5, -1.25, 12.0, 1.25, material=WARM_WHITE_PAINT,
                                       height_m=h)
    # the lit room behind the open door on the right
    _side_room(b, 5.8, 9.5, -1.25, -4.5, material=P.WHITE_PAINT, height_m=h)
    b.box((8.4, -3.8), (1.2, 0.6, 0.75), material=P.TABLE_WHITE, kind='desk')
    b.door(right, _x(2.0), 0.9, 2.05, CLOSED, panel=DOOR_GREEN, frame=P.FRAME_WHITE,
           handle=P.HANDLE)
    b.add(add_person((2.6, -0.85), height_m=1.75, clothes=P.SHIRT_RED, trousers=P.JEANS,
                     skin=P.SKIN,
                     yaw_rad=0.2))
    b.door(left, _x(3.6), 0.9, 2.05, CLOSED, panel=P.DOOR_OAK, frame=P.FRAME_WHITE,
           handle=P.HANDLE)
    b.add(add_chair((4.2, 0.88), yaw_rad=-math.pi / 2, seat=P.CHAIR_BLACK, legs=P.STEEL_LEGS))
    b.door(right, _x(6.2), 0.9, 2.05, OPEN, panel=P.DOOR_OAK, frame=P.FRAME_WHITE, room_side=-1.0)
    for x in (7.0, 8.7):   # two tall cabinets with a door-wide gap between them
        b.on_wall(left, _x(x), 0.9, 0.0, 2.05, depth_m=0.45, material=CABINET_GREY, kind='cabinet',
                  side=-1)
    b.on_wall(right, _x(9.0), 0.9, 1.1, 1.8, depth_m=0.02, material=P.PICTURE, kind='picture',
              side=1)
    walk = Walk(((0.0, 0.1), (3.0, -0.1), (6.0, 0.1)), speed_mps=1.0,
                start_m=float(rng.uniform(0, 0.2)))
    return b.build(), walk


def _door8_architraves(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Corridor of low-contrast panels.

    A beige door in a beige wall inside dark architraves, a pale grey door in a sage wall inside
    white ones, a door 5-8 m ahead at the corridor's end; a cupboard, a window with a sill.
    """
    h = 2.7
    light = Lighting(ambient_bgr=(0.18, 0.18, 0.17), lights=_lamps((0.5, 3.5, 6.5), 0.0, h - 0.05,
                                                                   1.3),
                     exposure=1.2, noise_sigma=2.0)
    b = SceneBuilder('door8_architraves', floor=P.OAK_PLANKS, lighting=light)
    x0, x1, y0, y1 = -1.5, 7.6, -1.3, 1.3
    left = b.wall((x0, y1), (x1, y1), material=P.BEIGE_PAINT, height_m=h)
    right = b.wall((x0, y0), (x1, y0), material=SAGE_PAINT, height_m=h)
    front = b.wall((x1, y0), (x1, y1), material=P.BEIGE_PAINT, height_m=h)
    b.wall((x0, y0), (x0, y1), material=P.BEIGE_PAINT, height_m=h)
    b.ceiling(x0, y0, x1, y1, z_m=h, material=P.CEILING)
    b.door(left, _x(1.9), 0.85, 2.05, CLOSED, panel=DOOR_BEIGE, frame=P.FRAME_WHITE,
           handle=P.HANDLE)
    _architrave(b, left, _x(1.9), 0.85, 2.05, side=-1.0, material=ARCHITRAVE_DARK)
    b.door(right, _x(3.1), 0.9, 2.05, CLOSED, panel=DOOR_PALE_GREY, frame=P.FRAME_WHITE,
           handle=P.HANDLE)
    _architrave(b, right, _x(3.1), 0.9, 2.05, side=1.0, material=ARCHITRAVE_WHITE)
    # y 0.3 .. 1.2
    b.door(front, 1.6, 0.9, 2.05, CLOSED, panel=DOOR_BEIGE, frame=P.FRAME_WHITE, handle=P.HANDLE)
    _architrave(b, front, 1.6, 0.9, 2.05, side=1.0, material=ARCHITRAVE_DARK)
    b.on_wall(left, _x(4.7), 1.0, 0.0, 0.9, depth_m=0.45, material=P.CUPBOARD_WHITE,
              kind='cupboard', side=-1)
    b.window(right, _x(-0.1), 1.4, 0.9, 2.2, frame=P.WINDOW_FRAME, pane=P.WINDOW_PANE)
    walk = Walk(((0.0, 0.0), (2.0, 0.15), (4.0, -0.05)), speed_mps=0.9,
                start_m=float(rng.uniform(0, 0.2)))
    return b.build(), walk


def _door9_corners(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Room by daylight.

    A closed door with one jamb against the room's corner, an open door to a dark room by the other
    corner, a wardrobe beside a door, a door-coloured patch off the floor.
    """
    h = 2.6
    light = Lighting(ambient_bgr=(0.40, 0.38, 0.36), lights=(_daylight((-0.3, -0.7, -0.6), 0.9),),
                     exposure=1.15, noise_sigma=2.0,
                     dark_regions=(DarkRegion(2.0, -6.0, 4.8, -2.46, 0.1),))
    b = SceneBuilder('door9_corners', floor=P.OAK_PLANKS, lighting=light)
    left, right, front, _back = _room(b, -1.5, -2.4, 4.8, 2.4, material=SAGE_PAINT, height_m=h)
    # the dark room behind the open door in the right wall, by the front-right corner
    _side_room(b, 2.0, 4.8, -2.4, -6.0, material=P.LIGHT_GREY_PAINT, height_m=h)
    # y 1.3 .. 2.2: its trim 2 cm from the left wall's face (y 2.34)
    b.door(front, 3.7, 0.9, 2.05, CLOSED, panel=DOOR_WALNUT, frame=P.FRAME_WHITE, handle=P.HANDLE)
    # x 3.7 .. 4.6: its trim 8 cm from the front wall's face (x 4.74)
    b.door(right, _x(3.7), 0.9, 2.05, OPEN, panel=DOOR_WALNUT, frame=P.FRAME_WHITE, room_side=-1.0)
    b.door(left, _x(-0.3), 0.85, 2.0, CLOSED, panel=P.DOOR_WHITE, frame=P.FRAME_STEEL,
           handle=P.HANDLE)
    b.on_wall(left, _x(0.8), 1.0, 0.0, 2.0, depth_m=0.6, material=P.WARDROBE_OAK, kind='wardrobe',
              side=-1)
    b.on_wall(front, 1.0, 0.9, 0.3, 2.05, depth_m=0.004, material=P.PATCH_OAK, kind='wall_patch',
              side=1)
    walk = Walk(((-0.6, 0.2), (1.4, -0.1), (2.6, -0.3)), speed_mps=0.8,
                start_m=float(rng.uniform(0, 0.2)))
    return b.build(), walk


def _door10_near_far(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Office corridor in dim daylight.

    Doors passed at 1 m, an open door to a dark room 2-6 m ahead, a door at the end 5-8 m away; a
    floor-length window, a cupboard, a painting.
    """
    h = 2.6
    light = Lighting(ambient_bgr=(0.30, 0.29, 0.28),
                     lights=(_daylight((0.5, -0.5, -0.7), 0.7),)
                     + _lamps((2.0, 6.0), 0.0, h - 0.05, 0.8),
                     exposure=1.3, noise_sigma=2.5,
                     dark_regions=(DarkRegion(4.3, 1.06, 8.0, 4.5, 0.1),))
    b = SceneBuilder('door10_near_far', floor=P.GREY_CARPET, lighting=light)
    left, right, front, _back = _room(b, -1.5, -1.0, 8.0, 1.0, material=P.WHITE_PAINT, height_m=h)
    _side_room(b, 4.3, 8.0, 1.0, 4.5, material=P.LIGHT_GREY_PAINT, height_m=h)
    b.door(right, _x(0.7), 0.9, 2.05, CLOSED, panel=DOOR_WALNUT, frame=P.FRAME_WHITE,
           handle=P.HANDLE)
    b.door(left, _x(1.4), 0.8, 2.0, CLOSED, panel=P.DOOR_GREY_BLUE, frame=P.FRAME_STEEL,
           handle=P.HANDLE)
    b.door(left, _x(4.7), 0.9, 2.05, OPEN, panel=DOOR_WALNUT, frame=P.FRAME_WHITE, room_side=1.0)
    # y -0.45 .. 0.45
    b.door(front, 0.55, 0.9, 2.05, CLOSED, panel=DOOR_GREEN, frame=P.FRAME_WHITE, handle=P.HANDLE)
    _french_window(b, right, _x(4.1), 1.2, side=1.0)
    b.on_wall(left, _x(-1.1), 1.0, 0.0, 0.85, depth_m=0.4, material=P.WARDROBE_OAK,
              kind='cupboard', side=-1)
    b.on_wall(right, _x(-1.2), 0.8, 1.1, 1.8, depth_m=0.02, material=P.PICTURE, kind='picture',
              side=1)
    walk = Walk(((-0.3, -0.2), (1.8, -0.15), (3.6, 0.1)), speed_mps=1.0,
                start_m=float(rng.uniform(0, 0.2)))
    return b.build(), walk


def door_cases() -> tuple:
    """Return the Cases of this module (cases.py registers them)."""
    return (
        Case(
            'door6_double_lobby',
            'doors (issue 12): double doors of 1.8 m ahead and 1.6 m seen at 45-70 deg, '
            'a single door; a floor-length window with a frame at its foot, a wardrobe, a picture',
            seed=206, build=_door6_double_lobby),
        Case(
            'door7_people_chairs',
            'doors (issue 12): a door half hidden by a person, one behind a chair, an '
            'open door to a lit room; the gap between two tall cabinets, a painting', seed=207,
            build=_door7_people_chairs),
        Case(
            'door8_architraves',
            'doors (issue 12): panels of low contrast with the wall inside wide architraves, '
            'with handles, a door 5-8 m ahead; a cupboard, a window with a sill', seed=208,
            build=_door8_architraves),
        Case(
            'door9_corners',
            'doors (issue 12): a closed door with one jamb against a corner, an open door to a'
            ' dark room by the other corner; a wardrobe beside a door, a door-coloured patch off'
            ' the floor', seed=209, build=_door9_corners),
        Case(
            'door10_near_far',
            'doors (issue 12): doors passed at 1 m, an open door to a dark room and a door at '
            'the end 5-8 m ahead; a floor-length window, a cupboard, a painting', seed=210,
            build=_door10_near_far),
    )
