"""Scenes of the rig simulator: primitives with materials in a world frame with z up.

A scene is a floor (the plane z = 0, optionally with a height field of a few cm), a list of
solids (oriented boxes that turn about z, vertical cylinders), lights, a sky and the doors
(kept apart for the ground truth; their panels, frames and openings are ordinary solids).
Builders at the bottom (``wall_with_openings``, ``add_door``, ``add_table`` ...) turn
furniture and rooms into solids so that cases read like a floor plan.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from guidance_nodes.sim.ground_steps import GroundSteps

# A solid whose lowest point is below this height blocks a walking person: the floor under
# its footprint is not walkable (a table top at 0.75 m does, a ceiling lamp at 2.3 m does not).
BLOCKING_BELOW_M = 1.9
RASTER_M = 0.02     # height-field sampling step


@dataclass(frozen=True)
class Material:
    """Surface appearance. Colours are linear BGR albedo in [0, 1]."""

    name: str
    colour_bgr: tuple[float, float, float]
    texture: str = 'paint'        # see textures.TEXTURES
    scale_m: float = 0.3          # tile / plank / pattern size
    contrast: float = 0.08        # strength of the texture's variation
    second_bgr: tuple[float, float, float] | None = None   # grout, grass, grain colour
    specular: float = 0.0         # Blinn-Phong highlight strength
    shininess: float = 30.0
    reflectivity: float = 0.0     # share of a mirrored image (polished floors)
    ir_albedo: float = 0.6        # structured-light return strength; dark surfaces drop out
    depth_return: bool = True     # False for glass and sky: never a depth return
    emissive: float = 0.0         # self-lit (windows seen as bright panes, lamps)


@dataclass(frozen=True)
class HeightField:
    """Irregular terrain z = sum of sinusoids + Gaussian bumps (metres)."""

    wave_vectors: np.ndarray = field(repr=False)    # (K, 2) rad/m
    wave_amplitudes_m: np.ndarray = field(repr=False)
    wave_phases: np.ndarray = field(repr=False)
    bump_centres: np.ndarray = field(repr=False)    # (B, 2)
    bump_heights_m: np.ndarray = field(repr=False)
    bump_radii_m: np.ndarray = field(repr=False)

    extent_m: float = 12.0                          # bumps lie within +-extent_m

    def height(self, xy: np.ndarray) -> np.ndarray:
        return self.height_and_gradient(xy)[0]

    @functools.cached_property
    def bound_m(self) -> float:
        """An upper bound of |height| everywhere (raster inside, waves alone outside)."""
        _x0, _step, values = self._raster
        return float(max(np.abs(values[:, 0]).max(), np.abs(self.wave_amplitudes_m).sum())) + 1e-3

    def analytic(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Heights (N,) and gradients (N, 2) evaluated term by term (slow; builds the raster)."""
        xy = np.asarray(xy, dtype=np.float64)
        phase = xy @ self.wave_vectors.T + self.wave_phases
        h = np.sin(phase) @ self.wave_amplitudes_m
        grad = (np.cos(phase) * self.wave_amplitudes_m) @ self.wave_vectors
        for c, hb, rb in zip(self.bump_centres, self.bump_heights_m, self.bump_radii_m):
            d = xy - np.asarray(c)
            near = np.abs(d).max(axis=1) < 4 * rb
            if not near.any():
                continue
            dn = d[near]
            g = hb * np.exp(-(dn * dn).sum(axis=1) / (2 * rb * rb))
            h[near] += g
            grad[near] -= dn * (g / (rb * rb))[:, None]
        return h, grad

    @functools.cached_property
    def _raster(self) -> tuple[float, float, np.ndarray]:
        """Heights and gradients sampled every RASTER_M over the bumps' area: (x0, step, (3, n, n))."""
        half = self.extent_m + 2.0
        n = int(round(2 * half / RASTER_M)) + 1
        axis = -half + RASTER_M * np.arange(n)
        gx, gy = np.meshgrid(axis, axis)
        values = np.zeros((3, n, n))
        for k, a, ph in zip(self.wave_vectors, self.wave_amplitudes_m, self.wave_phases):
            phase = gx * k[0] + gy * k[1] + ph
            values[0] += a * np.sin(phase)
            c = a * np.cos(phase)
            values[1] += c * k[0]
            values[2] += c * k[1]
        for c, hb, rb in zip(self.bump_centres, self.bump_heights_m, self.bump_radii_m):
            lo = np.clip(np.floor((np.asarray(c) - 4 * rb + half) / RASTER_M).astype(int), 0, n)
            hi = np.clip(np.ceil((np.asarray(c) + 4 * rb + half) / RASTER_M).astype(int) + 1, 0, n)
            win = (slice(lo[1], hi[1]), slice(lo[0], hi[0]))
            dx, dy = gx[win] - c[0], gy[win] - c[1]
            g = hb * np.exp(-(dx * dx + dy * dy) / (2 * rb * rb))
            values[0][win] += g
            values[1][win] -= dx * g / (rb * rb)
            values[2][win] -= dy * g / (rb * rb)
        # (n*n, 3): one gather fetches a cell's height and gradient together
        return -half, RASTER_M, np.ascontiguousarray(values.reshape(3, -1).T, dtype=np.float32)

    def height_and_gradient(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Heights (N,) and gradients (N, 2) at points (N, 2): bilinear in the raster, analytic outside."""
        xy = np.asarray(xy, dtype=np.float32)
        x0, step, values = self._raster
        n = int(round(math.sqrt(values.shape[0])))
        fx = (xy[:, 0] - np.float32(x0)) / np.float32(step)
        fy = (xy[:, 1] - np.float32(x0)) / np.float32(step)
        inside = (fx >= 0) & (fx < n - 1) & (fy >= 0) & (fy < n - 1)
        h = np.zeros(len(xy), np.float32)
        grad = np.zeros((len(xy), 2), np.float32)
        i = np.flatnonzero(inside)
        if len(i):
            ix, iy = fx[i].astype(np.int64), fy[i].astype(np.int64)
            ax, ay = fx[i] - ix, fy[i] - iy
            k = iy * n + ix
            ax, ay = ax[:, None], ay[:, None]
            top = values[k] * (1 - ax) + values[k + 1] * ax
            bottom = values[k + n] * (1 - ax) + values[k + n + 1] * ax
            out = top * (1 - ay) + bottom * ay
            h[i] = out[:, 0]
            grad[i] = out[:, 1:]
        o = np.flatnonzero(~inside)
        if len(o):
            ho, go = self.analytic(xy[o])
            h[o] = ho
            grad[o] = go
        return h, grad

    @staticmethod
    def random(rng: np.random.Generator, *, amplitude_m: float, extent_m: float,
               bumps: int) -> 'HeightField':
        k = 6
        wavelengths = rng.uniform(0.7, 4.0, k)
        angles = rng.uniform(0, math.pi, k)
        vectors = np.stack([np.cos(angles), np.sin(angles)], 1) * (2 * math.pi / wavelengths)[:, None]
        amps = rng.uniform(0.3, 1.0, k)
        amps *= amplitude_m / amps.sum()
        return HeightField(wave_vectors=vectors, wave_amplitudes_m=amps,
                           wave_phases=rng.uniform(0, 2 * math.pi, k),
                           bump_centres=rng.uniform(-extent_m, extent_m, (bumps, 2)),
                           bump_heights_m=rng.uniform(-0.03, 0.05, bumps),
                           bump_radii_m=rng.uniform(0.08, 0.25, bumps), extent_m=extent_m)


@dataclass(frozen=True)
class FloorDecal:
    """A rectangle of another material on the floor (a rug, a path): still walkable floor."""

    centre_xy: tuple[float, float]
    half_size_xy: tuple[float, float]
    yaw_rad: float
    material: Material


@dataclass(frozen=True)
class Box:
    """A box turned by yaw_rad about z. kind names its role ('wall', 'door_panel', ...)."""

    centre: tuple[float, float, float]
    half_size: tuple[float, float, float]
    yaw_rad: float
    material: Material
    kind: str = 'solid'

    @property
    def z_min(self) -> float:
        return self.centre[2] - self.half_size[2]

    def bounding_sphere(self) -> tuple[np.ndarray, float]:
        return np.asarray(self.centre, float), float(np.linalg.norm(self.half_size))


@dataclass(frozen=True)
class Cylinder:
    """A vertical cylinder from z0 to z1 (posts, bins, legs, people)."""

    centre_xy: tuple[float, float]
    radius_m: float
    z0: float
    z1: float
    material: Material
    kind: str = 'solid'

    @property
    def z_min(self) -> float:
        return self.z0

    def bounding_sphere(self) -> tuple[np.ndarray, float]:
        c = np.array([self.centre_xy[0], self.centre_xy[1], 0.5 * (self.z0 + self.z1)])
        return c, math.hypot(self.radius_m, 0.5 * (self.z1 - self.z0))


Solid = Box | Cylinder


@dataclass(frozen=True)
class Light:
    """'point' (position, falloff) or 'directional' (direction the light travels)."""

    kind: str
    colour_bgr: tuple[float, float, float]
    intensity: float
    position: tuple[float, float, float] = (0.0, 0.0, 2.5)
    direction: tuple[float, float, float] = (0.0, 0.0, -1.0)
    falloff_m: float = 2.5        # point light: I / (1 + (d / falloff_m)^2)
    shadows: bool = True


@dataclass(frozen=True)
class Door:
    """A door for the ground truth: opening centre on the floor, normal yaw, size, state."""

    centre_xy: tuple[float, float]
    normal_yaw_rad: float         # direction through the door (either way; truth orients it)
    width_m: float
    height_m: float
    thickness_m: float
    state: str                    # 'closed' or 'open'


@dataclass(frozen=True)
class DarkRegion:
    """A room with its lights off: all light on points above this floor-plan rectangle is scaled."""

    x0: float
    y0: float
    x1: float
    y1: float
    factor: float


@dataclass(frozen=True)
class Lighting:
    ambient_bgr: tuple[float, float, float]
    lights: tuple[Light, ...]
    exposure: float = 1.0
    noise_sigma: float = 2.0      # 8-bit units at the sensor
    sky_bgr: tuple[float, float, float] = (0.0, 0.0, 0.0)   # 0 = indoors, no sky in view
    dark_regions: tuple[DarkRegion, ...] = ()

    def region_factor(self, points: np.ndarray) -> np.ndarray:
        """Light scale per point (N, 3): 1 except inside dark regions."""
        f = np.ones(len(points), np.float32)
        for r in self.dark_regions:
            inside = ((points[:, 0] >= r.x0) & (points[:, 0] <= r.x1)
                      & (points[:, 1] >= r.y0) & (points[:, 1] <= r.y1))
            f[inside] *= np.float32(r.factor)
        return f


@dataclass(frozen=True)
class Scene:
    name: str
    floor_material: Material
    solids: tuple[Solid, ...]
    lighting: Lighting
    doors: tuple[Door, ...] = ()
    decals: tuple[FloorDecal, ...] = ()
    height_field: HeightField | None = None
    outdoor: bool = False
    max_distance_m: float = 60.0  # floor and sky beyond this are not rendered
    depth_speckle: float = 0.003  # share of random structured-light dropouts
    ground_steps: GroundSteps | None = None   # the ground steps down beyond an edge (ground_steps.py)
    depth_reach_m: float = 0.0    # depth returns up to this are kept past the rig's max_range (0: cut there)

    def blocking_solids(self) -> tuple[Solid, ...]:
        """Solids low enough to block a walker: their footprints are not walkable floor."""
        return tuple(s for s in self.solids if s.z_min < BLOCKING_BELOW_M and s.kind != 'wearer')

    def with_solids(self, extra: tuple[Solid, ...]) -> 'Scene':
        from dataclasses import replace
        return replace(self, solids=self.solids + tuple(extra))


# ---------------------------------------------------------------------------- builders

def _unit(yaw_rad: float) -> np.ndarray:
    return np.array([math.cos(yaw_rad), math.sin(yaw_rad)])


@dataclass(frozen=True)
class Opening:
    """A hole in a wall: from `start_m` along the wall, width, from sill z to top z."""

    start_m: float
    width_m: float
    sill_m: float
    top_m: float


def wall_with_openings(start_xy: tuple[float, float], end_xy: tuple[float, float], *,
                       material: Material, height_m: float, thickness_m: float = 0.12,
                       openings: tuple[Opening, ...] = ()) -> list[Box]:
    """A straight wall (its face centred on the start-end line) cut into boxes around openings."""
    a, b = np.asarray(start_xy, float), np.asarray(end_xy, float)
    length = float(np.linalg.norm(b - a))
    yaw = math.atan2(*(b - a)[::-1])
    direction = (b - a) / length
    boxes: list[Box] = []

    def piece(s0: float, s1: float, z0: float, z1: float) -> None:
        if s1 - s0 < 1e-3 or z1 - z0 < 1e-3:
            return
        mid = a + direction * 0.5 * (s0 + s1)
        boxes.append(Box((mid[0], mid[1], 0.5 * (z0 + z1)),
                         (0.5 * (s1 - s0), 0.5 * thickness_m, 0.5 * (z1 - z0)), yaw, material, 'wall'))

    cursor = 0.0
    for o in sorted(openings, key=lambda o: o.start_m):
        piece(cursor, o.start_m, 0.0, height_m)
        piece(o.start_m, o.start_m + o.width_m, 0.0, o.sill_m)
        piece(o.start_m, o.start_m + o.width_m, o.top_m, height_m)
        cursor = o.start_m + o.width_m
    piece(cursor, length, 0.0, height_m)
    return boxes


def wall_point(start_xy, end_xy, along_m: float) -> tuple[np.ndarray, float]:
    """The point along_m from start on a wall line and the wall's yaw."""
    a, b = np.asarray(start_xy, float), np.asarray(end_xy, float)
    d = (b - a) / np.linalg.norm(b - a)
    return a + d * along_m, math.atan2(d[1], d[0])


def add_door(start_xy, end_xy, *, along_m: float, width_m: float, height_m: float,
             state: str, panel: Material, frame: Material, wall_thickness_m: float = 0.12,
             leaf_open_deg: float = 80.0, handle: Material | None = None,
             room_side: float = 1.0) -> tuple[Opening, list[Box], Door]:
    """A door in a wall: the opening to cut, the frame, the panel (closed or swung) and its truth.

    room_side (+1/-1) says on which side of the wall (left of start->end is +1) an open leaf
    swings.
    """
    centre, yaw = wall_point(start_xy, end_xy, along_m + 0.5 * width_m)
    along = _unit(yaw)
    normal = np.array([-along[1], along[0]])
    trim_m, trim_depth_m = 0.06, 0.015
    half_depth = 0.5 * wall_thickness_m + trim_depth_m
    boxes: list[Box] = []
    for side in (-1, 1):   # jamb trims on both faces
        p = centre + along * side * (0.5 * width_m + 0.5 * trim_m)
        boxes.append(Box((p[0], p[1], 0.5 * (height_m + trim_m)),
                         (0.5 * trim_m, half_depth, 0.5 * (height_m + trim_m)), yaw, frame, 'door_frame'))
    boxes.append(Box((centre[0], centre[1], height_m + 0.5 * trim_m),
                     (0.5 * width_m, half_depth, 0.5 * trim_m), yaw, frame, 'door_frame'))
    panel_t = 0.04
    if state == 'closed':
        boxes.append(Box((centre[0], centre[1], 0.5 * height_m - 0.005),
                         (0.5 * width_m - 0.005, 0.5 * panel_t, 0.5 * height_m - 0.005),
                         yaw, panel, 'door_panel'))
        if handle is not None:
            for s in (-1, 1):
                p = centre + along * (0.5 * width_m - 0.09) + normal * s * (0.5 * panel_t + 0.03)
                boxes.append(Box((p[0], p[1], 1.02), (0.06, 0.012, 0.012), yaw, handle, 'door_handle'))
    else:
        # The leaf turns about the hinge at the opening's start, into the room_side half-space.
        hinge = centre - along * 0.5 * width_m
        leaf_yaw = yaw + room_side * math.radians(leaf_open_deg)
        leaf_dir = _unit(leaf_yaw)
        mid = hinge + leaf_dir * 0.5 * width_m + normal * room_side * (0.5 * wall_thickness_m)
        boxes.append(Box((mid[0], mid[1], 0.5 * height_m), (0.5 * width_m - 0.01, 0.5 * panel_t,
                                                             0.5 * height_m - 0.01),
                         leaf_yaw, panel, 'door_leaf'))
    opening = Opening(along_m, width_m, 0.0, height_m)
    door = Door((float(centre[0]), float(centre[1])), math.atan2(normal[1], normal[0]),
                width_m, height_m, wall_thickness_m, state)
    return opening, boxes, door


def add_window(start_xy, end_xy, *, along_m: float, width_m: float, sill_m: float,
               top_m: float, frame: Material, pane: Material,
               wall_thickness_m: float = 0.12) -> tuple[Opening, list[Box]]:
    """A window: the opening, a sill board and a bright pane set in the outer half of the wall."""
    centre, yaw = wall_point(start_xy, end_xy, along_m + 0.5 * width_m)
    along = _unit(yaw)
    normal = np.array([-along[1], along[0]])
    boxes = [Box((centre[0], centre[1], sill_m + 0.015), (0.5 * width_m + 0.05,
                                                          0.5 * wall_thickness_m + 0.04, 0.015),
                 yaw, frame, 'window_sill')]
    pane_c = centre - normal * 0.3 * wall_thickness_m
    boxes.append(Box((pane_c[0], pane_c[1], 0.5 * (sill_m + top_m)),
                     (0.5 * width_m, 0.01, 0.5 * (top_m - sill_m)), yaw, pane, 'window_pane'))
    mid_bar = Box((pane_c[0], pane_c[1], 0.5 * (sill_m + top_m)),
                  (0.025, 0.03, 0.5 * (top_m - sill_m)), yaw, frame, 'window_frame')
    return Opening(along_m, width_m, sill_m, top_m), boxes + [mid_bar]


def on_wall(start_xy, end_xy, *, along_m: float, width_m: float, z0: float, z1: float,
            depth_m: float, material: Material, kind: str, side: float = 1.0,
            wall_thickness_m: float = 0.12) -> Box:
    """A box against a wall face (side +1 = left of start->end): pictures, patches, wardrobes."""
    centre, yaw = wall_point(start_xy, end_xy, along_m + 0.5 * width_m)
    along = _unit(yaw)
    normal = np.array([-along[1], along[0]]) * side
    c = centre + normal * (0.5 * wall_thickness_m + 0.5 * depth_m)
    return Box((c[0], c[1], 0.5 * (z0 + z1)), (0.5 * width_m, 0.5 * depth_m, 0.5 * (z1 - z0)),
               yaw, material, kind)


def add_table(centre_xy, *, size_xy: tuple[float, float], yaw_rad: float, height_m: float,
              top: Material, legs: Material, leg_m: float = 0.035) -> list[Box]:
    """A table: a 3 cm top on four thin legs; the floor under the top is not walkable."""
    c = np.asarray(centre_xy, float)
    along, across = _unit(yaw_rad), _unit(yaw_rad + math.pi / 2)
    boxes = [Box((c[0], c[1], height_m - 0.015), (0.5 * size_xy[0], 0.5 * size_xy[1], 0.015),
                 yaw_rad, top, 'table_top')]
    for sx in (-1, 1):
        for sy in (-1, 1):
            p = c + along * sx * (0.5 * size_xy[0] - 0.06) + across * sy * (0.5 * size_xy[1] - 0.06)
            boxes.append(Box((p[0], p[1], 0.5 * (height_m - 0.03)),
                             (0.5 * leg_m, 0.5 * leg_m, 0.5 * (height_m - 0.03)), yaw_rad, legs, 'table_leg'))
    return boxes


def add_chair(centre_xy, *, yaw_rad: float, seat: Material, legs: Material) -> list[Box]:
    """A chair: seat at 0.45 m, thin legs and a back rest on the -x side (in its own yaw)."""
    c = np.asarray(centre_xy, float)
    along, across = _unit(yaw_rad), _unit(yaw_rad + math.pi / 2)
    boxes = [Box((c[0], c[1], 0.45), (0.22, 0.22, 0.02), yaw_rad, seat, 'chair')]
    for sx in (-1, 1):
        for sy in (-1, 1):
            p = c + along * sx * 0.19 + across * sy * 0.19
            boxes.append(Box((p[0], p[1], 0.215), (0.015, 0.015, 0.215), yaw_rad, legs, 'chair_leg'))
    b = c - along * 0.205
    boxes.append(Box((b[0], b[1], 0.7), (0.02, 0.21, 0.23), yaw_rad, seat, 'chair'))
    for sy in (-1, 1):
        p = b + across * sy * 0.19
        boxes.append(Box((p[0], p[1], 0.68), (0.015, 0.015, 0.22), yaw_rad, legs, 'chair_leg'))
    return boxes


def add_person(centre_xy, *, height_m: float, clothes: Material, trousers: Material,
               skin: Material, yaw_rad: float = 0.0) -> list[Cylinder]:
    """A standing person as cylinders: two legs, torso, head."""
    c = np.asarray(centre_xy, float)
    across = _unit(yaw_rad + math.pi / 2)
    hip = 0.47 * height_m
    out: list[Cylinder] = []
    for s in (-1, 1):
        p = c + across * s * 0.1
        out.append(Cylinder((p[0], p[1]), 0.075, 0.0, hip, trousers, 'person'))
    out.append(Cylinder((c[0], c[1]), 0.19, hip, 0.82 * height_m, clothes, 'person'))
    out.append(Cylinder((c[0], c[1]), 0.1, 0.84 * height_m, height_m, skin, 'person'))
    return out
