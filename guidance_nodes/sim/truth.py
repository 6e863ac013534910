# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Ground truth of a simulated frame: walkable floor mask, floor plane, doors, sector distances.

Choices (the contract leaves them open):
- Walkable floor = a fisheye pixel whose ray first hits the floor at a point outside the
  footprint of every solid low enough to block a walker (under a table is not walkable), and
  on the wearer's level: where the ground steps down (Scene.ground_steps: a dock, a kerb,
  stairs going down) everything from the first edge on is not walkable from here.
- The true plane is the world's z = 0 (the mean level of irregular terrain) in the depth frame;
  user_footprint is floor_frame.footprint_transform of it.
- Sectors are what a perfect perception would report: a user_footprint cell is free when its
  centre, seen by the fisheye, lands on a walkable-floor pixel of the true mask; everything
  else (walls, obstacles, floor the fisheye cannot see) is not free. The strip definition of
  the contract is then applied to that grid (sector_distances).
- The walkable cells of a free-space grid (walkable_cells_in_view) come from the geometry alone:
  the floor under a cell's centre is walkable, inside the fisheye's image, and nothing of the
  scene lies on the line of sight to it (the wearer's own body aside, as for the sectors).
- A door is in the truth of a frame when at least MIN_DOOR_VISIBLE of its opening is seen
  unoccluded in the fisheye and its centre is within MAX_DOOR_DISTANCE_M.
"""
from __future__ import annotations

from dataclasses import dataclass
import math

import cv2
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.floor_frame import footprint_transform
from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.geometry.floor_frame import transform_points
from guidance_nodes.sim import raycast
from guidance_nodes.sim.raycast import FLOOR
from guidance_nodes.sim.raycast import Hits
from guidance_nodes.sim.scene import Box
from guidance_nodes.sim.scene import Cylinder
from guidance_nodes.sim.scene import Door
from guidance_nodes.sim.scene import Scene
import numpy as np

SECTOR_EDGES_DEG = ((-90, -54), (-54, -18), (-18, 18), (18, 54), (54, 90))   # Right .. Left
STRIP_HALF_WIDTH_M = 0.35
STAND_RADIUS_M = 0.3
RANGE_CAP_M = 20.0
GRID_RESOLUTION_M = 0.05
MIN_DOOR_VISIBLE = 0.5
MAX_DOOR_DISTANCE_M = 8.0


def walkable_xy(scene: Scene, xy: np.ndarray) -> np.ndarray:
    """Tell where the floor at xy (N, 2) lies outside every blocking solid's footprint (exact)."""
    xy = np.asarray(xy, np.float32)
    free = np.ones(len(xy), bool)
    for s in scene.blocking_solids():
        if isinstance(s, Box):
            c, sn = math.cos(s.yaw_rad), math.sin(s.yaw_rad)
            d = xy - np.asarray(s.centre[:2], np.float32)
            lx = c * d[:, 0] + sn * d[:, 1]
            ly = -sn * d[:, 0] + c * d[:, 1]
            free &= ~((np.abs(lx) <= s.half_size[0]) & (np.abs(ly) <= s.half_size[1]))
        elif isinstance(s, Cylinder):
            d = xy - np.asarray(s.centre_xy, np.float32)
            free &= (d * d).sum(axis=1) > s.radius_m ** 2
    return free & ~_below_the_edge(scene, xy)


def _below_the_edge(scene: Scene, xy: np.ndarray) -> np.ndarray:
    """
    Return True where the ground has stepped down (ground_steps).

    Lower ground is not walkable from z = 0.
    """
    if scene.ground_steps is None:
        return np.zeros(len(xy), bool)
    return scene.ground_steps.beyond(xy)


class WalkableMap:
    """
    The scene's blocking footprints rasterised once (1 cm cells): a fast walkable_xy.

    Points within a cell of a footprint's edge are decided exactly by walkable_xy.
    """

    def __init__(self, scene: Scene, *, resolution_m: float = 0.01) -> None:
        self.scene = scene
        self.res = resolution_m
        solids = [s for s in scene.blocking_solids() if s.kind != 'wearer']
        corners = [self._outline(s) for s in solids]
        pts = np.concatenate(corners) if corners else np.zeros((1, 2))
        self.x0, self.y0 = pts.min(axis=0) - 0.1
        x1, y1 = pts.max(axis=0) + 0.1
        self.shape = (int(math.ceil((y1 - self.y0) / self.res)) + 1,
                      int(math.ceil((x1 - self.x0) / self.res)) + 1)
        inside = np.zeros(self.shape, np.uint8)
        edge = np.zeros(self.shape, np.uint8)
        shift = 4
        for outline in corners:
            px = np.rint(((outline - [self.x0, self.y0]) / self.res - 0.5)
                         * (1 << shift)).astype(np.int32)
            cv2.fillPoly(inside, [px], 1, lineType=cv2.LINE_8, shift=shift)
            cv2.polylines(edge, [px], True, 1, thickness=3, lineType=cv2.LINE_8, shift=shift)
        self.inside = inside.astype(bool)
        self.edge = edge.astype(bool)

    @staticmethod
    def _outline(s) -> np.ndarray:
        if isinstance(s, Box):
            c, sn = math.cos(s.yaw_rad), math.sin(s.yaw_rad)
            hx, hy = s.half_size[0], s.half_size[1]
            local = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
            return local @ np.array([[c, sn], [-sn, c]]) + np.asarray(s.centre[:2])
        a = np.linspace(0, 2 * math.pi, 48, endpoint=False)
        r = s.radius_m / math.cos(math.pi / 48)   # polygon around the circle
        return np.stack([s.centre_xy[0] + r * np.cos(a), s.centre_xy[1] + r * np.sin(a)], axis=1)

    def __call__(self, xy: np.ndarray) -> np.ndarray:
        xy = np.asarray(xy, np.float64)
        i = np.floor((xy[:, 1] - self.y0) / self.res).astype(np.int64)
        j = np.floor((xy[:, 0] - self.x0) / self.res).astype(np.int64)
        ok = (i >= 0) & (i < self.shape[0]) & (j >= 0) & (j < self.shape[1])
        free = np.ones(len(xy), bool)
        free[ok] = ~self.inside[i[ok], j[ok]]
        near = np.zeros(len(xy), bool)
        near[ok] = self.edge[i[ok], j[ok]]
        if near.any():
            free[near] = walkable_xy(self.scene, xy[near])
        return free & ~_below_the_edge(self.scene, xy)


def floor_mask(scene: Scene, hits: Hits, pixels_vu: tuple[np.ndarray, np.ndarray],
               shape: tuple[int, int], walkable: WalkableMap | None = None) -> np.ndarray:
    """mono8 (H, W): 255 where the pixel sees walkable floor."""
    walkable = walkable or WalkableMap(scene)
    on_floor = np.flatnonzero(hits.index == FLOOR)
    ok = np.zeros(len(hits.t), bool)
    ok[on_floor] = walkable(hits.points[on_floor, :2])
    mask = np.zeros(shape, np.uint8)
    mask[pixels_vu] = np.where(ok, 255, 0).astype(np.uint8)
    return mask


def floor_behind_wearer(scene: Scene, hits: Hits, origin: np.ndarray, rays_world: np.ndarray,
                        pixels_vu: tuple[np.ndarray, np.ndarray], shape: tuple[int, int],
                        walkable: WalkableMap) -> np.ndarray:
    """mono8: walkable floor hidden only by the wearer's own body (free for the sectors)."""
    kinds = np.array([s.kind == 'wearer' for s in scene.solids] + [False])
    rows = np.flatnonzero(kinds[np.where(hits.index > 0, hits.index - 1, len(scene.solids))])
    mask = np.zeros(shape, np.uint8)
    if not len(rows):
        return mask
    behind = raycast.cast(scene, origin, rays_world[rows], skip_kinds=('wearer',))
    floor = behind.index == FLOOR
    ok = np.zeros(len(rows), bool)
    ok[floor] = walkable(behind.points[floor, :2])
    mask[pixels_vu[0][rows], pixels_vu[1][rows]] = np.where(ok, 255, 0).astype(np.uint8)
    return mask


# walkable_cells_in_view proves whole blocks of this many cells a side hidden at once
BLOCK_CELLS = 4


def walkable_cells_in_view(scene: Scene, walkable: WalkableMap, T_world_fisheye: np.ndarray,
                           T_world_footprint: np.ndarray, model, x_m: np.ndarray,
                           y_m: np.ndarray) -> np.ndarray:
    """
    Find the user_footprint cells (centres x_m, y_m) that are walkable floor in view.

    Returns (len(y_m), len(x_m)) bool.

    scene without the wearer's body: floor only the body hides counts, as it does for the sectors.
    A block of cells whose four corner points the same solid hides is hidden as a whole (the
    solids are convex and stand on the floor); every other cell gets its own line of sight.
    """
    x_m, y_m = np.asarray(x_m, float), np.asarray(y_m, float)
    origin = T_world_fisheye[:3, 3]
    rows, cols = np.arange(len(y_m)), np.arange(len(x_m))
    if not (len(x_m) and len(y_m)):
        return np.zeros((len(y_m), len(x_m)), bool)
    cr, cc = np.meshgrid(_block_corners(len(y_m)), _block_corners(len(x_m)), indexing='ij')
    hider = _first_solid(scene, origin, _floor_points(scene, T_world_footprint, x_m[cc.ravel()],
                                                      y_m[cr.ravel()]))
    hider = hider.reshape(cr.shape)
    hidden = (hider[:-1,
                    :-1] > 0) & (hider[:-1,
                                       :-1] == hider[1:,
                                                     :-1]) & (hider[:-1, :-1] == hider[:-1, 1:]) \
        & (hider[:-1, :-1] == hider[1:, 1:])                       # (blocks down, blocks across)
    block_r = np.minimum(rows // BLOCK_CELLS, hidden.shape[0] - 1)
    block_c = np.minimum(cols // BLOCK_CELLS, hidden.shape[1] - 1)
    todo_r, todo_c = np.nonzero(~hidden[block_r][:, block_c])
    points = _floor_points(scene, T_world_footprint, x_m[todo_c], y_m[todo_r])
    sight = points - origin
    distance = np.linalg.norm(sight, axis=1)
    # Stop short of the floor point itself (float32 rays), so only what lies before it counts.
    seen = ~raycast.occluded(scene, origin, sight / distance[:, None], distance * 0.999 - 0.01)
    seen[seen] = walkable(points[seen, :2])
    uv, ok = model.project(transform_points(invert_transform(T_world_fisheye), points[seen]))
    ok &= (uv[:, 0] >= -0.5) & (uv[:, 0] < model.width
                                - 0.5) & (uv[:, 1] >= -0.5) & (uv[:, 1] < model.height - 0.5)
    seen[seen] = ok
    cells = np.zeros((len(y_m), len(x_m)), bool)
    cells[todo_r[seen], todo_c[seen]] = True
    return cells


def _block_corners(n: int) -> np.ndarray:
    """
    Cell indices of the block corners along an axis of n cells.

    0, B, 2B, ..., n - 1 (two at least).
    """
    corners = np.minimum(np.arange(0, n + BLOCK_CELLS - 1, BLOCK_CELLS), n - 1)
    return corners if len(corners) > 1 else np.array([0, 0])


def _floor_points(scene: Scene, T_world_footprint: np.ndarray, x_m: np.ndarray,
                  y_m: np.ndarray) -> np.ndarray:
    """
    Return world points (N, 3) of the floor under user_footprint points (x_m, y_m).

    The points lie on the terrain, if any.
    """
    points = transform_points(T_world_footprint, np.stack([x_m, y_m, np.zeros(len(x_m))], axis=1))
    if scene.height_field is not None:
        points[:, 2] = scene.height_field.height(points[:, :2])
    if scene.ground_steps is not None:
        points[:, 2] = scene.ground_steps.height(points[:, :2])
    return points


def _first_solid(scene: Scene, origin: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Index + 1 of the solid first hit on the way from origin to each point; 0 or less: none."""
    sight = points - origin
    distance = np.linalg.norm(sight, axis=1)
    return raycast.cast(scene, origin, sight / distance[:, None], t_max=distance * 0.999
                        - 0.01).index


def true_plane(T_world_depth: np.ndarray) -> FloorPlane:
    """Return the world floor z = 0 in the depth frame."""
    return FloorPlane(normal=np.array([0.0, 0.0, 1.0]),
                      offset=0.0).transformed(invert_transform(T_world_depth))


def footprint_in_world(T_world_depth: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(T_depth_footprint, T_world_footprint) of the true plane."""
    T_depth_footprint = footprint_transform(true_plane(T_world_depth))
    return T_depth_footprint, T_world_depth @ T_depth_footprint


# ---------------------------------------------------------------------------- doors

@dataclass(frozen=True)
class DoorTruth:
    door: Door
    # x through the door (away from the wearer), z up, at floor level
    T_footprint_door: np.ndarray
    visible_share: float


def _door_corners(door: Door) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    Return the opening rectangle in the wall's mid-plane.

    It is given as a corner and the along and up edge vectors.
    """
    n = np.array([math.cos(door.normal_yaw_rad), math.sin(door.normal_yaw_rad), 0.0])
    along = np.array([-n[1], n[0], 0.0])
    centre = np.array([door.centre_xy[0], door.centre_xy[1], 0.0])
    corner = centre - along * 0.5 * door.width_m
    return corner, along * door.width_m, np.array([0.0, 0.0, door.height_m])


def door_visibility(door: Door, origin: np.ndarray, rays_world: np.ndarray, hits: Hits) -> float:
    """Share of the opening's pixels (in the image circle) whose ray reaches it unoccluded."""
    corner, e1, e2 = _door_corners(door)
    centre = corner + 0.5 * (e1 + e2)
    w = centre - origin
    dist = float(np.linalg.norm(w))
    radius = 0.5 * float(np.linalg.norm(e1 + e2))
    if dist <= radius:
        rows = np.arange(len(rays_world))
    else:   # only the rays inside the cone around the opening
        rows = np.flatnonzero(
            rays_world @ (w / dist).astype(np.float32) >= math.sqrt(1 - (radius / dist) ** 2)
        )
    if not len(rows):
        return 0.0
    rays = rays_world[rows].astype(np.float64)
    normal = np.cross(e1, e2)
    normal /= np.linalg.norm(normal)
    denom = rays @ normal
    with np.errstate(divide='ignore', invalid='ignore'):
        t = ((corner - origin) @ normal) / denom
    p = origin + t[:, None] * rays
    a = (p - corner) @ e1 / (e1 @ e1)
    b = (p - corner) @ e2 / (e2 @ e2)
    inside = (t > 0) & (a >= 0) & (a <= 1) & (b >= 0) & (b <= 1)
    covered = int(inside.sum())
    if covered == 0:
        return 0.0
    # Unoccluded: nothing closer than the wall's front face (frame trims and the panel count).
    slack = (0.5 * door.thickness_m + 0.03) / np.maximum(np.abs(denom), 0.1)
    seen = inside & (hits.t[rows] >= t - slack)
    return float(seen.sum()) / covered


def doors_in_view(scene: Scene, T_world_footprint: np.ndarray, origin: np.ndarray,
                  rays_world: np.ndarray, hits: Hits) -> list[DoorTruth]:
    T_footprint_world = invert_transform(T_world_footprint)
    out = []
    for door in scene.doors:
        centre_w = np.array([door.centre_xy[0], door.centre_xy[1], 0.0])
        centre_f = transform_points(T_footprint_world, centre_w[None])[0]
        if math.hypot(centre_f[0], centre_f[1]) > MAX_DOOR_DISTANCE_M:
            continue
        share = door_visibility(door, origin, rays_world, hits)
        if share < MIN_DOOR_VISIBLE:
            continue
        n_w = np.array([math.cos(door.normal_yaw_rad), math.sin(door.normal_yaw_rad), 0.0])
        n_f = T_footprint_world[:3, :3] @ n_w
        if n_f[:2] @ centre_f[:2] < 0:   # point through the door, away from the wearer
            n_f = -n_f
        yaw = math.atan2(n_f[1], n_f[0])
        T = np.eye(4)
        T[:3, :3] = [[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0],
                     [0, 0, 1]]
        T[:3, 3] = [centre_f[0], centre_f[1], 0.0]
        out.append(DoorTruth(door=door, T_footprint_door=T, visible_share=share))
    return out


# ---------------------------------------------------------------------------- sectors

@dataclass(frozen=True)
class FreeGrid:
    free: np.ndarray          # (rows along +y, cols along +x) bool
    resolution_m: float
    origin_xy: tuple[float, float]   # centre of cell (0, 0) in user_footprint

    def cell_centres(self) -> tuple[np.ndarray, np.ndarray]:
        rows, cols = self.free.shape
        x = self.origin_xy[0] + self.resolution_m * np.arange(cols)
        y = self.origin_xy[1] + self.resolution_m * np.arange(rows)
        return np.meshgrid(x, y)


def free_grid(mask: np.ndarray, model, T_fisheye_footprint: np.ndarray, *,
              resolution_m: float = GRID_RESOLUTION_M, reach_m: float = RANGE_CAP_M
              + 0.5) -> FreeGrid:
    """Cells of user_footprint whose centre the fisheye sees as walkable floor (nearest pixel)."""
    n_x = int(round((reach_m + 0.5) / resolution_m))
    n_y = int(round(2 * reach_m / resolution_m)) + 1
    grid = FreeGrid(np.zeros((n_y, n_x), bool), resolution_m, (-0.5, -reach_m))
    gx, gy = grid.cell_centres()
    pts = np.stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)], axis=1)
    uv, ok = model.project(transform_points(T_fisheye_footprint, pts))
    u = np.rint(np.nan_to_num(uv[:, 0], nan=-1)).astype(np.int64)
    v = np.rint(np.nan_to_num(uv[:, 1], nan=-1)).astype(np.int64)
    ok &= (u >= 0) & (u < mask.shape[1]) & (v >= 0) & (v < mask.shape[0])
    free = np.zeros(gx.size, bool)
    free[ok] = mask[v[ok], u[ok]] > 0
    return FreeGrid(free.reshape(gx.shape), resolution_m, grid.origin_xy)


def bearing_distances(grid: FreeGrid, bearings_deg: np.ndarray) -> np.ndarray:
    """Walkable distance along each bearing: to the first not-free cell in the 0.7 m strip."""
    gx, gy = grid.cell_centres()
    r = np.hypot(gx, gy)
    ignored = (gx < 0) | (r <= STAND_RADIUS_M)            # behind the wearer or where they stand
    blocking = ~grid.free & ~ignored
    # Only blocking cells next to a passable one can be the first a strip meets: a strip is
    # 14 cells wide, so the cell just before the first blocking one (in s, inside the strip)
    # is passable and within two cells of it.
    passable = (grid.free | ignored).astype(np.uint8)
    near = cv2.dilate(passable, np.ones((5, 5), np.uint8)).astype(bool)
    cand = blocking & near
    bx, by = gx[cand], gy[cand]
    out = np.full(len(bearings_deg), RANGE_CAP_M)
    b = np.radians(np.asarray(bearings_deg, float))
    for start in range(0, len(b), 32):
        cb, sb = np.cos(b[start:start + 32])[:, None], np.sin(b[start:start + 32])[:, None]
        s = bx[None, :] * cb + by[None, :] * sb
        lateral = -bx[None, :] * sb + by[None, :] * cb
        hit = (np.abs(lateral) <= STRIP_HALF_WIDTH_M) & (s > 0)
        s = np.where(hit, s, np.inf)
        out[start:start + 32] = np.minimum(s.min(axis=1), RANGE_CAP_M)
    return out


def sector_distances(grid: FreeGrid) -> np.ndarray:
    """[Right, Front-right, Front, Front-left, Left] free distances, metres, capped at 20."""
    bearings = np.arange(-90, 91)
    walk = bearing_distances(grid, bearings)
    return np.array([walk[(bearings >= lo) & (bearings <= hi)].max() for lo,
                     hi in SECTOR_EDGES_DEG])
