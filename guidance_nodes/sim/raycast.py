"""Vectorised ray casting against a Scene: the floor (plane or height field), boxes, cylinders.

All rays of an image are cast at once; the only Python loop is over the scene's solids, each
tested on the rays its bounding sphere can reach. Arrays are float32 and stored per component
(x, y, z of all rays contiguous), which is what makes the per-solid tests cheap.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from guidance_nodes.sim.scene import Box, Cylinder, Scene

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


class _Rays:
    """Origins and unit directions as component arrays.

    Either the origin is shared by all rays (a camera, a point light), or the direction is
    (parallel rays: a directional light), or neither. Rays may come in groups of neighbours
    (image tiles, group_sizes): with a shared origin or direction a solid is first tested
    against each group's cone or disc, and only the rays of the groups that can reach it are
    tested one by one.
    """

    def __init__(self, origins: np.ndarray, directions: np.ndarray,
                 group_sizes: np.ndarray | None = None) -> None:
        d = np.asarray(directions, dtype=np.float32)
        o = np.asarray(origins, dtype=np.float32)
        self.shared = o.ndim == 1
        self.parallel = d.ndim == 1 and not self.shared
        self.n = o.shape[0] if self.parallel else d.shape[0]
        if self.parallel:
            d = d / np.linalg.norm(d)
            self.d = [np.broadcast_to(d[i], (self.n,)) for i in range(3)]
        else:
            self.d = [np.ascontiguousarray(d[:, i]) for i in range(3)]
        self.o = [o[i] for i in range(3)] if self.shared else [np.ascontiguousarray(o[:, i]) for i in range(3)]
        self.groups = None
        sizes = None if group_sizes is None or len(group_sizes) < 2 else np.asarray(group_sizes, np.int64)
        if self.parallel:
            self._init_parallel(d, sizes)
        elif self.shared and sizes is not None:
            starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
            axis = np.stack([np.add.reduceat(c, starts) for c in self.d], axis=1).astype(np.float64)
            axis /= np.maximum(np.linalg.norm(axis, axis=1, keepdims=True), 1e-12)
            cos = sum(self.d[i] * np.repeat(axis[:, i], sizes).astype(np.float32) for i in range(3))
            spread = np.arccos(np.clip(np.minimum.reduceat(cos, starts), -1, 1)) + 1e-4
            self.groups = (sizes, axis, spread)

    def _init_parallel(self, d: np.ndarray, sizes: np.ndarray | None) -> None:
        """Origins in a frame (e1, e2, d): a ray meets a sphere when its (e1, e2) offset is < r."""
        e1 = np.cross(d, [0.0, 0.0, 1.0] if abs(d[2]) < 0.9 else [1.0, 0.0, 0.0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(d, e1)
        self.frame = np.stack([e1, e2, d]).astype(np.float32)
        self.proj = [sum(self.o[i] * self.frame[k, i] for i in range(3)) for k in range(3)]
        if sizes is not None:
            starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
            cu = np.add.reduceat(self.proj[0], starts) / sizes
            cv = np.add.reduceat(self.proj[1], starts) / sizes
            du = self.proj[0] - np.repeat(cu, sizes)
            dv = self.proj[1] - np.repeat(cv, sizes)
            radius = np.sqrt(np.maximum.reduceat(du * du + dv * dv, starts)) + 1e-4
            self.groups = (sizes, np.stack([cu, cv], axis=1), radius)

    def _group_rays(self, w: np.ndarray, w_norm: float, radius: float) -> np.ndarray | None:
        """Rays of the groups whose cone meets the cone toward a sphere, or None (no groups)."""
        if self.groups is None:
            return None
        sizes, axis, spread = self.groups
        half = np.arcsin(min(1.0, radius / w_norm))
        ang = np.arccos(np.clip(axis @ (w / w_norm), -1, 1))
        return np.flatnonzero(np.repeat(ang <= half + spread, sizes))

    def origin(self, i: int, sel: np.ndarray | None) -> np.ndarray | np.float32:
        if self.shared or sel is None:
            return self.o[i]
        return self.o[i][sel]

    def candidates(self, centre: np.ndarray, radius: float, t_limit: np.ndarray) -> np.ndarray:
        """Indices of the rays that can reach the bounding sphere before their t_limit."""
        c = centre.astype(np.float32)
        r = np.float32(radius)
        if self.parallel:
            cu, cv, cw = (float(self.frame[k] @ c) for k in range(3))
            pre = np.arange(self.n)
            if self.groups is not None:
                sizes, centres, spread = self.groups
                near = np.hypot(centres[:, 0] - cu, centres[:, 1] - cv) <= radius + spread
                pre = np.flatnonzero(np.repeat(near, sizes))
            du = self.proj[0][pre] - np.float32(cu)
            dv = self.proj[1][pre] - np.float32(cv)
            along = np.float32(cw) - self.proj[2][pre]
            ok = (du * du + dv * dv <= r * r) & (along + r > 0) & (along - r < t_limit[pre])
            return pre[ok]
        if self.shared:
            w = [c[i] - self.o[i] for i in range(3)]
            w2 = float(w[0] ** 2 + w[1] ** 2 + w[2] ** 2)
            if w2 <= radius * radius:   # origin inside the sphere: every ray is a candidate
                return np.flatnonzero(t_limit > 0)
            # Inside the cone of the sphere: proj >= sqrt(|w|^2 - r^2), with a margin for float32.
            cone = np.float32(np.sqrt(w2 - radius * radius) - 4e-7 * np.sqrt(w2))
            pre = self._group_rays(np.array(w, float), float(np.sqrt(w2)), radius)
            if pre is not None:
                if not len(pre):
                    return pre
                proj = self.d[0][pre] * w[0] + self.d[1][pre] * w[1] + self.d[2][pre] * w[2]
                ok = (proj >= cone) & (proj - r < t_limit[pre])
                return pre[ok]
            proj = self.d[0] * w[0] + self.d[1] * w[1] + self.d[2] * w[2]
            ok = (proj >= cone) & (proj - r < t_limit)
            return np.flatnonzero(ok)
        w = [c[i] - self.o[i] for i in range(3)]
        proj = self.d[0] * w[0] + self.d[1] * w[1] + self.d[2] * w[2]
        dist2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2] - proj * proj
        ok = (dist2 <= r * r) & (proj + r > 0) & (proj - r < t_limit)
        return np.flatnonzero(ok)


def _box_hit(box: Box, rays: _Rays, sel: np.ndarray, t_limit: np.ndarray):
    """Entry distance, hit mask, local face axis and sign for rays sel against a box."""
    cy, sy = np.float32(np.cos(box.yaw_rad)), np.float32(np.sin(box.yaw_rad))
    c = [np.float32(v) for v in box.centre]
    h = [np.float32(v) for v in box.half_size]
    ox = rays.origin(0, sel) - c[0]
    oy = rays.origin(1, sel) - c[1]
    oz = rays.origin(2, sel) - c[2]
    dx, dy, dz = rays.d[0][sel], rays.d[1][sel], rays.d[2][sel]
    # Into the box's frame (turn by -yaw about z).
    lox, loy = cy * ox + sy * oy, -sy * ox + cy * oy
    ldx, ldy = cy * dx + sy * dy, -sy * dx + cy * dy
    t_near = np.full(len(sel), -np.inf, np.float32)
    t_far = np.full(len(sel), np.inf, np.float32)
    axis = np.zeros(len(sel), np.int8)
    with np.errstate(divide='ignore', invalid='ignore'):
        for k, (o, d, hk) in enumerate(((lox, ldx, h[0]), (loy, ldy, h[1]), (oz, dz, h[2]))):
            inv = np.float32(1.0) / np.where(d == 0, np.float32(1e-12), d)
            t1 = (-hk - o) * inv
            t2 = (hk - o) * inv
            tn = np.minimum(t1, t2)
            tf = np.maximum(t1, t2)
            better = tn > t_near
            t_near = np.where(better, tn, t_near)
            axis[better] = k
            np.minimum(t_far, tf, out=t_far)
    hit = (t_near <= t_far) & (t_near > _EPS_M) & (t_near < t_limit)
    return t_near, hit, axis, (ldx, ldy, dz)


def _box_surface(box: Box, axis: np.ndarray, ldirs, points: list[np.ndarray]):
    """World normals and texture coordinates of hits on a box's faces."""
    cy, sy = np.float32(np.cos(box.yaw_rad)), np.float32(np.sin(box.yaw_rad))
    ldx, ldy, dz = ldirs
    n = len(axis)
    lnx = np.where(axis == 0, -np.sign(ldx), 0).astype(np.float32)
    lny = np.where(axis == 1, -np.sign(ldy), 0).astype(np.float32)
    lnz = np.where(axis == 2, -np.sign(dz), 0).astype(np.float32)
    normal = np.empty((n, 3), np.float32)
    normal[:, 0] = cy * lnx - sy * lny
    normal[:, 1] = sy * lnx + cy * lny
    normal[:, 2] = lnz
    px, py, pz = points
    # Vertical faces: u along the face in world coordinates (continuous over a wall's pieces), v = z.
    along_x = px * cy + py * sy           # along the box's local x axis
    along_y = -px * sy + py * cy          # along its local y axis
    uv = np.empty((n, 2), np.float32)
    uv[:, 0] = np.where(axis == 0, along_y, along_x)
    uv[:, 1] = np.where(axis == 2, along_y, pz)
    return normal, uv


