# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Hand-made wall textures for the verification tests (not a test module itself).

CIE Lab arrays painted block by block, rows z (metres above the floor), columns s (metres along the
wall).

A plain wall of WALL with a DOOR-coloured door from the floor to TOP_M at s = 0 .. WIDTH_M, the
floor FLOOR in front of it, everything seen; `Wall(s_range=...)` widens the texture for the
One-line tests (the jamb at s = 0, the door growing into +s).
"""
from __future__ import annotations

from guidance_nodes.doors.options import VerifyOptions
from guidance_nodes.doors.texture import WallTexture
import numpy as np

OPTS = VerifyOptions()
WALL = (80.0, 0.0, 5.0)
DOOR = (45.0, 10.0, 30.0)
FLOOR = (50.0, -5.0, -12.0)
DARK = (18.0, 0.0, 0.0)
WIDTH_M = 0.9
TOP_M = 2.05


class Wall:
    """A wall texture to paint on."""

    def __init__(self, *, door=DOOR, wall=WALL, floor=FLOOR, top_m: float = TOP_M,
                 width_m: float = WIDTH_M,
                 s_range: tuple[float, float] | None = None) -> None:
        s0, s1 = s_range if s_range is not None else (-OPTS.margin_m, WIDTH_M + OPTS.margin_m)
        self.s = np.arange(s0, s1 + 1e-9, OPTS.texture_step_m)
        self.z = np.arange(OPTS.texture_top_m, -1e-9, -OPTS.texture_step_m)
        self.lab = np.empty((len(self.z), len(self.s), 3), np.float32)
        self.lab[:] = wall
        self.seen = np.ones(self.lab.shape[:2], bool)
        self.floor = np.empty((6, len(self.s), 3), np.float32)
        self.floor[:] = floor
        self.paint(door, 0.0, top_m, 0.0, width_m)

    def _block(self, z0: float, z1: float, s0: float, s1: float):
        return np.ix_((self.z >= z0 - 1e-6) & (self.z <= z1 + 1e-6), (self.s >= s0 - 1e-6)
                      & (self.s <= s1 + 1e-6))

    def paint(self, colour, z0: float, z1: float, s0: float, s1: float) -> 'Wall':
        self.lab[self._block(z0, z1, s0, s1)] = colour
        return self

    def hide(self, z0: float, z1: float, s0: float, s1: float) -> 'Wall':
        """Those pixels are outside the fisheye."""
        self.seen[self._block(z0, z1, s0, s1)] = False
        return self

    def texture(self) -> WallTexture:
        return WallTexture(lab=self.lab.copy(), seen=self.seen.copy(), z_m=self.z, s_m=self.s,
                           floor_lab=self.floor.copy())
