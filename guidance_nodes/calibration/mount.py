# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
How the rig is worn (the rig file's mount section) from the floor planes of a walk.

Each capture's floor (floor_plane.find_floor, searched afresh: no tracking) gives the depth
camera's height above it and the pitch and roll of its optical frame, in the convention of
floor_plane.MountPrior (pitch: optical axis below the horizontal; roll: about the optical axis).
The mount is the median over the captures; the spread is 1.4826 x the median absolute deviation.
"""
from __future__ import annotations

from dataclasses import dataclass
import math

from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from guidance_nodes.floor_plane import find_floor
from guidance_nodes.floor_plane import MountPrior
from guidance_nodes.floor_plane import PlaneOptions
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.rig import Mount
import numpy as np

# Without a stated mount the floor is looked for at any wear from a wheelchair to a tall adult.
_OPEN_PRIOR = MountPrior(pitch_deg=45.0, roll_deg=0.0, tolerance_deg=40.0, min_height_m=0.4,
                         max_height_m=2.2)


@dataclass(frozen=True)
class MountEstimate:
    """Median wear over the captures and its spread."""

    mount: Mount
    height_spread_m: float
    pitch_spread_deg: float
    roll_spread_deg: float
    captures: int          # captures with a floor

    def describe(self) -> str:
        m = self.mount
        return (
            f'height {m.height_m:.3f} m (spread {self.height_spread_m * 1e3:.0f} mm), pitch'
            f' {m.pitch_deg:.1f} deg (spread {self.pitch_spread_deg:.1f}), roll {m.roll_deg:.1f}'
            f' deg (spread {self.roll_spread_deg:.1f}) over {self.captures} captures')


def plane_mount(plane: FloorPlane) -> tuple[float, float, float]:
    """
    Return (height m, pitch deg, roll deg) of the depth camera above one floor plane.

    The inverse of MountPrior.up_vector.
    """
    n = plane.normal
    pitch = math.degrees(math.asin(float(np.clip(-n[2], -1.0, 1.0))))
    roll = math.degrees(math.atan2(float(n[0]), float(-n[1])))
    return plane.offset, pitch, roll


def floor_prior(mount: Mount | None) -> MountPrior:
    """
    Tell where to look for the floor.

    Near a stated mount, else anywhere a wearer may carry the rig.
    """
    if mount is None:
        return _OPEN_PRIOR
    return MountPrior(pitch_deg=mount.pitch_deg, roll_deg=mount.roll_deg, tolerance_deg=25.0,
                      min_height_m=max(0.3, mount.height_m - 0.5), max_height_m=mount.height_m
                      + 0.5)


def capture_floor(depth_m: np.ndarray, model, prior: MountPrior, *,
                  seed: int = 0) -> FloorPlane | None:
    """Find the floor of one depth frame (None when there is none)."""
    plane, _why = find_floor(depth_m, model, prior=prior, options=PlaneOptions(),
                             rng=np.random.default_rng(seed))
    return plane


def _spread(values: np.ndarray) -> float:
    return float(1.4826 * np.median(np.abs(values - np.median(values))))


def estimate_mount(planes: list[FloorPlane]) -> MountEstimate | Failure:
    """Return the median mount of the floor planes seen (a Failure without any)."""
    if not planes:
        return Failure(Reason.NO_FLOOR_PLANE,
                       'no floor plane in any capture: the mount cannot be measured')
    values = np.array([plane_mount(p) for p in planes])
    height, pitch, roll = np.median(values, axis=0)
    return MountEstimate(Mount(height_m=round(float(height), 4), pitch_deg=round(float(pitch), 2),
                               roll_deg=round(float(roll), 2)),
                         height_spread_m=_spread(values[:, 0]),
                         pitch_spread_deg=_spread(values[:, 1]),
                         roll_spread_deg=_spread(values[:, 2]), captures=len(planes))