def _cylinder_hit(cyl: Cylinder, rays: _Rays, sel: np.ndarray, t_limit: np.ndarray):
    ox = rays.origin(0, sel) - np.float32(cyl.centre_xy[0])
    oy = rays.origin(1, sel) - np.float32(cyl.centre_xy[1])
    oz = rays.origin(2, sel)
    dx, dy, dz = rays.d[0][sel], rays.d[1][sel], rays.d[2][sel]
    r = np.float32(cyl.radius_m)
    a = dx * dx + dy * dy
    safe_a = np.where(a > 1e-12, a, np.float32(1e-12))
    # Solve about the ray's closest approach to the axis (stable for far origins in float32).
    t_ca = -(ox * dx + oy * dy) / safe_a
    qx, qy = ox + t_ca * dx, oy + t_ca * dy
    disc = r * r - (qx * qx + qy * qy)
    with np.errstate(invalid='ignore', divide='ignore'):
        t_side = t_ca - np.sqrt(np.maximum(disc, 0) / safe_a)
    z_side = oz + t_side * dz
    side_ok = (disc >= 0) & (a > 1e-12) & (t_side > _EPS_M) & (z_side >= cyl.z0) & (z_side <= cyl.z1)
    t = np.where(side_ok, t_side, np.float32(np.inf))
    cap = np.zeros(len(sel), bool)
    with np.errstate(invalid='ignore', divide='ignore'):
        for z_cap in (cyl.z1, cyl.z0):
            tc = (np.float32(z_cap) - oz) / np.where(dz == 0, np.float32(1e-12), dz)
            cx, cy_ = ox + tc * dx, oy + tc * dy
            ok = (tc > _EPS_M) & (cx * cx + cy_ * cy_ <= r * r) & (tc < t)
            t = np.where(ok, tc, t)
            cap |= ok
    hit = np.isfinite(t) & (t < t_limit)
    return t, hit, cap


