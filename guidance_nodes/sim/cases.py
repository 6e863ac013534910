# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The named regression cases: a scene, a walk and sensor options per case, deterministic by seed.

Floor cases mirror the paper's Table IV (indoor: natural light of two intensities, strong
artificial light, dim light; outdoor: floor and walls of similar colour, irregular terrain),
door cases its Table III (doors 0.7-1.2 m wide, 2.0-2.1 m tall, closed and open, and
door-like things that are not doors), plus a cluttered room for free space and sectors and a
calibration case (a rig file whose extrinsics are off those it was rendered with).
"""
from __future__ import annotations

import math

from guidance_nodes.sim import drop_cases
from guidance_nodes.sim import palette as P
from guidance_nodes.sim.case_spec import Case
from guidance_nodes.sim.case_spec import ExtrinsicsOffset
from guidance_nodes.sim.case_spec import lamp as _lamp
from guidance_nodes.sim.case_spec import lamp_panel as _lamp_panel
from guidance_nodes.sim.case_spec import sun as _sun
from guidance_nodes.sim.door_cases import door_cases
from guidance_nodes.sim.floor_cases import FLOOR_CASES
from guidance_nodes.sim.layout import SceneBuilder
from guidance_nodes.sim.layout import srgb
from guidance_nodes.sim.motion import Walk
from guidance_nodes.sim.room_parts import add_chair
from guidance_nodes.sim.room_parts import add_person
from guidance_nodes.sim.room_parts import add_table
from guidance_nodes.sim.scene import Cylinder
from guidance_nodes.sim.scene import DarkRegion
from guidance_nodes.sim.scene import HeightField
from guidance_nodes.sim.scene import Lighting
from guidance_nodes.sim.scene import Material
from guidance_nodes.sim.scene import Scene
import numpy as np

# ----------------------------------------------------------------------------- indoor floors


def _indoor1_natural(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """Living room, oak planks, beige walls, daylight from two windows, a rug, sofa, shelves."""
    light = Lighting(ambient_bgr=(0.42, 0.38, 0.34),
                     lights=(_sun((0.35, -0.75, -0.55), 0.9),),
                     exposure=1.0, noise_sigma=2.0)
    b = SceneBuilder('indoor1_natural', floor=P.OAK_PLANKS, lighting=light)
    x0, x1, y0, y1, h = -1.5, 7.5, -2.6, 2.6, 2.6
    left = b.wall((x0, y1), (x1, y1), material=P.BEIGE_PAINT, height_m=h)
    b.wall((x0, y0), (x1, y0), material=P.BEIGE_PAINT, height_m=h)
    front = b.wall((x1, y0), (x1, y1), material=P.BEIGE_PAINT, height_m=h)
    b.wall((x0, y0), (x0, y1), material=P.BEIGE_PAINT, height_m=h)
    b.ceiling(x0, y0, x1, y1, z_m=h, material=P.CEILING)
    b.window(left, 1.8, 1.4, 0.9, 2.2, frame=P.WINDOW_FRAME, pane=P.WINDOW_PANE)
    b.window(left, 5.0, 1.4, 0.9, 2.2, frame=P.WINDOW_FRAME, pane=P.WINDOW_PANE)
    b.door(front, 3.2, 0.9, 2.05, 'closed', panel=P.DOOR_WHITE, frame=P.FRAME_WHITE,
           handle=P.HANDLE)
    b.box((4.3, y0 + 0.5), (2.0, 0.9, 0.8), material=P.SOFA_BLUE, kind='sofa')
    b.box((1.5, y0 + 0.2), (1.2, 0.35, 1.9), material=P.BOOKCASE, kind='bookcase')
    b.box((6.9, y1 - 0.5), (0.5, 0.5, 0.45), material=P.CARDBOARD, kind='box')
    b.add(add_table((4.4, -1.0), size_xy=(1.1, 0.6), yaw_rad=0.0, height_m=0.42, top=P.TABLE_TOP,
                    legs=P.STEEL_LEGS))
    b.decal((4.4, -0.9), (2.4, 1.6), material=P.RUG)
    b.add([_plant((6.9, -2.1))])
    b.on_wall(front, 1.0, 1.0, 1.2, 1.8, depth_m=0.02, material=P.PICTURE, kind='picture', side=-1)
    walk = Walk(((-0.6, 0.4), (2.2, 0.2), (4.6, 0.6)), speed_mps=1.0,
                start_m=float(rng.uniform(0, 0.2)))
    return b.build(), walk


def _plant(xy):
    return Cylinder(tuple(xy), 0.2, 0.0, 0.45, P.PLANT_POT, 'plant')


# ----------------------------------------------------------------------------- doors

def _door1_corridor_natural(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Corridor lit by daylight.

    Closed doors both sides, an open door to a dark room, a window with its sill 1 m up, a picture
    and a door-coloured wall patch.
    """
    light = Lighting(ambient_bgr=(0.40, 0.38, 0.36),
                     lights=(_sun((-0.4, 0.6, -0.6), 0.8),),
                     exposure=1.25, noise_sigma=2.0,
                     dark_regions=(DarkRegion(5.5, 1.16, 9.0, 4.5, 0.12),))
    b = SceneBuilder('door1_corridor_natural', floor=P.GREY_TILES, lighting=light)
    h = 2.6
    left = b.wall((-1.5, 1.1), (12.0, 1.1), material=P.WHITE_PAINT, height_m=h)
    right = b.wall((-1.5, -1.1), (12.0, -1.1), material=P.WHITE_PAINT, height_m=h)
    end = b.wall((12.0, -1.1), (12.0, 1.1), material=P.WHITE_PAINT, height_m=h)
    b.wall((-1.5, -1.1), (-1.5, 1.1), material=P.WHITE_PAINT, height_m=h)
    b.ceiling(-1.5, -1.1, 12.0, 1.1, z_m=h, material=P.CEILING)
    # the dark room behind the open door
    b.wall((5.5, 1.1), (5.5, 4.5), material=P.LIGHT_GREY_PAINT, height_m=h)
    b.wall((5.5, 4.5), (9.0, 4.5), material=P.LIGHT_GREY_PAINT, height_m=h)
    b.wall((9.0, 4.5), (9.0, 1.1), material=P.LIGHT_GREY_PAINT, height_m=h)
    b.ceiling(5.5, 1.1, 9.0, 4.5, z_m=h, material=P.CEILING)
    b.box((8.0, 3.8), (1.2, 0.6, 0.75), material=P.TABLE_WHITE, kind='desk')

    b.door(left, 3.9, 0.9, 2.05, 'closed', panel=P.DOOR_OAK, frame=P.FRAME_WHITE, handle=P.HANDLE)
    b.door(left, 7.0, 0.82, 2.0, 'open', panel=P.DOOR_OAK, frame=P.FRAME_WHITE, room_side=1.0)
    b.door(right, 5.4, 1.0, 2.1, 'closed', panel=P.DOOR_GREY_BLUE, frame=P.FRAME_STEEL,
           handle=P.HANDLE)
    b.window(right, 9.0, 1.6, 1.0, 2.2, frame=P.WINDOW_FRAME, pane=P.WINDOW_PANE)
    b.window(end, 0.5, 1.2, 0.8, 2.2, frame=P.WINDOW_FRAME, pane=P.WINDOW_PANE)
    b.on_wall(right, 2.2, 0.8, 1.2, 1.8, depth_m=0.02, material=P.PICTURE, kind='picture', side=1)
    b.on_wall(left, 10.0, 0.9, 0.45, 1.75, depth_m=0.004, material=P.PATCH_OAK, kind='wall_patch',
              side=-1)
    walk = Walk(((0.0, -0.1), (3.0, 0.1), (6.0, 0.0)), speed_mps=1.0,
                start_m=float(rng.uniform(0, 0.3)))
    return b.build(), walk


