# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Vectorised ray casting against a Scene: the floor (plane or height field), boxes, cylinders.

All rays of an image are cast at once; the only Python loop is over the scene's solids, each
tested on the rays its bounding sphere can reach. Arrays are float32 and stored per component
(x, y, z of all rays contiguous), which is what makes the per-solid tests cheap.
"""
from __future__ import annotations

from dataclasses import dataclass

from guidance_nodes.sim.scene import Box
from guidance_nodes.sim.scene import Scene
from guidance_nodes.sim.solid_hits import box_hit
from guidance_nodes.sim.solid_hits import box_surface
from guidance_nodes.sim.solid_hits import cylinder_hit
from guidance_nodes.sim.solid_hits import cylinder_surface
from guidance_nodes.sim.solid_hits import Rays
import numpy as np

FLOOR = 0            # Hits.index of the floor; solid i has index i + 1; -1 = nothing (sky)
NOTHING = -1
_EPS_M = 1e-4
_NEWTON_STEPS = 24       # height field: at most this many safeguarded Newton steps
_HEIGHT_TOLERANCE_M = 2e-4


@dataclass
class Hits:
    """What each ray hit first. Arrays have one entry per ray; t is inf where nothing was hit."""

    t: np.ndarray          # (N,) float32 distance along the unit ray, metres
    index: np.ndarray      # (N,) int32: FLOOR, solid index + 1, or NOTHING
    normal: np.ndarray     # (N, 3) float32 unit, facing the ray's origin side
    uv: np.ndarray         # (N, 2) float32 texture coordinates in metres on the surface
    points: np.ndarray     # (N, 3) float32 hit points (NaN where nothing was hit)


def _height_field_hits(hf, origins, dirs, t_plane: np.ndarray) -> np.ndarray:
    """
    Where each downward ray meets z = h(x, y): safeguarded Newton (bisection fallback).

    The root is bracketed by where the ray crosses z = +bound and z = -bound (|h| <= bound);
    each step keeps the bracket and only unconverged rays are iterated again.
    """
    ox, oy, oz = (np.broadcast_to(np.asarray(o, np.float32), t_plane.shape) for o in origins)
    dx, dy, dz = dirs
    bound = np.float32(hf.bound_m)
    lo = np.maximum((oz - bound) / -dz, 0).astype(np.float32)    # above the terrain here
    hi = ((oz + bound) / -dz).astype(np.float32)                  # below it here
    t = t_plane.astype(np.float32).copy()
    active = np.arange(len(t))
    for _ in range(_NEWTON_STEPS):
        ta = t[active]
        xy = np.stack([ox[active] + ta * dx[active], oy[active] + ta * dy[active]], axis=1)
        h, g = hf.height_and_gradient(xy)
        f = oz[active] + ta * dz[active] - h
        done = np.abs(f) < _HEIGHT_TOLERANCE_M
        above = f > 0
        lo[active] = np.where(above, ta, lo[active])
        hi[active] = np.where(above, hi[active], ta)
        df = dz[active] - (g[:, 0] * dx[active] + g[:, 1] * dy[active])
        with np.errstate(divide='ignore', invalid='ignore'):
            step = ta - f / np.minimum(df, np.float32(-1e-6))
        a, b = lo[active], hi[active]
        inside = (step > a) & (step < b)
        t[active] = np.where(done, ta, np.where(inside, step, 0.5 * (a + b)))
        active = active[~done]
        if not len(active):
            break
    return t


def _floor_hit(scene: Scene, rays: Rays, t_limit: np.ndarray):
    """Distances to the floor (inf where missed), and the floor's normal at the hits."""
    oz = rays.o[2]
    dz = rays.d[2]
    n = rays.n
    if scene.ground_steps is not None:   # treads and risers instead of the plane
        t, normal = scene.ground_steps.hit(rays.o, rays.d)
        t = np.broadcast_to(t, (n,)).copy()
        normal = np.broadcast_to(normal, (n, 3)).copy()
        t[t > np.float32(scene.max_distance_m)] = np.inf
        return t, normal
    down = dz < -1e-6
    with np.errstate(divide='ignore', invalid='ignore'):
        t = np.where(down, -oz / np.where(down, dz, np.float32(-1)),
                     np.float32(np.inf)).astype(np.float32)
    t[t <= _EPS_M] = np.inf
    t[t > np.float32(scene.max_distance_m)] = np.inf
    normal = np.zeros((n, 3), np.float32)
    normal[:, 2] = 1
    hf = scene.height_field
    sel = np.flatnonzero(np.isfinite(t) & (t < t_limit * 1.5))
    if hf is not None and len(sel):
        ts = _height_field_hits(hf, [rays.origin(k, sel) for k in range(3)],
                                [rays.d[k][sel] for k in range(3)], t[sel])
        xy = np.stack([rays.origin(0, sel) + ts * rays.d[0][sel], rays.origin(1, sel) + ts
                       * rays.d[1][sel]], axis=1)
        _h, g = hf.height_and_gradient(xy)
        nrm = np.stack([-g[:, 0], -g[:, 1], np.ones(len(sel), np.float32)], axis=1)
        normal[sel] = nrm / np.linalg.norm(nrm, axis=1, keepdims=True)
        t[sel] = ts
    return t, normal


