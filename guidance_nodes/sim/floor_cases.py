# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Floor cases unlike the Table IV ones (issue 13): floors the expansion was not tuned to.

A wide room whose floor fills the periphery, dark carpet in dim light, a polished floor that
mirrors windows and lamps, a chequered floor, a bordered rug on wood, stripes of sunlight, a
floor of nearly the walls' colour; the rig worn low (0.7-0.9 m, a wheelchair user or a child)
and high (1.6-1.7 m), pitched 30 to 60 deg. Each bag's rig.yaml states that mount.
"""
from __future__ import annotations

import math

from guidance_nodes.sim import palette as P
from guidance_nodes.sim.case_spec import Case
from guidance_nodes.sim.case_spec import lamp
from guidance_nodes.sim.case_spec import lamp_panel
from guidance_nodes.sim.case_spec import sun
from guidance_nodes.sim.layout import SceneBuilder
from guidance_nodes.sim.motion import Walk
from guidance_nodes.sim.room_parts import add_chair
from guidance_nodes.sim.room_parts import add_person
from guidance_nodes.sim.room_parts import add_table
from guidance_nodes.sim.scene import Cylinder
from guidance_nodes.sim.scene import Lighting
from guidance_nodes.sim.scene import Scene
import numpy as np


def _room(b: SceneBuilder, x0: float, y0: float, x1: float, y1: float, h: float, wall, *,
          thickness_m: float = 0.12) -> tuple[int, int, int, int]:
    """Four walls and a ceiling: (left +y, right -y, front +x, back -x) wall indices."""
    left = b.wall((x0, y1), (x1, y1), material=wall, height_m=h, thickness_m=thickness_m)
    right = b.wall((x0, y0), (x1, y0), material=wall, height_m=h, thickness_m=thickness_m)
    front = b.wall((x1, y0), (x1, y1), material=wall, height_m=h, thickness_m=thickness_m)
    back = b.wall((x0, y0), (x0, y1), material=wall, height_m=h, thickness_m=thickness_m)
    b.ceiling(x0, y0, x1, y1, z_m=h, material=P.CEILING)
    return left, right, front, back


def _start(rng: np.random.Generator, spread_m: float = 0.3) -> float:
    return float(rng.uniform(0, spread_m))


def _wide_room(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Build a 12 x 11 m hall of grey tiles under white walls, two lamps.

    The floor fills the fisheye's periphery at both sides, darkening toward the rim (vignetting and
    the lamps' falloff).
    """
    h = 3.0
    lamps = (lamp(3.0, 0.0, h - 0.1, 1.2), lamp(6.0, 3.0, h - 0.1, 1.0))
    light = Lighting(ambient_bgr=(0.45, 0.44, 0.42), lights=lamps, exposure=1.0, noise_sigma=2.0)
    b = SceneBuilder('indoor5_wide_room', floor=P.GREY_TILES, lighting=light)
    _left, _right, front, _back = _room(b, -2.0, -5.5, 10.0, 5.5, h, P.WHITE_PAINT)
    for x, y in ((3.0, 0.0), (6.0, 3.0)):
        lamp_panel(b, x, y, h)
    b.door(front, 4.5, 1.0, 2.1, 'closed', panel=P.DOOR_OAK, frame=P.FRAME_WHITE, handle=P.HANDLE)
    b.add([Cylinder((7.0, -3.0), 0.25, 0.0, h, P.WHITE_PAINT, 'pillar')])
    b.box((8.5, 4.6), (2.0, 0.9, 0.8), material=P.SOFA_BLUE, kind='sofa')
    b.add([Cylinder((9.2, -4.8), 0.2, 0.0, 0.45, P.PLANT_POT, 'plant')])
    walk = Walk(((0.0, 0.0), (3.0, 0.2), (5.0, -0.2)), speed_mps=1.0, start_m=_start(rng))
    return b.build(), walk


