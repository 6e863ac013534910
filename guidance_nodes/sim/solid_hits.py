# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Rays as the ray caster stores them and their first hits with the scene's boxes and cylinders.

The rays are stored per component, origins shared or per ray. sim.raycast casts them; this module
has the per-solid tests.
"""
from __future__ import annotations

from guidance_nodes.sim.scene import Box
from guidance_nodes.sim.scene import Cylinder
import numpy as np

_EPS_M = 1e-4


class Rays:
    """
    Origins and unit directions as component arrays.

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
        self.o = (
            [o[i] for i in range(3)] if self.shared
            else [np.ascontiguousarray(o[:, i]) for i in range(3)])
        self.groups = None
        sizes = (
            None if group_sizes is None or len(group_sizes) < 2
            else np.asarray(group_sizes, np.int64))
        if self.parallel:
            self._init_parallel(d, sizes)
        elif self.shared and sizes is not None:
            starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
            axis = np.stack([np.add.reduceat(c, starts) for c in self.d],
                            axis=1).astype(np.float64)
            axis /= np.maximum(np.linalg.norm(axis, axis=1, keepdims=True), 1e-12)
            cos = sum(self.d[i] * np.repeat(axis[:, i], sizes).astype(np.float32)
                      for i in range(3))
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
        """Return indices of the rays that can reach the bounding sphere before their t_limit."""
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


def box_hit(box: Box, rays: Rays, sel: np.ndarray, t_limit: np.ndarray):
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


def box_surface(box: Box, axis: np.ndarray, ldirs, points: list[np.ndarray]):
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
    # Vertical faces: u along the face in world coordinates (continuous over a wall's pieces), v =
    # z.
    along_x = px * cy + py * sy           # along the box's local x axis
    along_y = -px * sy + py * cy          # along its local y axis
    uv = np.empty((n, 2), np.float32)
    uv[:, 0] = np.where(axis == 0, along_y, along_x)
    uv[:, 1] = np.where(axis == 2, along_y, pz)
    return normal, uv


def cylinder_hit(cyl: Cylinder, rays: Rays, sel: np.ndarray, t_limit: np.ndarray):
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
    side_ok = (
        (disc >= 0) & (a > 1e-12) & (t_side > _EPS_M) & (z_side >= cyl.z0) & (z_side <= cyl.z1)
    )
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


def cylinder_surface(cyl: Cylinder, cap: np.ndarray, dz: np.ndarray, points: list[np.ndarray]):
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