def _indoor2_natural_bright(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Bright hall.

    Low-sill windows along one side let the sun in; sun patches on light tiles overexpose, window
    bars cast shadows; a pillar, benches, plants and a person.
    """
    light = Lighting(ambient_bgr=(0.5, 0.48, 0.46), lights=(_sun((0.25, -0.65, -0.72), 2.6),),
                     exposure=1.05, noise_sigma=1.5)
    b = SceneBuilder('indoor2_natural_bright', floor=P.GREY_TILES, lighting=light)
    x0, x1, y0, y1, h = -1.5, 11.0, -3.0, 3.0, 3.0
    left = b.wall((x0, y1), (x1, y1), material=P.WHITE_PAINT, height_m=h, thickness_m=0.2)
    b.wall((x0, y0), (x1, y0), material=P.WHITE_PAINT, height_m=h, thickness_m=0.2)
    front = b.wall((x1, y0), (x1, y1), material=P.WHITE_PAINT, height_m=h, thickness_m=0.2)
    b.wall((x0, y0), (x0, y1), material=P.WHITE_PAINT, height_m=h, thickness_m=0.2)
    b.ceiling(x0, y0, x1, y1, z_m=h, material=P.CEILING)
    for along in (0.6, 3.2, 5.8, 8.4):
        b.window(left, along, 1.9, 0.55, 2.6, frame=P.WINDOW_FRAME, pane=P.WINDOW_PANE)
    b.door(front, 2.5, 1.2, 2.1, 'closed', panel=P.DOOR_GREY_BLUE, frame=P.FRAME_STEEL,
           handle=P.HANDLE)
    b.add([Cylinder((5.5, -1.2), 0.22, 0.0, h, P.WHITE_PAINT, 'pillar')])
    b.box((3.0, y0 + 0.45), (1.8, 0.5, 0.45), material=P.BENCH_WOOD, kind='bench')
    b.box((8.0, y0 + 0.45), (1.8, 0.5, 0.45), material=P.BENCH_WOOD, kind='bench')
    b.add([_plant((9.8, 2.3)), _plant((1.2, 2.4))])
    b.add(add_person((7.8, 1.2), height_m=1.72, clothes=P.SHIRT_GREEN, trousers=P.JEANS,
                     skin=P.SKIN))
    walk = Walk(((-0.8, -0.3), (3.0, 0.0), (6.5, 0.4)), speed_mps=1.1,
                start_m=float(rng.uniform(0, 0.3)))
    return b.build(), walk


def _indoor3_artificial(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Corridor under strong ceiling lamps.

    Polished stone floor with highlights and mirrored walls and lamps, pale blue walls, a vending
    machine, a bin, a bench.
    """
    h = 2.7
    lamps = tuple(_lamp(x, 0.0, h - 0.05, 1.5, colour=(0.72, 0.88, 1.0), falloff_m=2.0)
                  for x in (0.5, 3.5, 6.5, 9.5, 12.5))
    light = Lighting(ambient_bgr=(0.12, 0.13, 0.14), lights=lamps, exposure=1.1, noise_sigma=2.0)
    b = SceneBuilder('indoor3_artificial', floor=P.POLISHED_STONE, lighting=light)
    left = b.wall((-1.5, 1.5), (15.0, 1.5), material=P.PALE_BLUE_PAINT, height_m=h)
    right = b.wall((-1.5, -1.5), (15.0, -1.5), material=P.PALE_BLUE_PAINT, height_m=h)
    b.wall((15.0, -1.5), (15.0, 1.5), material=P.PALE_BLUE_PAINT, height_m=h)
    b.wall((-1.5, -1.5), (-1.5, 1.5), material=P.PALE_BLUE_PAINT, height_m=h)
    b.ceiling(-1.5, -1.5, 15.0, 1.5, z_m=h, material=P.CEILING)
    for x in (0.5, 3.5, 6.5, 9.5, 12.5):
        _lamp_panel(b, x, 0.0, h, size=(1.2, 0.3))
    b.door(left, 4.6, 0.9, 2.05, 'closed', panel=P.DOOR_WHITE, frame=P.FRAME_STEEL,
           handle=P.HANDLE)
    b.door(right, 8.4, 0.9, 2.05, 'closed', panel=P.DOOR_WHITE, frame=P.FRAME_STEEL,
           handle=P.HANDLE)
    b.box((6.8, 1.5 - 0.06 - 0.4), (0.9, 0.8, 1.8), material=P.VENDING_RED, kind='vending_machine')
    b.add([Cylinder((2.6, -1.2), 0.2, 0.0, 0.7, P.BIN_GREY, 'bin')])
    b.box((11.0, -1.5 + 0.06 + 0.25), (1.6, 0.45, 0.45), material=P.BENCH_WOOD, kind='bench')
    b.on_wall(right, 5.0, 1.2, 1.1, 1.9, depth_m=0.02, material=P.PICTURE, kind='picture', side=1)
    walk = Walk(((-0.8, 0.2), (4.0, -0.2), (8.0, 0.2)), speed_mps=1.0,
                start_m=float(rng.uniform(0, 0.3)))
    return b.build(), walk


def _indoor4_dim(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Living room at dusk.

    One weak floor lamp and a dim window; grey carpet among grey-beige walls and dark furniture;
    the camera gain is high (noise).
    """
    h = 2.5
    light = Lighting(ambient_bgr=(0.05, 0.045, 0.04),
                     lights=(_lamp(5.2, 1.8, 1.6, 0.9, colour=(0.55, 0.8, 1.0), falloff_m=1.6),
                             _sun((0.2, -0.8, -0.4), 0.12, colour=(1.0, 0.9, 0.8), shadows=False)),
                     exposure=3.2, noise_sigma=5.5)
    b = SceneBuilder('indoor4_dim', floor=P.GREY_CARPET, lighting=light)
    x0, x1, y0, y1 = -1.5, 7.0, -2.4, 2.4
    left = b.wall((x0, y1), (x1, y1), material=P.LIGHT_GREY_PAINT, height_m=h)
    b.wall((x0, y0), (x1, y0), material=P.LIGHT_GREY_PAINT, height_m=h)
    front = b.wall((x1, y0), (x1, y1), material=P.LIGHT_GREY_PAINT, height_m=h)
    b.wall((x0, y0), (x0, y1), material=P.LIGHT_GREY_PAINT, height_m=h)
    b.ceiling(x0, y0, x1, y1, z_m=h, material=P.CEILING)
    b.window(front, 0.8, 1.4, 0.9, 2.1, frame=P.WINDOW_FRAME, pane=P.WINDOW_PANE_DIM)
    b.door(left, 1.0, 0.85, 2.0, 'closed', panel=P.DOOR_DARK_WOOD, frame=P.FRAME_WHITE,
           handle=P.HANDLE)
    b.box((3.6, y0 + 0.5), (2.2, 0.9, 0.8), material=P.SOFA_DARK, kind='sofa')
    b.box((6.4, y0 + 0.55), (0.8, 0.8, 0.8), material=P.SOFA_DARK, kind='armchair')
    b.box((5.2, y1 - 0.25), (1.6, 0.4, 1.9), material=P.BOOKCASE, kind='bookcase')
    b.add(add_table((3.5, -0.8), size_xy=(1.0, 0.55), yaw_rad=0.1, height_m=0.4, top=P.TABLE_TOP,
                    legs=P.STEEL_LEGS))
    b.add([Cylinder((5.2, 1.8), 0.03, 0.0, 1.45, P.STEEL_LEGS, 'lamp_stand'),
           Cylinder((5.2, 1.8), 0.2, 1.45, 1.75, P.LAMP_SHADE, 'lamp_shade')])
    walk = Walk(((-0.8, 0.3), (2.0, 0.1), (4.2, 0.4)), speed_mps=0.8,
                start_m=float(rng.uniform(0, 0.2)))
    return b.build(), walk


# ----------------------------------------------------------------------------- outdoor floors

def _outdoor1_similar_colours(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Courtyard on a cloudy day.

    Sand-grey paving between rendered walls of nearly the same colour, a low stone wall, planters,
    benches, a lamp post.
    """
    light = Lighting(ambient_bgr=(0.62, 0.62, 0.6), lights=(_sun((-0.3, -0.5, -0.8), 0.35,
                                                                 colour=(0.9, 0.95, 1.0)),),
                     exposure=1.0, noise_sigma=1.8, sky_bgr=(0.95, 0.88, 0.82))
    b = SceneBuilder('outdoor1_similar_colours', floor=P.CONCRETE_PAVING, lighting=light,
                     outdoor=True,
                     depth_speckle=0.02)
    b.wall((-3.0, 4.0), (22.0, 4.0), material=P.SAND_RENDER, height_m=7.0, thickness_m=0.4)
    front = b.wall((22.0, -8.0), (22.0, 4.0), material=P.SAND_RENDER, height_m=9.0,
                   thickness_m=0.4)
    b.wall((-3.0, -3.8), (14.0, -3.8), material=P.STONE_WALL, height_m=0.5, thickness_m=0.35)
    b.door(front, 7.0, 1.2, 2.1, 'closed', panel=P.DOOR_DARK_WOOD, frame=P.STONE_WALL)
    for x in (3.0, 9.0, 15.0):
        b.box((x, 3.2), (1.4, 1.0, 0.6), material=P.STONE_WALL, kind='planter')
        b.box((x, 3.2), (1.3, 0.9, 0.35), material=P.HEDGE, kind='planter_plants', z0=0.6)
    b.box((6.0, -3.1), (1.8, 0.5, 0.45), material=P.BENCH_WOOD, kind='bench')
    b.box((12.0, -3.1), (1.8, 0.5, 0.45), material=P.BENCH_WOOD, kind='bench')
    b.add([Cylinder((8.0, -2.6), 0.07, 0.0, 4.0, P.POST_GREY, 'lamp_post')])
    walk = Walk(((-1.0, 0.2), (4.0, -0.1), (9.0, 0.3)), speed_mps=1.1,
                start_m=float(rng.uniform(0, 0.3)))
    return b.build(), walk


def _outdoor2_irregular(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Park path.

    Gravel and dirt with grass patches over bumps of a few cm, trees, a hedge, boulders and a
    bench; a cloudy sky with a weak sun.
    """
    light = Lighting(ambient_bgr=(0.55, 0.56, 0.55), lights=(_sun((0.4, 0.5, -0.75), 0.6,
                                                                  colour=(0.85, 0.95, 1.0)),),
                     exposure=1.05, noise_sigma=1.8, sky_bgr=(0.95, 0.85, 0.75))
    field = HeightField.random(rng, amplitude_m=0.035, extent_m=12.0, bumps=40)
    b = SceneBuilder('outdoor2_irregular', floor=P.TERRAIN, lighting=light, outdoor=True,
                     height_field=field, depth_speckle=0.02)
    trees = [(4.0, 3.0), (9.5, -3.5), (13.0, 2.5), (2.0, -4.5), (17.0, -1.5), (7.0, 5.5)]
    for x, y in trees:
        b.add([Cylinder((x, y), 0.16, 0.0, 2.6, P.TRUNK, 'tree'),
               Cylinder((x, y), 1.6, 2.6, 5.0, P.HEDGE, 'canopy')])
    b.box((8.0, 3.0), (5.0, 0.9, 1.1), material=P.HEDGE, kind='hedge')
    b.box((6.0, -2.3), (1.8, 0.5, 0.45), yaw_rad=0.15, material=P.BENCH_WOOD, kind='bench')
    for x, y, s, yaw in ((3.0, -1.6, 0.45, 0.4), (11.0, 1.2, 0.6, 1.1), (14.5, -2.5, 0.5, 0.2)):
        b.box((x, y), (s, 0.8 * s, 0.6 * s), yaw_rad=yaw, material=P.BOULDER, kind='boulder')
    walk = Walk(((-1.0, 0.0), (4.0, 0.3), (9.0, -0.2)), speed_mps=1.0,
                start_m=float(rng.uniform(0, 0.3)))
    return b.build(), walk


# ----------------------------------------------------------------------------- more doors

def _door2_office_natural(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Office by daylight.

    An open door (dark room behind), a white door in a light grey wall, a wardrobe and a cupboard
    of door-like wood, a window with a sill.
    """
    light = Lighting(ambient_bgr=(0.42, 0.4, 0.38), lights=(_sun((0.3, 0.7, -0.6), 1.2),),
                     exposure=1.15, noise_sigma=2.0,
                     dark_regions=(DarkRegion(7.06, -1.0, 10.0, 3.0, 0.1),))
    b = SceneBuilder('door2_office_natural', floor=P.OAK_PLANKS, lighting=light)
    x0, x1, y0, y1, h = -1.5, 7.0, -2.8, 2.8, 2.6
    left = b.wall((x0, y1), (x1, y1), material=P.LIGHT_GREY_PAINT, height_m=h)
    right = b.wall((x0, y0), (x1, y0), material=P.LIGHT_GREY_PAINT, height_m=h)
    front = b.wall((x1, y0), (x1, y1), material=P.LIGHT_GREY_PAINT, height_m=h)
    b.wall((x0, y0), (x0, y1), material=P.LIGHT_GREY_PAINT, height_m=h)
    b.ceiling(x0, y0, x1, y1, z_m=h, material=P.CEILING)
    # the dark room behind the open door in the front wall
    b.wall((x1, -1.0), (10.0, -1.0), material=P.LIGHT_GREY_PAINT, height_m=h)
    b.wall((10.0, -1.0), (10.0, 3.0), material=P.LIGHT_GREY_PAINT, height_m=h)
    b.wall((x1, 3.0), (10.0, 3.0), material=P.LIGHT_GREY_PAINT, height_m=h)
    b.ceiling(x1, -1.0, 10.0, 3.0, z_m=h, material=P.CEILING)
    b.box((9.3, 1.0), (0.8, 1.6, 0.75), material=P.TABLE_WHITE, kind='desk')
    b.door(front, 3.4, 1.0, 2.05, 'open', panel=P.DOOR_OAK, frame=P.FRAME_WHITE, room_side=1.0)
    b.door(left, 4.3, 0.8, 2.0, 'closed', panel=P.DOOR_WHITE, frame=P.FRAME_WHITE, handle=P.HANDLE)
    b.window(right, 3.5, 1.6, 0.9, 2.2, frame=P.WINDOW_FRAME, pane=P.WINDOW_PANE)
    # door-like things
    b.on_wall(left, 1.6, 1.0, 0.1, 2.0, depth_m=0.6, material=P.WARDROBE_OAK, kind='wardrobe',
              side=-1)
    b.on_wall(left, 1.6, 1.0, 0.0, 0.1, depth_m=0.55, material=P.PLINTH_DARK,
              kind='wardrobe_plinth', side=-1)
    b.on_wall(right, 6.0, 0.9, 0.0, 0.9, depth_m=0.45, material=P.WARDROBE_OAK, kind='cupboard',
              side=1)
    b.add(add_table((2.0, -1.8), size_xy=(1.4, 0.7), yaw_rad=0.0, height_m=0.74, top=P.TABLE_WHITE,
                    legs=P.STEEL_LEGS))
    b.add(add_chair((2.0, -1.1), yaw_rad=-math.pi / 2, seat=P.CHAIR_BLACK, legs=P.STEEL_LEGS))
    walk = Walk(((-0.8, 0.0), (2.5, 0.3), (5.0, 0.8)), speed_mps=0.9,
                start_m=float(rng.uniform(0, 0.2)))
    return b.build(), walk


def _door3_hall_artificial(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Hallway under lamps.

    Doors of 0.7, 0.8, 0.9 (open) and 1.2 m, a door-coloured wall patch, pictures and a cupboard;
    terrazzo floor.
    """
    h = 2.7
    lamps = tuple(_lamp(x, 0.0, h - 0.05, 1.2, colour=(0.8, 0.92, 1.0), falloff_m=2.4)
                  for x in (0.0, 3.5, 7.0, 10.5))
    light = Lighting(ambient_bgr=(0.16, 0.16, 0.16), lights=lamps, exposure=1.2, noise_sigma=2.2,
                     dark_regions=(DarkRegion(5.5, 1.36, 9.5, 5.0, 0.1),))
    b = SceneBuilder('door3_hall_artificial', floor=P.TERRAZZO, lighting=light)
    left = b.wall((-1.5, 1.3), (13.0, 1.3), material=P.BEIGE_PAINT, height_m=h)
    right = b.wall((-1.5, -1.3), (13.0, -1.3), material=P.BEIGE_PAINT, height_m=h)
    b.wall((13.0, -1.3), (13.0, 1.3), material=P.BEIGE_PAINT, height_m=h)
    b.wall((-1.5, -1.3), (-1.5, 1.3), material=P.BEIGE_PAINT, height_m=h)
    b.ceiling(-1.5, -1.3, 13.0, 1.3, z_m=h, material=P.CEILING)
    for x in (0.0, 3.5, 7.0, 10.5):
        _lamp_panel(b, x, 0.0, h)
    b.wall((5.5, 1.3), (5.5, 5.0), material=P.BEIGE_PAINT, height_m=h)
    b.wall((5.5, 5.0), (9.5, 5.0), material=P.BEIGE_PAINT, height_m=h)
    b.wall((9.5, 5.0), (9.5, 1.3), material=P.BEIGE_PAINT, height_m=h)
    b.ceiling(5.5, 1.3, 9.5, 5.0, z_m=h, material=P.CEILING)
    b.door(right, 3.0, 0.7, 2.0, 'closed', panel=P.DOOR_RED, frame=P.FRAME_WHITE, handle=P.HANDLE)
    b.door(left, 4.2, 0.8, 2.05, 'closed', panel=P.DOOR_OAK, frame=P.FRAME_WHITE, handle=P.HANDLE)
    b.door(left, 8.3, 0.9, 2.05, 'open', panel=P.DOOR_OAK, frame=P.FRAME_WHITE, room_side=1.0)
    b.door(right, 7.5, 1.2, 2.1, 'closed', panel=P.DOOR_LIGHT_GREY, frame=P.FRAME_STEEL,
           handle=P.HANDLE)
    b.on_wall(left, 1.5, 0.9, 0.5, 1.8, depth_m=0.004, material=P.PATCH_OAK, kind='wall_patch',
              side=-1)
    b.on_wall(right, 5.3, 0.9, 1.2, 1.8, depth_m=0.02, material=P.PICTURE, kind='picture', side=1)
    b.on_wall(left, 10.5, 1.0, 1.3, 1.9, depth_m=0.02, material=P.PICTURE, kind='picture', side=-1)
    b.on_wall(right, 10.0, 1.2, 0.0, 0.95, depth_m=0.45, material=P.CUPBOARD_WHITE,
              kind='cupboard', side=1)
    walk = Walk(((-0.8, 0.1), (3.0, -0.1), (6.5, 0.1)), speed_mps=1.0,
                start_m=float(rng.uniform(0, 0.3)))
    return b.build(), walk


def _door4_dim_artificial(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Dim corridor with weak lamps.

    Dark wood doors, an open door to a dark room and one to a lit room, a wardrobe-like cabinet;
    grey carpet.
    """
    h = 2.6
    lamps = (_lamp(1.5, 0.0, h - 0.05, 0.45, colour=(0.6, 0.85, 1.0), falloff_m=2.0),
             _lamp(7.0, 0.0, h - 0.05, 0.45, colour=(0.6, 0.85, 1.0), falloff_m=2.0),
             _lamp(6.3, -3.0, h - 0.05, 1.6, colour=(0.85, 0.95, 1.0), falloff_m=2.5))
    light = Lighting(ambient_bgr=(0.05, 0.05, 0.05), lights=lamps, exposure=2.4, noise_sigma=4.5,
                     dark_regions=(DarkRegion(2.5, 1.16, 6.0, 4.5, 0.1),))
    b = SceneBuilder('door4_dim_artificial', floor=P.GREY_CARPET, lighting=light)
    left = b.wall((-1.5, 1.1), (11.0, 1.1), material=P.LIGHT_GREY_PAINT, height_m=h)
    right = b.wall((-1.5, -1.1), (11.0, -1.1), material=P.LIGHT_GREY_PAINT, height_m=h)
    b.wall((11.0, -1.1), (11.0, 1.1), material=P.LIGHT_GREY_PAINT, height_m=h)
    b.wall((-1.5, -1.1), (-1.5, 1.1), material=P.LIGHT_GREY_PAINT, height_m=h)
    b.ceiling(-1.5, -1.1, 11.0, 1.1, z_m=h, material=P.CEILING)
    for x in (1.5, 7.0):
        _lamp_panel(b, x, 0.0, h, size=(0.4, 0.4))
    # dark room (left) and lit room (right)
    b.wall((2.5, 1.1), (2.5, 4.5), material=P.LIGHT_GREY_PAINT, height_m=h)
    b.wall((2.5, 4.5), (6.0, 4.5), material=P.LIGHT_GREY_PAINT, height_m=h)
    b.wall((6.0, 4.5), (6.0, 1.1), material=P.LIGHT_GREY_PAINT, height_m=h)
    b.ceiling(2.5, 1.1, 6.0, 4.5, z_m=h, material=P.CEILING)
    b.wall((4.5, -1.1), (4.5, -4.5), material=P.WHITE_PAINT, height_m=h)
    b.wall((4.5, -4.5), (8.5, -4.5), material=P.WHITE_PAINT, height_m=h)
    b.wall((8.5, -4.5), (8.5, -1.1), material=P.WHITE_PAINT, height_m=h)
    b.ceiling(4.5, -4.5, 8.5, -1.1, z_m=h, material=P.CEILING)
    b.box((7.6, -3.5), (1.2, 0.7, 0.75), material=P.TABLE_WHITE, kind='desk')
    b.door(left, 5.0, 0.9, 2.05, 'open', panel=P.DOOR_DARK_WOOD, frame=P.FRAME_WHITE,
           room_side=1.0)
    b.door(right, 6.5, 0.9, 2.05, 'open', panel=P.DOOR_DARK_WOOD, frame=P.FRAME_WHITE,
           room_side=-1.0)
    b.door(left, 2.0, 0.85, 2.0, 'closed', panel=P.DOOR_DARK_WOOD, frame=P.FRAME_WHITE,
           handle=P.HANDLE)
    b.door(right, 2.6, 0.85, 2.0, 'closed', panel=P.DOOR_DARK_WOOD, frame=P.FRAME_WHITE,
           handle=P.HANDLE)
    b.on_wall(left, 8.4, 1.0, 0.08, 1.95, depth_m=0.55, material=P.DOOR_DARK_WOOD, kind='wardrobe',
              side=-1)
    walk = Walk(((-0.8, 0.0), (3.0, 0.1), (6.0, -0.1)), speed_mps=0.9,
                start_m=float(rng.uniform(0, 0.3)))
    return b.build(), walk


def _door5_bright_artificial(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Strongly lit clinic corridor.

    Light grey doors in white walls (low contrast), a window with a low sill, a tall cabinet, a
    door-coloured patch down to the floor but 1.2 m tall, glossy linoleum.
    """
    h = 2.8
    lamps = tuple(_lamp(x, 0.0, h - 0.05, 2.4, colour=(1.0, 1.0, 0.95), falloff_m=2.6)
                  for x in (0.0, 3.0, 6.0, 9.0, 12.0))
    light = Lighting(ambient_bgr=(0.25, 0.25, 0.25), lights=lamps, exposure=0.9, noise_sigma=1.5)
    b = SceneBuilder('door5_bright_artificial', floor=P.LINOLEUM_GREEN, lighting=light)
    left = b.wall((-1.5, 1.2), (14.0, 1.2), material=P.WHITE_PAINT, height_m=h)
    right = b.wall((-1.5, -1.2), (14.0, -1.2), material=P.WHITE_PAINT, height_m=h)
    b.wall((14.0, -1.2), (14.0, 1.2), material=P.WHITE_PAINT, height_m=h)
    b.wall((-1.5, -1.2), (-1.5, 1.2), material=P.WHITE_PAINT, height_m=h)
    b.ceiling(-1.5, -1.2, 14.0, 1.2, z_m=h, material=P.CEILING)
    for x in (0.0, 3.0, 6.0, 9.0, 12.0):
        _lamp_panel(b, x, 0.0, h, size=(1.2, 0.25))
    b.door(left, 3.3, 1.1, 2.1, 'closed', panel=P.DOOR_LIGHT_GREY, frame=P.FRAME_WHITE,
           handle=P.HANDLE)
    b.door(right, 4.8, 0.9, 2.05, 'closed', panel=P.DOOR_LIGHT_GREY, frame=P.FRAME_WHITE,
           handle=P.HANDLE)
    b.door(left, 7.6, 0.75, 2.0, 'closed', panel=P.DOOR_LIGHT_GREY, frame=P.FRAME_WHITE,
           handle=P.HANDLE)
    b.window(right, 8.0, 1.8, 0.5, 2.3, frame=P.WINDOW_FRAME, pane=P.WINDOW_PANE)
    b.on_wall(right, 2.0, 0.9, 0.0, 2.0, depth_m=0.4, material=P.DOOR_LIGHT_GREY, kind='cabinet',
              side=1)
    b.on_wall(left, 1.2, 1.0, 0.0, 1.2, depth_m=0.004, material=P.DOOR_LIGHT_GREY,
              kind='wall_patch', side=-1)
    b.on_wall(left, 10.0, 0.8, 1.2, 1.8, depth_m=0.02, material=P.PICTURE, kind='picture', side=-1)
    walk = Walk(((-0.8, -0.1), (3.0, 0.1), (6.5, -0.1)), speed_mps=1.0,
                start_m=float(rng.uniform(0, 0.3)))
    return b.build(), walk


# ----------------------------------------------------------------------------- clutter

def _clutter_office(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Open office full of things.

    Boxes on the floor, two tables on thin legs (the floor under them is not walkable), chairs, a
    bin, a plant and two people; lamps overhead.
    """
    h = 2.7
    lamps = tuple(_lamp(x, y, h - 0.05, 1.0, colour=(0.85, 0.95, 1.0), falloff_m=2.6)
                  for x, y in ((1.0, -1.5), (1.0, 1.5), (5.0, -1.5), (5.0, 1.5)))
    light = Lighting(ambient_bgr=(0.22, 0.22, 0.22), lights=lamps, exposure=1.15, noise_sigma=2.2)
    b = SceneBuilder('clutter_office', floor=P.GREY_TILES, lighting=light)
    x0, x1, y0, y1 = -1.5, 8.5, -3.5, 3.5
    b.wall((x0, y1), (x1, y1), material=P.WHITE_PAINT, height_m=h)
    b.wall((x0, y0), (x1, y0), material=P.WHITE_PAINT, height_m=h)
    front = b.wall((x1, y0), (x1, y1), material=P.WHITE_PAINT, height_m=h)
    b.wall((x0, y0), (x0, y1), material=P.WHITE_PAINT, height_m=h)
    b.ceiling(x0, y0, x1, y1, z_m=h, material=P.CEILING)
    for x, y in ((1.0, -1.5), (1.0, 1.5), (5.0, -1.5), (5.0, 1.5)):
        _lamp_panel(b, x, y, h)
    b.door(front, 3.0, 0.9, 2.05, 'closed', panel=P.DOOR_OAK, frame=P.FRAME_WHITE, handle=P.HANDLE)
    b.add(add_table((3.2, -1.4), size_xy=(1.6, 0.8), yaw_rad=0.05, height_m=0.74,
                    top=P.TABLE_WHITE,
                    legs=P.STEEL_LEGS))
    b.add(add_table((5.6, 1.6), size_xy=(1.2, 0.8), yaw_rad=-0.3, height_m=0.74, top=P.TABLE_TOP,
                    legs=P.STEEL_LEGS))
    b.add(add_chair((3.0, -0.7), yaw_rad=-math.pi / 2 + 0.3, seat=P.CHAIR_BLACK,
                    legs=P.STEEL_LEGS))
    b.add(add_chair((5.2, 0.9), yaw_rad=math.pi / 2, seat=P.CHAIR_RED, legs=P.STEEL_LEGS))
    b.add(add_chair((1.8, 1.6), yaw_rad=2.5, seat=P.CHAIR_RED, legs=P.STEEL_LEGS))
    b.box((1.8, -0.6), (0.5, 0.4, 0.35), yaw_rad=0.3, material=P.CARDBOARD, kind='box')
    b.box((4.4, 0.2), (0.6, 0.5, 0.5), yaw_rad=-0.2, material=P.CARDBOARD, kind='box')
    b.box((4.4, 0.2), (0.45, 0.4, 0.3), yaw_rad=0.4, material=P.CARDBOARD, kind='box', z0=0.5)
    b.box((7.2, -2.2), (0.8, 0.6, 1.2), material=P.CARDBOARD, kind='box')
    b.add([Cylinder((2.6, 0.9), 0.16, 0.0, 0.55, P.BIN_GREY, 'bin'), _plant((7.6, 2.8))])
    b.add(add_person((6.5, -0.5), height_m=1.78, clothes=P.SHIRT_RED, trousers=P.JEANS,
                     skin=P.SKIN))
    b.add(add_person((3.8, 2.4), height_m=1.62, clothes=P.SHIRT_WHITE, trousers=P.TROUSERS_BLACK,
                     skin=P.SKIN))
    walk = Walk(((-0.8, 0.0), (1.5, 0.1), (3.5, 0.6)), speed_mps=0.8,
                start_m=float(rng.uniform(0, 0.2)))
    return b.build(), walk


# ----------------------------------------------------------------------------- extrinsic
# calibration

_CAL_FLOOR = Material('cal_floor', srgb(96, 104, 118), 'paint', contrast=0.04)
_CAL_WALL_FRONT = Material('cal_wall_front', srgb(226, 218, 200), 'paint', contrast=0.03)
_CAL_WALL_LEFT = Material('cal_wall_left', srgb(196, 112, 78), 'paint', contrast=0.03)
_CAL_WALL_RIGHT = Material('cal_wall_right', srgb(150, 190, 150), 'paint', contrast=0.03)
_CAL_BOXES = (Material('cal_box_blue', srgb(40, 70, 150), 'paint', contrast=0.03),
              Material('cal_box_yellow', srgb(225, 190, 60), 'paint', contrast=0.03),
              Material('cal_box_white', srgb(235, 235, 230), 'paint', contrast=0.02),
              Material('cal_box_red', srgb(170, 45, 40), 'paint', contrast=0.03))


def _calibration_room(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Build a room for calibrating the rig.

    Walls of three colours meeting the floor and each other, painted boxes turned different ways
    (edges in many directions) a step or two ahead; the wearer walks slowly towards a corner, with
    little sway.
    """
    h = 2.6
    light = Lighting(ambient_bgr=(0.38, 0.38, 0.38),
                     lights=(_lamp(1.0, 0.4, h - 0.1, 0.9, colour=(0.95, 0.97, 1.0), falloff_m=3.0,
                                   shadows=False),
                             _sun((0.3, -0.5, -0.8), 0.5, shadows=False)),
                     exposure=1.0, noise_sigma=1.5)
    b = SceneBuilder('calibration_room', floor=_CAL_FLOOR, lighting=light)
    x0, x1, y0, y1 = -1.5, 2.35, -1.0, 1.5
    b.wall((x1, y0), (x1, y1), material=_CAL_WALL_FRONT, height_m=h)
    b.wall((x0, y1), (x1, y1), material=_CAL_WALL_LEFT, height_m=h)
    b.wall((x0, y0), (x1, y0), material=_CAL_WALL_RIGHT, height_m=h)
    b.wall((x0, y0), (x0, y1), material=_CAL_WALL_FRONT, height_m=h)
    b.ceiling(x0, y0, x1, y1, z_m=h, material=P.CEILING)
    blue, yellow, white, red = _CAL_BOXES
    b.box((1.15, -0.25), (0.5, 0.35, 0.45), yaw_rad=math.radians(-40), material=red, kind='box')
    b.box((1.45, 0.5), (0.45, 0.45, 0.55), yaw_rad=math.radians(25), material=blue, kind='box')
    b.box((1.7, -0.6), (0.4, 0.55, 0.7), yaw_rad=math.radians(-15), material=yellow, kind='box')
    b.box((2.0, 0.1), (0.3, 0.3, 1.1), yaw_rad=math.radians(10), material=white, kind='box')
    walk = Walk(((-0.2, 0.1), (0.2, 0.0), (0.5, -0.15)), speed_mps=0.2, sway=0.5,
                start_m=float(rng.uniform(0, 0.05)))
    return b.build(), walk


CASES: dict[str, Case] = {
    c.name: c
    for c in (
        Case(
            'indoor1_natural',
            'indoor floor, natural light (Table IV indoor 1): oak planks, beige walls, window'
            ' light patches and shadows, a rug (walkable, another colour), a low table on legs',
            seed=101, build=_indoor1_natural),
        Case(
            'indoor2_natural_bright',
            'indoor floor, strong natural light (Table IV indoor 2): sun patches '
            'overexpose light tiles, window-bar shadows, white walls, a pillar, benches, a person',
            seed=102, build=_indoor2_natural_bright),
        Case(
            'indoor3_artificial',
            'indoor floor, strong artificial light (Table IV indoor 3): polished '
            'stone with highlights and reflections of walls and lamps, light falloff between'
            ' lamps', seed=103, build=_indoor3_artificial),
        Case(
            'indoor4_dim',
            'indoor floor, dim light (Table IV indoor 4): one weak lamp, grey carpet among '
            'grey walls and dark furniture, high sensor noise, dark surfaces drop depth', seed=104,
            build=_indoor4_dim),
        Case(
            'outdoor1_similar_colours',
            'outdoor floor whose colour is close to the walls (Table IV '
            'outdoor 1): paving and rendered walls, a low stone wall, planters, benches, a post; '
            'sunlight speckles the depth', seed=105, build=_outdoor1_similar_colours),
        Case(
            'outdoor2_irregular',
            'irregular outdoor terrain (Table IV outdoor 2): bumps of 3-5 cm, gravel, '
            'dirt and grass patches, trees, a hedge, boulders; the true plane is the mean ground',
            seed=106, build=_outdoor2_irregular),
        Case(
            'door1_corridor_natural',
            'doors in daylight (Table III case 1): closed doors of two colours, an open door to a'
            ' dark room, a window with a sill, a picture, a door-coloured wall patch', seed=201,
            build=_door1_corridor_natural),
        Case(
            'door2_office_natural',
            'doors in daylight (Table III case 2): an open door to a dark room, a white door in a'
            ' light grey wall, a wardrobe and a cupboard of door-like wood, a window', seed=202,
            build=_door2_office_natural),
        Case(
            'door3_hall_artificial',
            'doors under lamps (Table III case 3): widths 0.7, 0.8, 0.9 (open) and '
            '1.2 m, a door-coloured wall patch, pictures, a cupboard', seed=203,
            build=_door3_hall_artificial),
        Case(
            'door4_dim_artificial',
            'doors in dim artificial light (Table III case 4): dark doors, an open '
            'door to a dark room and one to a lit room, a wardrobe-like cabinet, high noise',
            seed=204, build=_door4_dim_artificial),
        Case(
            'door5_bright_artificial',
            'doors in strong artificial light (Table III case 5): light grey doors in white walls'
            ' (low contrast), a low-sill window, a tall cabinet, a door-coloured patch down to the'
            ' floor but 1.2 m tall', seed=205, build=_door5_bright_artificial),
        Case(
            'clutter_office_unpaired',
            'free space and sectors among obstacles: boxes, two tables on thin legs, chairs, a'
            ' bin, people; depth 30 Hz and fisheye 15 Hz on separate clocks (pairing)', seed=301,
            build=_clutter_office, paired=False),
        Case(
            'calibration_room',
            'extrinsic calibration (guidance-calibrate): walls of three colours and painted boxes'
            " give straight edges in depth and fisheye; rig.yaml's extrinsics are 5 deg and 5 cm"
            ' off those it was rendered with (guidance_sim.rendered_extrinsics in metadata.yaml)',
            seed=401,
            build=_calibration_room,
            extrinsics_offset=ExtrinsicsOffset(
                rotation_deg=(3.0, -3.2, 2.4), translation_m=(0.03, 0.024, -0.032)
            ),
        ),
        Case(
            'drop1_loading_dock',
            'a drop: a loading dock ending 2.1-2.8 m ahead in a 0.8 m drop to a yard of the same '
            'concrete, no railing (issue 16, point 10)', seed=501, build=drop_cases.loading_dock),
        Case(
            'drop2_stairs_down',
            'a drop: stairs going down 2.2-3.0 m ahead in a hall of the same tiles, between '
            "the stairwell's walls", seed=502, build=drop_cases.stairs_down),
        Case(
            'drop3_kerb',
            'a drop: a 0.15 m kerb to a road of the same paving, met 30 deg off its normal',
            seed=503, build=drop_cases.kerb),
    ) + FLOOR_CASES
}

CASES.update({c.name: c for c in door_cases()})   # issue 12's door cases (door_cases.py)


def get_case(name: str) -> Case:
    try:
        return CASES[name]
    except KeyError:
        raise KeyError(f'no case {name!r}; known: {", ".join(CASES)}') from None
