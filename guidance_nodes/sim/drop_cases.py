# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Cases where the floor drops away ahead (issue 16, point 10), registered in sim.cases.CASES.

Each floor ends 2.1-3.3 m ahead of the wearer in an edge to lower ground of the same colour, with
no railing: a loading dock (0.8 m down to a yard of the same concrete), stairs going down (0.17 m
risers between the walls of a stairwell), a kerb (0.15 m down to a road of the same paving, met at
an angle). The ground is Scene.ground_steps; the truth takes everything from the first edge on as
not walkable. Depth returns are kept to DEPTH_REACH_M, past the rig's 4 m max_range, as an Xtion
gives them: the lower ground beyond a 0.8 m drop is further than 4 m from the depth camera.
"""
from __future__ import annotations

import math

from guidance_nodes.sim import palette as P
from guidance_nodes.sim.ground_steps import GroundSteps
from guidance_nodes.sim.layout import SceneBuilder
from guidance_nodes.sim.layout import srgb
from guidance_nodes.sim.motion import Walk
from guidance_nodes.sim.scene import Cylinder
from guidance_nodes.sim.scene import Light
from guidance_nodes.sim.scene import Lighting
from guidance_nodes.sim.scene import Material
from guidance_nodes.sim.scene import Scene
import numpy as np

DEPTH_REACH_M = 8.0
# A warehouse wall, a truck's box, a yard fence: things far beyond the drop, for the fisheye.
WAREHOUSE = Material('warehouse', srgb(150, 156, 160), 'paint', contrast=0.06)
TRUCK_BOX = Material('truck_box', srgb(210, 212, 214), 'paint', contrast=0.03, specular=0.2)
PALLET = Material('pallet', srgb(160, 125, 85), 'planks', scale_m=0.1, contrast=0.2,
                  second_bgr=srgb(90, 70, 45))
STAIR_WALL = Material('stair_wall', srgb(214, 206, 190), 'paint', contrast=0.05)


def _sun(direction, intensity: float) -> Light:
    d = np.asarray(direction, float)
    return Light('directional', (0.95, 0.98, 1.0), intensity,
                 direction=tuple(d / np.linalg.norm(d)))


def _lamp(x: float, y: float, z: float, intensity: float) -> Light:
    return Light('point', (0.85, 0.95, 1.0), intensity, position=(x, y, z), falloff_m=2.4)


def walk_to_edge(edge_ahead_m: tuple[float, float], *, heading_rad: float = 0.0,
                 lateral_m: float = 0.0) -> Walk:
    """
    Make a slow straight walk towards an edge at x = 0 (world).

    It goes from edge_ahead_m[0] to [1] ahead of the feet.

    heading_rad turns the walk off the edge's normal; the distances are along it.
    """
    far, near = edge_ahead_m
    d = np.array([math.cos(heading_rad), math.sin(heading_rad)])
    start = -far * d + np.array([0.0, lateral_m])
    end = -near * d + np.array([0.0, lateral_m])
    # 10 captures at 3 Hz take 3 s: the walk covers far - near at that speed.
    return Walk((tuple(start), tuple(end)), speed_mps=(far - near) / 3.0, start_m=0.0)


def loading_dock(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Build a loading dock on an overcast day.

    Flat concrete ending in a 0.8 m drop to a yard of the same concrete, no railing; the warehouse
    wall behind, pallets on the dock, a truck and a fence in the yard.
    """
    light = Lighting(ambient_bgr=(0.6, 0.6, 0.58), lights=(_sun((0.3, -0.4, -0.85), 0.45),),
                     exposure=1.0, noise_sigma=1.8, sky_bgr=(0.95, 0.88, 0.82))
    steps = GroundSteps((0.0, 0.0), 0.0, (0.0,), (-0.8,))
    b = SceneBuilder('drop1_loading_dock', floor=P.CONCRETE_PAVING, lighting=light, outdoor=True,
                     ground_steps=steps, depth_reach_m=DEPTH_REACH_M, depth_speckle=0.01)
    b.wall((-6.0, -12.0), (-6.0, 12.0), material=WAREHOUSE, height_m=6.0, thickness_m=0.3)
    b.box((-2.2, -2.6), (1.2, 1.0, 0.15), material=PALLET, kind='pallet')
    b.box((-2.2, -2.6), (1.1, 0.9, 0.9), material=P.CARDBOARD, kind='box', z0=0.15)
    b.box((-1.0, 3.4), (1.2, 1.0, 0.15), material=PALLET, kind='pallet')
    # In the yard (z = -0.8): a truck's box and a fence, far beyond the depth camera's range.
    b.box((11.0, -4.5), (7.0, 2.5, 2.6), material=TRUCK_BOX, kind='truck', z0=-0.8 + 1.1)
    b.add([Cylinder((11.0 + dx, -4.5 + dy), 0.5, -0.8, 0.3, P.CHAIR_BLACK, 'wheel')
           for dx in (-2.5, 2.5) for dy in (-1.0, 1.0)])
    b.wall((22.0, -15.0), (22.0, 15.0), material=P.STONE_WALL, height_m=2.0, thickness_m=0.3)
    return b.build(), walk_to_edge((2.8, 2.1), lateral_m=float(rng.uniform(-0.2, 0.2)))