def _dark_carpet(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Build a lounge at night.

    Dark brown carpet, taupe walls, one weak floor lamp and a dim window, high gain; the rig worn
    low (a wheelchair user, 0.85 m, pitched 40 deg).
    """
    h = 2.5
    light = Lighting(ambient_bgr=(0.035, 0.032, 0.03),
                     lights=(lamp(4.6, -1.6, 1.5, 0.8, colour=(0.5, 0.75, 1.0), falloff_m=1.8),
                             sun((0.3, 0.8, -0.5), 0.08, colour=(1.0, 0.9, 0.8), shadows=False)),
                     exposure=3.6, noise_sigma=6.0)
    b = SceneBuilder('indoor6_dark_carpet', floor=P.DARK_CARPET, lighting=light)
    left, _right, front, _back = _room(b, -1.5, -2.8, 7.5, 2.8, h, P.TAUPE_PAINT)
    b.window(front, 3.2, 1.4, 0.9, 2.1, frame=P.WINDOW_FRAME, pane=P.WINDOW_PANE_DIM)
    b.door(left, 2.0, 0.85, 2.0, 'closed', panel=P.DOOR_DARK_WOOD, frame=P.FRAME_WHITE,
           handle=P.HANDLE)
    b.box((3.0, 2.3), (2.2, 0.9, 0.8), material=P.SOFA_DARK, kind='sofa')
    b.box((6.8, -2.3), (1.4, 0.4, 1.9), material=P.BOOKCASE, kind='bookcase')
    b.add(add_table((3.2, 1.0), size_xy=(1.0, 0.55), yaw_rad=0.0, height_m=0.4, top=P.TABLE_TOP,
                    legs=P.STEEL_LEGS))
    b.add([Cylinder((4.6, -1.6), 0.03, 0.0, 1.3, P.STEEL_LEGS, 'lamp_stand'),
           Cylinder((4.6, -1.6), 0.2, 1.3, 1.6, P.LAMP_SHADE, 'lamp_shade')])
    walk = Walk(((-0.8, -0.2), (2.0, 0.0), (4.0, 0.3)), speed_mps=0.7, height_m=0.85,
                pitch_deg=40.0,
                start_m=_start(rng, 0.2))
    return b.build(), walk


def _polished_hall(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Build an entrance hall whose polished dark granite floor mirrors windows and lamps.

    Its tall windows and lamp panels make bright streaks on the floor; the rig worn high (1.65 m,
    pitched 50 deg).
    """
    h = 3.2
    lamps = tuple(lamp(x, y, h - 0.1, 1.0, falloff_m=2.6)
                  for x, y in ((2.0, -1.5), (2.0, 1.5), (6.0, -1.5), (6.0, 1.5)))
    light = Lighting(ambient_bgr=(0.3, 0.3, 0.3), lights=lamps + (sun((0.3, -0.6, -0.75), 0.6),),
                     exposure=1.0, noise_sigma=2.0)
    b = SceneBuilder('indoor7_polished_hall', floor=P.DARK_GRANITE, lighting=light)
    left, right, front, _back = _room(b, -1.5, -3.5, 10.0, 3.5, h, P.BEIGE_PAINT, thickness_m=0.2)
    for along in (1.0, 3.6, 6.2, 8.8):
        b.window(left, along, 1.6, 0.3, 2.8, frame=P.WINDOW_FRAME, pane=P.WINDOW_PANE)
    for x, y in ((2.0, -1.5), (2.0, 1.5), (6.0, -1.5), (6.0, 1.5)):
        lamp_panel(b, x, y, h, size=(1.0, 0.4))
    b.door(front, 3.0, 1.4, 2.2, 'closed', panel=P.DOOR_DARK_WOOD, frame=P.FRAME_STEEL,
           handle=P.HANDLE)
    b.box((4.0, -3.5 + 0.1 + 0.25), (1.8, 0.5, 0.45), material=P.BENCH_WOOD, kind='bench')
    b.on_wall(right, 7.4, 1.6, 0.0, 1.0, depth_m=0.5, material=P.TABLE_WHITE,
              kind='reception_desk', side=1)
    b.add(add_person((7.5, 1.0), height_m=1.7, clothes=P.SHIRT_RED, trousers=P.JEANS, skin=P.SKIN))
    walk = Walk(((-0.8, 0.2), (3.0, 0.0), (6.0, -0.3)), speed_mps=1.1, height_m=1.65,
                pitch_deg=50.0,
                start_m=_start(rng))
    return b.build(), walk


def _checker_tiles(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Build a kitchen-diner with black and white tiles 0.4 m square.

    The seed holds both colours, and the white ones are as light as the walls; the rig pitched
    steeply (60 deg).
    """
    h = 2.6
    lamps = tuple(lamp(x, 0.0, h - 0.05, 1.1, colour=(0.8, 0.92, 1.0), falloff_m=2.4)
                  for x in (1.0, 4.5))
    light = Lighting(ambient_bgr=(0.25, 0.25, 0.24), lights=lamps, exposure=1.0, noise_sigma=2.0)
    b = SceneBuilder('indoor8_checker_tiles', floor=P.CHECKER_TILES, lighting=light)
    left, right, front, _back = _room(b, -1.5, -2.5, 7.5, 2.5, h, P.WHITE_PAINT)
    for x in (1.0, 4.5):
        lamp_panel(b, x, 0.0, h, size=(0.8, 0.3))
    b.on_wall(right, 0.5, 3.0, 0.0, 0.9, depth_m=0.6, material=P.CUPBOARD_WHITE,
              kind='kitchen_units', side=1)
    b.window(left, 2.0, 1.2, 0.9, 2.1, frame=P.WINDOW_FRAME, pane=P.WINDOW_PANE)
    b.door(front, 1.0, 0.9, 2.05, 'closed', panel=P.DOOR_GREY_BLUE, frame=P.FRAME_WHITE,
           handle=P.HANDLE)
    b.add(add_table((4.8, 1.2), size_xy=(1.2, 0.8), yaw_rad=0.0, height_m=0.75, top=P.TABLE_TOP,
                    legs=P.STEEL_LEGS))
    b.add(add_chair((4.8, 0.5), yaw_rad=math.pi / 2, seat=P.CHAIR_RED, legs=P.STEEL_LEGS))
    walk = Walk(((-0.8, -0.2), (2.0, 0.0), (4.0, -0.4)), speed_mps=0.9, height_m=1.3,
                pitch_deg=60.0,
                start_m=_start(rng))
    return b.build(), walk


def _rug_on_wood(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Build a living room of oak planks with a large rug in a dark blue border to one side.

    The rig worn by a child (0.72 m, pitched 30 deg: much of the view above the horizon).
    """
    h = 2.6
    light = Lighting(ambient_bgr=(0.4, 0.37, 0.33), lights=(sun((0.3, 0.7, -0.6), 0.8),
                                                            lamp(4.0, -1.0, h - 0.1, 0.5)),
                     exposure=1.05, noise_sigma=2.0)
    b = SceneBuilder('indoor9_rug_on_wood', floor=P.OAK_PLANKS, lighting=light)
    left, right, front, _back = _room(b, -1.5, -3.0, 8.0, 3.0, h, P.BEIGE_PAINT)
    b.window(right, 2.5, 1.8, 0.8, 2.2, frame=P.WINDOW_FRAME, pane=P.WINDOW_PANE)
    b.door(front, 3.8, 0.9, 2.05, 'closed', panel=P.DOOR_WHITE, frame=P.FRAME_WHITE,
           handle=P.HANDLE)
    b.decal((2.2, 0.9), (3.4, 2.4), material=P.RUG_BORDER)
    b.decal((2.2, 0.9), (2.9, 1.9), material=P.RUG_FIELD)
    b.box((4.0, 2.55), (2.2, 0.85, 0.8), material=P.SOFA_BLUE, kind='sofa')
    b.box((7.5, -2.0), (0.5, 1.6, 1.9), material=P.BOOKCASE, kind='bookcase')
    b.add(add_table((2.6, 1.3), size_xy=(1.0, 0.5), yaw_rad=0.0, height_m=0.42, top=P.TABLE_TOP,
                    legs=P.STEEL_LEGS))
    walk = Walk(((-0.8, -0.4), (2.5, -0.3), (5.0, 0.0)), speed_mps=0.8, height_m=0.72,
                pitch_deg=30.0,
                start_m=_start(rng))
    return b.build(), walk


def _sun_stripes(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Build a gallery with a row of tall narrow windows.

    A low sun lays stripes of sunlight across the pale floor between the piers' shadows; the rig
    worn high (1.7 m, pitched 35 deg).
    """
    h = 3.0
    light = Lighting(ambient_bgr=(0.34, 0.34, 0.33), lights=(sun((0.15, 0.8, -0.45), 2.2),),
                     exposure=1.0, noise_sigma=1.8)
    b = SceneBuilder('indoor10_sun_stripes', floor=P.PALE_LINOLEUM, lighting=light)
    _left, right, front, _back = _room(b, -1.5, -3.0, 11.0, 3.0, h, P.WHITE_PAINT,
                                       thickness_m=0.25)
    for k in range(10):
        b.window(right, 0.6 + 1.1 * k, 0.55, 0.35, 2.7, frame=P.WINDOW_FRAME, pane=P.WINDOW_PANE)
    b.door(front, 2.5, 1.0, 2.1, 'closed', panel=P.DOOR_OAK, frame=P.FRAME_WHITE, handle=P.HANDLE)
    b.box((6.0, 2.55), (2.0, 0.6, 0.45), material=P.BENCH_WOOD, kind='bench')
    b.add([Cylinder((9.0, 2.3), 0.2, 0.0, 0.45, P.PLANT_POT, 'plant')])
    walk = Walk(((-0.8, 0.3), (3.0, 0.0), (6.5, 0.2)), speed_mps=1.0, height_m=1.7, pitch_deg=35.0,
                start_m=_start(rng))
    return b.build(), walk


def _wall_coloured_floor(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Build an office whose beige floor is nearly the beige of its walls, under ceiling lamps.

    Only the light on them differs; a desk, a cabinet and a bin.
    """
    h = 2.7
    lamps = tuple(lamp(x, y, h - 0.05, 0.9, colour=(0.85, 0.92, 1.0), falloff_m=2.6)
                  for x, y in ((1.0, 0.0), (4.5, -1.0), (4.5, 1.5)))
    light = Lighting(ambient_bgr=(0.3, 0.29, 0.28), lights=lamps, exposure=1.05, noise_sigma=2.0)
    b = SceneBuilder('indoor11_wall_coloured_floor', floor=P.BEIGE_FLOOR, lighting=light)
    left, right, front, _back = _room(b, -1.5, -3.0, 7.5, 3.0, h, P.BEIGE_PAINT)
    for x, y in ((1.0, 0.0), (4.5, -1.0), (4.5, 1.5)):
        lamp_panel(b, x, y, h)
    b.door(front, 1.2, 0.9, 2.05, 'closed', panel=P.DOOR_OAK, frame=P.FRAME_WHITE, handle=P.HANDLE)
    b.door(left, 5.0, 0.9, 2.05, 'closed', panel=P.DOOR_LIGHT_GREY, frame=P.FRAME_WHITE,
           handle=P.HANDLE)
    b.box((4.8, -2.45), (1.6, 0.8, 0.74), material=P.TABLE_WHITE, kind='desk')
    b.on_wall(left, 1.0, 0.5, 0.0, 1.2, depth_m=0.45, material=P.DOOR_LIGHT_GREY, kind='cabinet',
              side=-1)
    b.add([Cylinder((6.8, 2.4), 0.16, 0.0, 0.55, P.BIN_GREY, 'bin')])
    walk = Walk(((-0.8, 0.0), (2.5, 0.2), (5.0, 0.0)), speed_mps=0.9, start_m=_start(rng))
    return b.build(), walk


FLOOR_CASES = (
    Case(
        'indoor5_wide_room',
        'indoor floor filling the periphery: a 12 x 11 m hall of grey tiles under white '
        'walls, darker toward the image rim (vignetting, lamp falloff); a pillar, a sofa, a plant',
        seed=111, build=_wide_room),
    Case(
        'indoor6_dark_carpet',
        'indoor floor, dark carpet in dim light: one weak lamp, taupe walls, high gain; '
        'the rig worn at 0.85 m (a wheelchair user), pitched 40 deg', seed=112, build=_dark_carpet
    ),
    Case(
        'indoor7_polished_hall',
        'indoor floor that mirrors: polished dark granite reflecting tall windows '
        'and lamp panels; the rig worn at 1.65 m, pitched 50 deg', seed=113, build=_polished_hall),
    Case(
        'indoor8_checker_tiles',
        'indoor patterned floor: black and white tiles 0.4 m square under white '
        'walls; the rig pitched 60 deg', seed=114, build=_checker_tiles),
    Case(
        'indoor9_rug_on_wood',
        'indoor patterned floor: a large rug with a dark border on oak planks; the rig '
        'worn by a child at 0.72 m, pitched 30 deg', seed=115, build=_rug_on_wood),
    Case(
        'indoor10_sun_stripes',
        'indoor floor crossed by stripes of low sunlight from a row of narrow windows; '
        'the rig worn at 1.7 m, pitched 35 deg', seed=116, build=_sun_stripes),
    Case(
        'indoor11_wall_coloured_floor',
        "indoor floor of nearly the walls' colour (beige on beige) under "
        'lamps: only light and the floor-wall edge tell them apart', seed=117,
        build=_wall_coloured_floor),
)


__all__ = ['FLOOR_CASES']
