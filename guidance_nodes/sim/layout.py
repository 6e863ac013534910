# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""SceneBuilder: rooms as a floor plan (walls with doors, windows and things on them)."""
from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field

from guidance_nodes.sim import room_parts
from guidance_nodes.sim.room_parts import Opening
from guidance_nodes.sim.scene import Box
from guidance_nodes.sim.scene import Door
from guidance_nodes.sim.scene import FloorDecal
from guidance_nodes.sim.scene import Lighting
from guidance_nodes.sim.scene import Material
from guidance_nodes.sim.scene import Scene
from guidance_nodes.sim.scene import Solid
import numpy as np


def srgb(r: float, g: float, b: float) -> tuple[float, float, float]:
    """Linear BGR albedo of an sRGB colour given as 0-255 red, green, blue."""
    return tuple(float((c / 255.0) ** 2.2) for c in (b, g, r))


@dataclass
class _Wall:
    start: tuple[float, float]
    end: tuple[float, float]
    material: Material
    height_m: float
    thickness_m: float
    openings: list[Opening] = field(default_factory=list)


class SceneBuilder:
    """Collects walls (cut around their openings at build time), solids, doors and decals."""

    def __init__(self, name: str, *, floor: Material, lighting: Lighting, **scene_options) -> None:
        self.name = name
        self.floor = floor
        self.lighting = lighting
        self.options = scene_options
        self.walls: list[_Wall] = []
        self.solids: list[Solid] = []
        self.doors: list[Door] = []
        self.decals: list[FloorDecal] = []

    def wall(self, start, end, *, material: Material, height_m: float = 2.6,
             thickness_m: float = 0.12) -> int:
        self.walls.append(_Wall(tuple(start), tuple(end), material, height_m, thickness_m))
        return len(self.walls) - 1

    def door(self, wall: int, along_m: float, width_m: float, height_m: float, state: str, *,
             panel: Material, frame: Material, handle: Material | None = None,
             room_side: float = 1.0, leaf_open_deg: float = 80.0) -> None:
        w = self.walls[wall]
        opening, boxes, door = room_parts.add_door(w.start, w.end, along_m=along_m,
                                                   width_m=width_m, height_m=height_m,
                                                   state=state, panel=panel, frame=frame,
                                                   wall_thickness_m=w.thickness_m, handle=handle,
                                                   room_side=room_side,
                                                   leaf_open_deg=leaf_open_deg)
        w.openings.append(opening)
        self.solids.extend(boxes)
        self.doors.append(door)

    def window(self, wall: int, along_m: float, width_m: float, sill_m: float, top_m: float, *,
               frame: Material, pane: Material) -> None:
        w = self.walls[wall]
        opening, boxes = room_parts.add_window(w.start, w.end, along_m=along_m, width_m=width_m,
                                               sill_m=sill_m, top_m=top_m, frame=frame,
                                               pane=pane, wall_thickness_m=w.thickness_m)
        w.openings.append(opening)
        self.solids.extend(boxes)

    def passage(self, wall: int, along_m: float, width_m: float, top_m: float) -> None:
        """Add a doorless opening (e.g. the end of a corridor); not a door in the truth."""
        self.walls[wall].openings.append(Opening(along_m, width_m, 0.0, top_m))

    def on_wall(self, wall: int, along_m: float, width_m: float, z0: float, z1: float, *,
                depth_m: float, material: Material, kind: str, side: float = 1.0) -> None:
        w = self.walls[wall]
        self.solids.append(room_parts.on_wall(w.start, w.end, along_m=along_m, width_m=width_m,
                                              z0=z0, z1=z1, depth_m=depth_m, material=material,
                                              kind=kind, side=side,
                                              wall_thickness_m=w.thickness_m))

    def ceiling(self, x0: float, y0: float, x1: float, y1: float, *, z_m: float,
                material: Material) -> None:
        """Add a 10 cm slab whose underside is at z_m."""
        self.solids.append(Box((0.5 * (x0 + x1), 0.5 * (y0 + y1), z_m + 0.05),
                               (0.5 * (x1 - x0), 0.5 * (y1 - y0), 0.05), 0.0, material, 'ceiling'))

    def box(self, centre_xy, size_xyz, *, yaw_rad: float = 0.0, material: Material,
            kind: str = 'box', z0: float = 0.0) -> None:
        self.solids.append(Box((centre_xy[0], centre_xy[1], z0 + 0.5 * size_xyz[2]),
                               tuple(0.5 * np.asarray(size_xyz, float)), yaw_rad, material, kind))

    def add(self, solids) -> None:
        self.solids.extend(solids)

    def decal(self, centre_xy, size_xy, *, material: Material, yaw_rad: float = 0.0) -> None:
        self.decals.append(FloorDecal(tuple(centre_xy), (0.5 * size_xy[0], 0.5 * size_xy[1]),
                                      yaw_rad, material))

    def build(self) -> Scene:
        solids: list[Solid] = []
        for w in self.walls:
            solids.extend(room_parts.wall_with_openings(w.start, w.end, material=w.material,
                                                        height_m=w.height_m,
                                                        thickness_m=w.thickness_m,
                                                        openings=tuple(w.openings)))
        return Scene(name=self.name, floor_material=self.floor, solids=tuple(solids + self.solids),
                     lighting=self.lighting, doors=tuple(self.doors), decals=tuple(self.decals),
                     **self.options)