def stairs_down(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Build a hall of grey tiles ending in a flight of stairs going down.

    The stairs (8 risers of 0.17 m, treads of 0.29 m, the same tiles) lie between the stairwell's
    walls; ceiling lamps light the hall.
    """
    h = 2.8
    lamps = (_lamp(-1.5, 0.0, h - 0.05, 1.2), _lamp(2.0, 0.0, h - 0.05, 1.0),
             _lamp(5.0, 0.0, h - 1.4, 0.8))
    light = Lighting(ambient_bgr=(0.2, 0.2, 0.2), lights=lamps, exposure=1.1, noise_sigma=2.0)
    steps = GroundSteps.stairs((0.0, 0.0), 0.0, steps=8, rise_m=0.17, tread_m=0.29)
    b = SceneBuilder('drop2_stairs_down', floor=P.GREY_TILES, lighting=light, ground_steps=steps,
                     depth_reach_m=DEPTH_REACH_M)
    bottom = -8 * 0.17
    for y in (-1.3, 1.3):   # the stairwell's walls go down to the lower floor
        b.box((1.5, y), (15.0, 0.12, h - bottom), material=STAIR_WALL, kind='wall', z0=bottom)
    b.box((8.5, 0.0), (0.12, 2.6, h - bottom), material=STAIR_WALL, kind='wall', z0=bottom)
    b.box((-6.0, 0.0), (0.12, 2.6, h), material=STAIR_WALL, kind='wall')
    b.ceiling(-6.0, -1.3, 0.0, 1.3, z_m=h, material=P.CEILING)
    b.ceiling(0.0, -1.3, 8.5, 1.3, z_m=h + 0.4, material=P.CEILING)
    b.box((-3.0, 1.0), (0.5, 0.4, 0.45), material=P.BENCH_WOOD, kind='bench')
    return b.build(), walk_to_edge((3.0, 2.2), lateral_m=float(rng.uniform(-0.15, 0.15)))


def kerb(rng: np.random.Generator) -> tuple[Scene, Walk]:
    """
    Build a pavement ending in a 0.15 m kerb to a road of the same paving.

    The kerb is approached 30 deg off its normal; shop fronts behind, a lamp post and a bin on the
    pavement, buildings across the road.
    """
    light = Lighting(ambient_bgr=(0.6, 0.6, 0.58), lights=(_sun((-0.3, 0.5, -0.8), 0.4),),
                     exposure=1.0, noise_sigma=1.8, sky_bgr=(0.95, 0.88, 0.82))
    steps = GroundSteps((0.0, 0.0), 0.0, (0.0,), (-0.15,))
    b = SceneBuilder('drop3_kerb', floor=P.CONCRETE_PAVING, lighting=light, outdoor=True,
                     ground_steps=steps, depth_reach_m=DEPTH_REACH_M, depth_speckle=0.01)
    b.wall((-5.0, -15.0), (-5.0, 15.0), material=P.SAND_RENDER, height_m=5.0, thickness_m=0.3)
    b.box((9.0, 0.0), (0.4, 30.0, 6.0), material=P.BRICK_RED, kind='wall', z0=-0.15)
    b.add([Cylinder((-0.5, 3.2), 0.07, 0.0, 4.0, P.POST_GREY, 'lamp_post'),
           Cylinder((-1.2, -3.4), 0.25, 0.0, 0.9, P.BIN_GREY, 'bin')])
    walk = walk_to_edge((3.3, 2.6), heading_rad=math.radians(-30.0)
                        + float(rng.uniform(-0.03, 0.03)))
    return b.build(), walk


__all__ = ['DEPTH_REACH_M', 'kerb', 'loading_dock', 'stairs_down', 'walk_to_edge']
