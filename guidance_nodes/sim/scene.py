# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Scenes of the rig simulator: primitives with materials in a world frame with z up.

A scene is a floor (the plane z = 0, optionally with a height field of a few cm), a list of
solids (oriented boxes that turn about z, vertical cylinders), lights, a sky and the doors
(kept apart for the ground truth; their panels, frames and openings are ordinary solids).
The builders that turn walls, doors and furniture into these solids are in ``room_parts``.
"""
from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field
import functools
import math

from guidance_nodes.sim.ground_steps import GroundSteps
import numpy as np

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
        """Return an upper bound of |height| everywhere (raster inside, waves alone outside)."""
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
        """
        Sample heights and gradients every RASTER_M over the bumps' area.

        Returns (x0, step, (3, n, n)).
        """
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
        """
        Heights (N,) and gradients (N, 2) at points (N, 2).

        Bilinear in the raster, analytic outside.
        """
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
        vectors = np.stack([np.cos(angles), np.sin(angles)],
                           1) * (2 * math.pi / wavelengths)[:, None]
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
    """
    A room with its lights off.

    All light on points above this floor-plan rectangle is scaled.
    """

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
    # the ground steps down beyond an edge (ground_steps.py)
    ground_steps: GroundSteps | None = None
    # depth returns up to this are kept past the rig's max_range (0: cut there)
    depth_reach_m: float = 0.0

    def blocking_solids(self) -> tuple[Solid, ...]:
        """Solids low enough to block a walker: their footprints are not walkable floor."""
        return tuple(s for s in self.solids if s.z_min < BLOCKING_BELOW_M and s.kind != 'wearer')

    def with_solids(self, extra: tuple[Solid, ...]) -> 'Scene':
        from dataclasses import replace
        return replace(self, solids=self.solids + tuple(extra))
