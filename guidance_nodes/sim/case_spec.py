# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""What a regression case is (Case, ExtrinsicsOffset) and the lights the case tables share."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import cv2
from guidance_nodes.sim import palette as P
from guidance_nodes.sim.layout import SceneBuilder
from guidance_nodes.sim.motion import Walk
from guidance_nodes.sim.scene import Light
from guidance_nodes.sim.scene import Scene
import numpy as np


@dataclass(frozen=True)
class ExtrinsicsOffset:
    """
    How far a case's rig.yaml is off the extrinsics it was rendered with: a rig to calibrate.

    The written rig has R_file = exp([w]x) R and t_file = t + dt (w the rotation vector, fisheye
    frame).
    """

    rotation_deg: tuple[float, float, float]    # w, degrees
    translation_m: tuple[float, float, float]   # dt, metres

    def apply(self, R: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        w = np.radians(np.asarray(self.rotation_deg, float))
        offset, _jacobian = cv2.Rodrigues(w)
        return offset @ np.asarray(R, float), np.asarray(t, float) + np.asarray(
            self.translation_m, float
        )


@dataclass(frozen=True)
class Case:
    name: str
    purpose: str                  # what the case is meant to test
    seed: int
    build: Callable[[np.random.Generator], tuple[Scene, Walk]]
    frames: int = 10
    rate_hz: float = 3.0          # paired frames; unpaired cases use 30 Hz depth / 15 Hz fisheye
    paired: bool = True
    jpeg_quality: int = 85
    # rig.yaml's extrinsics off the rendered ones
    extrinsics_offset: ExtrinsicsOffset | None = None


def lamp(x: float, y: float, z: float, intensity: float, colour=(0.85, 0.95, 1.0),
         falloff_m: float = 2.2, shadows: bool = True) -> Light:
    """Make a point light (a ceiling or floor lamp) at (x, y, z)."""
    return Light(
        'point', colour, intensity, position=(x, y, z), falloff_m=falloff_m, shadows=shadows
    )


def sun(direction, intensity: float, colour=(0.95, 0.98, 1.0), shadows: bool = True) -> Light:
    """Parallel light travelling along direction (normalised here)."""
    d = np.asarray(direction, float)
    return Light(
        'directional', colour, intensity, direction=tuple(d / np.linalg.norm(d)), shadows=shadows
    )


def lamp_panel(b: SceneBuilder, x: float, y: float, z_ceiling: float, *, size=(0.6, 0.6)) -> None:
    """
    Make a lamp's visible panel just under the ceiling.

    It is self-lit; the light itself is a point.
    """
    b.box(
        (x, y), (size[0], size[1], 0.02), material=P.LAMP_PANEL, kind='lamp', z0=z_ceiling - 0.02
    )


__all__ = ['Case', 'ExtrinsicsOffset', 'lamp', 'lamp_panel', 'sun']