def cast(scene: Scene, origins: np.ndarray, directions: np.ndarray, *,
         t_max: float | np.ndarray = np.inf, skip_kinds: tuple[str, ...] = (),
         group_sizes: np.ndarray | None = None) -> Hits:
    """
    First hit of every ray: origins (3,) shared or (N, 3), unit directions (N, 3).

    group_sizes (shared origin only): the rays come in consecutive groups of neighbouring
    directions of these sizes (e.g. image tiles), which speeds up the tests.
    """
    rays = Rays(origins, directions, group_sizes)
    n = rays.n
    t_best = np.broadcast_to(np.asarray(t_max, np.float32), (n,)).copy()
    index = np.full(n, NOTHING, np.int32)
    t_floor, normal = _floor_hit(scene, rays, t_best)
    on_floor = t_floor < t_best
    t_best[on_floor] = t_floor[on_floor]
    index[on_floor] = FLOOR
    records = _nearest_solids(scene, rays, t_best, index, skip_kinds)
    # Surface attributes only for the rays each solid finally won.
    with np.errstate(invalid='ignore'):   # inf * 0 for rays that hit nothing
        points = [rays.origin(k, None) + t_best * rays.d[k] for k in range(3)]
    uv = np.zeros((n, 2), np.float32)
    _solid_surfaces(scene, records, index, points, normal, uv)
    floor_rows = index == FLOOR
    pts = np.stack([np.broadcast_to(points[k], (n,)) for k in range(3)], axis=1).astype(np.float32)
    uv[floor_rows] = pts[floor_rows, :2]
    missed = index == NOTHING
    t_best[missed] = np.inf
    pts[missed] = np.nan
    return Hits(t=t_best, index=index, normal=normal, uv=uv, points=pts)


def _nearest_solids(scene: Scene, rays: 'Rays', t_best: np.ndarray, index: np.ndarray,
                    skip_kinds: tuple[str, ...]) -> list:
    """
    Test every solid against the rays that may still reach it.

    t_best and index take the nearer hits.

    Returns (solid number, rays, hit flags, what the surface needs) per solid that was hit.
    """
    records = []
    for i, solid in enumerate(scene.solids):
        if solid.kind in skip_kinds:
            continue
        centre, radius = solid.bounding_sphere()
        sel = rays.candidates(centre, radius, t_best)
        if not len(sel):
            continue
        if isinstance(solid, Box):
            t, hit, axis, ldirs = box_hit(solid, rays, sel, t_best[sel])
            extra = (axis, ldirs)
        else:
            t, hit, cap = cylinder_hit(solid, rays, sel, t_best[sel])
            extra = (cap, rays.d[2][sel])
        if not hit.any():
            continue
        idx = sel[hit]
        t_best[idx] = t[hit]
        index[idx] = i + 1
        records.append((i, idx, hit, extra))
    return records


def _solid_surfaces(scene: Scene, records: list, index: np.ndarray, points: list,
                    normal: np.ndarray,
                    uv: np.ndarray) -> None:
    """Write normals and texture coordinates (into normal and uv) of the rays each solid won."""
    n = len(index)
    for i, idx, hit, extra in records:
        won = index[idx] == i + 1
        if not won.any():
            continue
        rows = idx[won]
        p = [np.broadcast_to(points[k], (n,))[rows] for k in range(3)]
        solid = scene.solids[i]
        pick = np.flatnonzero(hit)[won]
        if isinstance(solid, Box):
            axis, ldirs = extra
            nrm, tex = box_surface(solid, axis[pick], tuple(a[pick] for a in ldirs), p)
        else:
            cap, dz = extra
            nrm, tex = cylinder_surface(solid, cap[pick], dz[pick], p)
        normal[rows] = nrm
        uv[rows] = tex


def occluded(scene: Scene, origins: np.ndarray, directions: np.ndarray, t_max: np.ndarray, *,
             skip_kinds: tuple[str, ...] = (), group_sizes: np.ndarray
             | None = None) -> np.ndarray:
    """
    Whether anything (floor or solid) lies on each ray before t_max: shadow rays.

    origins (3,) shared or (N, 3); directions (N, 3), or (3,) shared by all rays (parallel).
    """
    rays = Rays(origins, directions, group_sizes)
    limit = np.asarray(t_max, np.float32).copy()
    blocked = np.zeros(rays.n, bool)
    if scene.height_field is None:
        # (Over irregular terrain the ground's own bumps are not taken as occluders: a plane
        # test would wrongly block every point lying in a dip below z = 0.)
        t_floor, _n = _floor_hit(scene, rays, limit)
        blocked |= t_floor < limit
    for solid in scene.solids:
        if solid.kind in skip_kinds:
            continue
        centre, radius = solid.bounding_sphere()
        sel = rays.candidates(centre, radius, np.where(blocked, 0, limit))
        if not len(sel):
            continue
        if isinstance(solid, Box):
            _t, hit, _a, _l = box_hit(solid, rays, sel, limit[sel])
        else:
            _t, hit, _c = cylinder_hit(solid, rays, sel, limit[sel])
        blocked[sel[hit]] = True
    return blocked