def _cylinder_surface(cyl: Cylinder, cap: np.ndarray, dz: np.ndarray, points: list[np.ndarray]):
    px, py, pz = points
    rx = (px - np.float32(cyl.centre_xy[0])) / np.float32(cyl.radius_m)
    ry = (py - np.float32(cyl.centre_xy[1])) / np.float32(cyl.radius_m)
    n = len(px)
    normal = np.zeros((n, 3), np.float32)
    normal[:, 0] = np.where(cap, 0, rx)
    normal[:, 1] = np.where(cap, 0, ry)
    normal[:, 2] = np.where(cap, -np.sign(dz), 0)
    uv = np.empty((n, 2), np.float32)
    uv[:, 0] = np.where(cap, px, np.arctan2(ry, rx) * np.float32(cyl.radius_m))
    uv[:, 1] = np.where(cap, py, pz)
    return normal, uv


def _height_field_hits(hf, origins, dirs, t_plane: np.ndarray) -> np.ndarray:
    """Where each downward ray meets z = h(x, y): safeguarded Newton (bisection fallback).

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


def _floor_hit(scene: Scene, rays: _Rays, t_limit: np.ndarray):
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
        t = np.where(down, -oz / np.where(down, dz, np.float32(-1)), np.float32(np.inf)).astype(np.float32)
    t[t <= _EPS_M] = np.inf
    t[t > np.float32(scene.max_distance_m)] = np.inf
    normal = np.zeros((n, 3), np.float32)
    normal[:, 2] = 1
    hf = scene.height_field
    sel = np.flatnonzero(np.isfinite(t) & (t < t_limit * 1.5))
    if hf is not None and len(sel):
        ts = _height_field_hits(hf, [rays.origin(k, sel) for k in range(3)], [rays.d[k][sel] for k in range(3)], t[sel])
        xy = np.stack([rays.origin(0, sel) + ts * rays.d[0][sel], rays.origin(1, sel) + ts * rays.d[1][sel]], axis=1)
        _h, g = hf.height_and_gradient(xy)
        nrm = np.stack([-g[:, 0], -g[:, 1], np.ones(len(sel), np.float32)], axis=1)
        normal[sel] = nrm / np.linalg.norm(nrm, axis=1, keepdims=True)
        t[sel] = ts
    return t, normal


def cast(scene: Scene, origins: np.ndarray, directions: np.ndarray, *,
         t_max: float | np.ndarray = np.inf, skip_kinds: tuple[str, ...] = (),
         group_sizes: np.ndarray | None = None) -> Hits:
    """First hit of every ray: origins (3,) shared or (N, 3), unit directions (N, 3).

    group_sizes (shared origin only): the rays come in consecutive groups of neighbouring
    directions of these sizes (e.g. image tiles), which speeds up the tests.
    """
    rays = _Rays(origins, directions, group_sizes)
    n = rays.n
    t_best = np.broadcast_to(np.asarray(t_max, np.float32), (n,)).copy()
    index = np.full(n, NOTHING, np.int32)
    t_floor, floor_normal = _floor_hit(scene, rays, t_best)
    on_floor = t_floor < t_best
    t_best[on_floor] = t_floor[on_floor]
    index[on_floor] = FLOOR
    normal = floor_normal
    uv = np.zeros((n, 2), np.float32)
    records = []
    for i, solid in enumerate(scene.solids):
        if solid.kind in skip_kinds:
            continue
        centre, radius = solid.bounding_sphere()
        sel = rays.candidates(centre, radius, t_best)
        if not len(sel):
            continue
        if isinstance(solid, Box):
            t, hit, axis, ldirs = _box_hit(solid, rays, sel, t_best[sel])
            extra = (axis, ldirs)
        else:
            t, hit, cap = _cylinder_hit(solid, rays, sel, t_best[sel])
            extra = (cap, rays.d[2][sel])
        if not hit.any():
            continue
        idx = sel[hit]
        t_best[idx] = t[hit]
        index[idx] = i + 1
        records.append((i, idx, hit, extra))
    # Surface attributes only for the rays each solid finally won.
    with np.errstate(invalid='ignore'):   # inf * 0 for rays that hit nothing
        points = [rays.origin(k, None) + t_best * rays.d[k] for k in range(3)]
    for i, idx, hit, extra in records:
        won = index[idx] == i + 1
        if not won.any():
            continue
        rows = idx[won]
        p = [np.broadcast_to(points[k], (n,))[rows] for k in range(3)]
        solid = scene.solids[i]
        if isinstance(solid, Box):
            axis, ldirs = extra
            pick = np.flatnonzero(hit)[won]
            nrm, tex = _box_surface(solid, axis[pick], tuple(a[pick] for a in ldirs), p)
        else:
            cap, dz = extra
            pick = np.flatnonzero(hit)[won]
            nrm, tex = _cylinder_surface(solid, cap[pick], dz[pick], p)
        normal[rows] = nrm
        uv[rows] = tex
    floor_rows = index == FLOOR
    pts = np.stack([np.broadcast_to(points[k], (n,)) for k in range(3)], axis=1).astype(np.float32)
    uv[floor_rows] = pts[floor_rows, :2]
    missed = index == NOTHING
    t_best[missed] = np.inf
    pts[missed] = np.nan
    return Hits(t=t_best, index=index, normal=normal, uv=uv, points=pts)


def occluded(scene: Scene, origins: np.ndarray, directions: np.ndarray, t_max: np.ndarray, *,
             skip_kinds: tuple[str, ...] = (), group_sizes: np.ndarray | None = None) -> np.ndarray:
    """Whether anything (floor or solid) lies on each ray before t_max: shadow rays.

    origins (3,) shared or (N, 3); directions (N, 3), or (3,) shared by all rays (parallel).
    """
    rays = _Rays(origins, directions, group_sizes)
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
            _t, hit, _a, _l = _box_hit(solid, rays, sel, limit[sel])
        else:
            _t, hit, _c = _cylinder_hit(solid, rays, sel, limit[sel])
        blocked[sel[hit]] = True
    return blocked
