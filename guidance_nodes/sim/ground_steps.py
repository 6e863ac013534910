# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Ground that steps down (simulator): a loading dock, a kerb, a platform edge, stairs going down.

The ground is the plane z = 0 on the near side of the first edge line and lower beyond each edge:
a profile along one direction (the way down), the same all across it. Each edge is a vertical
riser from the level before it down to the level after it. The wearer walks on the level z = 0;
everything from the first edge on is not walkable from there (truth.walkable_xy), although it is
floor of the same material that the cameras see.
"""
from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

_EPS_M = 1e-4


@dataclass(frozen=True)
class GroundSteps:
    """
    Edges across the direction down_yaw_rad.

    levels_m[k] is the ground's height after edges_m[k].
    """

    # a point on the first edge line (edges_m are measured from it)
    origin_xy: tuple[float, float]
    down_yaw_rad: float                 # the direction the ground steps down, across the edges
    edges_m: tuple[float, ...]          # edge offsets along that direction, ascending
    levels_m: tuple[float, ...]         # heights after each edge, descending, all below 0

    def __post_init__(self) -> None:
        edges, levels = np.asarray(self.edges_m, float), np.asarray(self.levels_m, float)
        if len(edges) == 0 or len(edges) != len(levels):
            raise ValueError('GroundSteps needs one level per edge, one edge at least')
        if np.any(np.diff(edges) <= 0) or np.any(np.diff(levels) >= 0) or levels[0] >= 0:
            raise ValueError('GroundSteps edges must ascend and levels descend below 0')

    @classmethod
    def stairs(cls, origin_xy: tuple[float, float], down_yaw_rad: float, *, steps: int,
               rise_m: float,
               tread_m: float) -> GroundSteps:
        """
        Make a flight of stairs going down.

        `steps` risers of rise_m, tread_m apart (the last level goes on).
        """
        return cls(origin_xy, down_yaw_rad, tuple(k * tread_m for k in range(steps)),
                   tuple(-(k + 1) * rise_m for k in range(steps)))

    @property
    def direction(self) -> np.ndarray:
        return np.array([math.cos(self.down_yaw_rad), math.sin(self.down_yaw_rad)])

    def along(self, xy: np.ndarray) -> np.ndarray:
        """
        Return the signed distance (N,) of points (N, 2) past the first edge line's origin.

        It is measured the way down.
        """
        xy = np.asarray(xy, np.float64).reshape(-1, 2)
        return (xy - np.asarray(self.origin_xy, float)) @ self.direction

    def height(self, xy: np.ndarray) -> np.ndarray:
        """Return the ground height at points (N, 2), shape (N,)."""
        k = np.searchsorted(np.asarray(self.edges_m, float), self.along(xy), side='right')
        return np.concatenate([[0.0], np.asarray(self.levels_m, float)])[k]

    def beyond(self, xy: np.ndarray) -> np.ndarray:
        """(N,) True at points from the first edge on: lower ground, not walkable from z = 0."""
        return self.along(xy) >= self.edges_m[0]

    def hit(self, origin: list, direction: list) -> tuple[np.ndarray, np.ndarray]:
        """
        Distance (N,) along unit rays to the stepped ground (inf: missed) and its normal (N, 3).

        origin and direction: x, y, z components, each a scalar (shared) or an (N,) array.
        """
        u = self.direction.astype(np.float32)
        o = [np.asarray(c, np.float32) for c in origin]
        d = [np.asarray(c, np.float32) for c in direction]
        n = np.broadcast(*o, *d).shape
        s0 = (o[0]
              - np.float32(self.origin_xy[0])) * u[0] + (o[1]
                                                         - np.float32(self.origin_xy[1])) * u[1]
        ds = d[0] * u[0] + d[1] * u[1]
        edges = np.asarray(self.edges_m, np.float32)
        tops = np.concatenate([[0.0], np.asarray(self.levels_m, np.float32)]).astype(np.float32)
        t_best = np.full(n, np.inf, np.float32)
        riser = np.zeros(n, bool)
        with np.errstate(divide='ignore', invalid='ignore'):
            for k, z in enumerate(tops):   # treads: level k spans [edges[k-1], edges[k])
                t = (z - o[2]) / d[2]
                s = s0 + t * ds
                ok = (t > _EPS_M) & (s >= (edges[k - 1] if k
                                           else -np.inf)) & (s < (edges[k] if k < len(edges)
                                                                  else np.inf))
                better = ok & (t < t_best)
                t_best = np.where(better, t, t_best)
                riser &= ~better
            # risers: from the level before edge k down to the one after
            for k, e in enumerate(edges):
                t = (e - s0) / ds
                z = o[2] + t * d[2]
                ok = (t > _EPS_M) & (z <= tops[k]) & (z >= tops[k + 1])
                better = ok & (t < t_best)
                t_best = np.where(better, t, t_best)
                riser |= better
        normal = np.zeros(n + (3,), np.float32)
        normal[..., 2] = np.where(riser, 0.0, 1.0)
        # a riser faces the ray's origin
        facing = -np.sign(np.broadcast_to(ds, n)).astype(np.float32)
        normal[..., 0] = np.where(riser, facing * u[0], 0.0)
        normal[..., 1] = np.where(riser, facing * u[1], 0.0)
        return t_best, normal


__all__ = ['GroundSteps']
