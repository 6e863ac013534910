# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The rig file (rig.yaml).

Intrinsics of both cameras, the extrinsics between them, how it is worn.

Loading validates every key of the interface contract; an error names the key, the value
and the file, e.g. ``fisheye.fx must be a positive number, got -3 (bags/indoor1/rig.yaml)``.
"""
from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field
from dataclasses import replace
import math
from pathlib import Path
from typing import Any

from guidance_nodes.errors import RigError
import numpy as np
import yaml

FISHEYE_MODELS = ('equidistant', 'ocam', 'ds', 'omni')


@dataclass(frozen=True)
class DepthIntrinsics:
    """Pinhole depth camera; depth_scale is metres per unit of a 16UC1 image."""

    frame_id: str
    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    depth_scale: float
    min_range: float
    max_range: float


@dataclass(frozen=True)
class FisheyeIntrinsics:
    """
    Fisheye camera.

    Equidistant (fx..k), ocam (ocam_file, resolved to an absolute path), ds (double sphere: fx..cy,
    xi, alpha) or omni (unified / Mei: fx..cy, xi, radtan).
    """

    frame_id: str
    width: int
    height: int
    fov_deg: float
    model: str
    fx: float = 0.0
    fy: float = 0.0
    cx: float = 0.0
    cy: float = 0.0
    k: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    ocam_file: Path | None = None
    xi: float = 0.0                  # ds and omni
    alpha: float = 0.0               # ds
    radtan: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)   # omni: k1, k2, p1, p2


@dataclass(frozen=True)
class Mount:
    """How the rig is worn (the rig file's optional mount section): the floor stage's prior."""

    height_m: float          # depth camera's optical centre above the floor
    pitch_deg: float         # depth optical axis below the horizontal (positive: looking down)
    roll_deg: float = 0.0    # about the depth optical axis


@dataclass(frozen=True)
class Rig:
    depth: DepthIntrinsics
    fisheye: FisheyeIntrinsics
    R: np.ndarray = field(repr=False)   # depth -> fisheye rotation, 3x3
    t: np.ndarray = field(repr=False)   # depth -> fisheye translation, metres
    source: Path | None = None
    mount: Mount | None = None          # how it is worn, when the file says

    @property
    def T_fisheye_depth(self) -> np.ndarray:
        """4x4 transform with p_fisheye = T @ p_depth (homogeneous)."""
        T = np.eye(4)
        T[:3, :3] = self.R
        T[:3, 3] = self.t
        return T


class _Validator:
    """Read typed values out of the YAML mapping, naming key, value and file on error."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, key: str, what: str, value: Any) -> RigError:
        return RigError(f'{key} {what}, got {value!r} ({self.source})')

    def section(self, data: Any, key: str) -> dict:
        value = data.get(key) if isinstance(data, dict) else None
        if not isinstance(value, dict):
            raise self.fail(key, 'must be a mapping', value)
        return value

    def number(self, data: dict, section: str, key: str, *, positive: bool = False,
               default: float | None = None) -> float:
        name = f'{section}.{key}'
        if key not in data:
            if default is not None:
                return default
            raise RigError(f'{name} is missing ({self.source})')
        value = data[key]
        if isinstance(value, bool) or not isinstance(value, (int,
                                                             float)) or not math.isfinite(value):
            raise self.fail(name, 'must be a positive number' if positive else 'must be a number',
                            value)
        if positive and value <= 0:
            raise self.fail(name, 'must be a positive number', value)
        return float(value)

    def integer(self, data: dict, section: str, key: str) -> int:
        name = f'{section}.{key}'
        value = data.get(key)
        if isinstance(value, bool) or not isinstance(value, int) or value <= 0:
            raise self.fail(name, 'must be a positive integer', value)
        return value

    def text(self, data: dict, section: str, key: str, default: str) -> str:
        value = data.get(key, default)
        if not isinstance(value, str) or not value:
            raise self.fail(f'{section}.{key}', 'must be a non-empty string', value)
        return value

    def four_numbers(self, data: dict, section: str, key: str,
                     names: str) -> tuple[float, float, float, float]:
        value = data.get(key, [0.0, 0.0, 0.0, 0.0])
        numbers = isinstance(value, list) and all(
            isinstance(x, (int, float)) and not isinstance(x, bool)
            and math.isfinite(x) for x in value)
        if not numbers or len(value) != 4:
            raise self.fail(f'{section}.{key}', f'must be a list of 4 numbers ({names})', value)
        return tuple(float(x) for x in value)

    def matrix(self, data: dict, key: str, shape: tuple[int, ...]) -> np.ndarray:
        name = f'extrinsics.{key}'
        if key not in data:
            raise RigError(f'{name} is missing ({self.source})')
        try:
            value = np.array(data[key], dtype=float)
        except (TypeError, ValueError):
            raise self.fail(name, f'must be numbers of shape {shape}', data[key]) from None
        if value.shape != shape or not np.all(np.isfinite(value)):
            raise self.fail(name, f'must be finite numbers of shape {shape}', data[key])
        return value


def _depth(v: _Validator, data: dict) -> DepthIntrinsics:
    s = 'depth'
    depth = DepthIntrinsics(
        frame_id=v.text(data, s, 'frame_id', 'camera_depth_optical_frame'),
        width=v.integer(data, s, 'width'), height=v.integer(data, s, 'height'),
        fx=v.number(data, s, 'fx', positive=True), fy=v.number(data, s, 'fy', positive=True),
        cx=v.number(data, s, 'cx'), cy=v.number(data, s, 'cy'),
        depth_scale=v.number(data, s, 'depth_scale', positive=True, default=0.001),
        min_range=v.number(data, s, 'min_range', positive=True, default=0.5),
        max_range=v.number(data, s, 'max_range', positive=True, default=4.0))
    if depth.max_range <= depth.min_range:
        raise v.fail('depth.max_range', f'must be larger than depth.min_range ({depth.min_range})',
                     depth.max_range)
    return depth


def _fisheye(v: _Validator, data: dict, base_dir: Path) -> FisheyeIntrinsics:
    s = 'fisheye'
    model = data.get('model', 'equidistant')
    if model not in FISHEYE_MODELS:
        raise v.fail('fisheye.model', f'must be one of {", ".join(FISHEYE_MODELS)}', model)
    fov_deg = v.number(data, s, 'fov_deg', positive=True)
    if fov_deg >= 360:
        raise v.fail('fisheye.fov_deg', 'must be below 360', fov_deg)
    common = {'frame_id': v.text(data, s, 'frame_id', 'fisheye_optical_frame'),
              'width': v.integer(data, s, 'width'), 'height': v.integer(data, s, 'height'),
              'fov_deg': fov_deg, 'model': model}
    if model == 'ocam':
        name = v.text(data, s, 'ocam_file', '')
        path = (base_dir / name).resolve()
        if not path.is_file():
            raise v.fail('fisheye.ocam_file', f'must name an existing file (looked for {path})',
                         name)
        return FisheyeIntrinsics(**common, ocam_file=path)
    common.update(fx=v.number(data, s, 'fx', positive=True),
                  fy=v.number(data, s, 'fy', positive=True),
                  cx=v.number(data, s, 'cx'), cy=v.number(data, s, 'cy'))
    if model == 'ds':
        xi = v.number(data, s, 'xi')
        alpha = v.number(data, s, 'alpha')
        if not -1.0 <= xi <= 1.0:
            raise v.fail('fisheye.xi', 'must be between -1 and 1 (double sphere)', xi)
        if not 0.0 <= alpha < 1.0:
            raise v.fail('fisheye.alpha', 'must be in [0, 1) (double sphere)', alpha)
        return FisheyeIntrinsics(**common, xi=xi, alpha=alpha)
    if model == 'omni':
        xi = v.number(data, s, 'xi')
        if xi < 0:
            raise v.fail('fisheye.xi', 'must be 0 or more (unified model)', xi)
        radtan = v.four_numbers(data, s, 'radtan', 'k1, k2, p1, p2')
        return FisheyeIntrinsics(**common, xi=xi, radtan=radtan)
    return FisheyeIntrinsics(**common, k=v.four_numbers(data, s, 'k', 'k1..k4'))


def _extrinsics(v: _Validator, data: dict) -> tuple[np.ndarray, np.ndarray]:
    R = v.matrix(data, 'R', (3, 3))
    t = v.matrix(data, 't', (3,))
    if not np.allclose(R @ R.T, np.eye(3), atol=1e-4) or np.linalg.det(R) < 0:
        raise v.fail('extrinsics.R', 'must be a rotation (orthonormal, det +1)', R.tolist())
    # Re-orthonormalise so that a rounded matrix in the file stays a proper rotation.
    u, _s, vt = np.linalg.svd(R)
    return u @ vt, t


def _mount(v: _Validator, data: Any) -> Mount | None:
    """Read the optional mount section: height 0.2-3 m, pitch -90..90 deg, roll -180..180 deg."""
    if data is None:
        return None
    if not isinstance(data, dict):
        raise v.fail('mount', 'must be a mapping with height_m, pitch_deg and roll_deg', data)
    height = v.number(data, 'mount', 'height_m', positive=True)
    if not 0.2 <= height <= 3.0:
        raise v.fail('mount.height_m', 'must be between 0.2 and 3.0 (metres above the floor)',
                     height)
    pitch = v.number(data, 'mount', 'pitch_deg')
    if not -90.0 <= pitch <= 90.0:
        raise v.fail('mount.pitch_deg',
                     'must be between -90 and 90 (degrees below the horizontal)', pitch)
    roll = v.number(data, 'mount', 'roll_deg', default=0.0)
    if not -180.0 <= roll <= 180.0:
        raise v.fail('mount.roll_deg', 'must be between -180 and 180 (degrees)', roll)
    return Mount(height_m=height, pitch_deg=pitch, roll_deg=roll)


def rig_from_dict(data: Any, *, source: str = '<dict>', base_dir: Path | None = None) -> Rig:
    """Validate a parsed rig mapping; base_dir resolves a relative ocam_file."""
    v = _Validator(source)
    if not isinstance(data, dict):
        raise RigError(f'the rig file must be a mapping with depth, fisheye and extrinsics, '
                       f'got {type(data).__name__} ({source})')
    depth = _depth(v, v.section(data, 'depth'))
    fisheye = _fisheye(v, v.section(data, 'fisheye'), base_dir or Path.cwd())
    R, t = _extrinsics(v, v.section(data, 'extrinsics'))
    return Rig(depth=depth, fisheye=fisheye, R=R, t=t, mount=_mount(v, data.get('mount')),
               source=Path(source) if source != '<dict>' else None)


def load_rig(path: str | Path) -> Rig:
    """Read and validate a rig.yaml; raises RigError naming the key, value and file."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as err:
        raise RigError(f'cannot read the rig file {path}: {err.strerror or err}') from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise RigError(f'the rig file is not valid YAML ({path}): {err}') from None
    return rig_from_dict(data, source=str(path), base_dir=path.parent)


def rig_to_dict(rig: Rig, *, ocam_file_name: str | None = None) -> dict:
    """Return the rig as the contract's YAML mapping (ocam_file as ocam_file_name or its name)."""
    d, f = rig.depth, rig.fisheye
    fisheye: dict[str, Any] = {'frame_id': f.frame_id, 'width': f.width, 'height': f.height,
                               'fov_deg': f.fov_deg, 'model': f.model}
    if f.model == 'ocam':
        fisheye['ocam_file'] = ocam_file_name or (f.ocam_file.name if f.ocam_file else '')
    else:
        fisheye.update(fx=f.fx, fy=f.fy, cx=f.cx, cy=f.cy)
        fisheye.update({'equidistant': {'k': list(f.k)}, 'ds': {'xi': f.xi, 'alpha': f.alpha},
                        'omni': {'xi': f.xi, 'radtan': list(f.radtan)}}[f.model])
    out = {
        'depth': {'frame_id': d.frame_id, 'width': d.width, 'height': d.height, 'fx': d.fx,
                  'fy': d.fy, 'cx': d.cx, 'cy': d.cy, 'depth_scale': d.depth_scale,
                  'min_range': d.min_range, 'max_range': d.max_range},
        'fisheye': fisheye,
        'extrinsics': {'R': [[float(x) for x in row] for row in rig.R],
                       't': [float(x) for x in rig.t]},
    }
    if rig.mount is not None:
        m = rig.mount
        out['mount'] = {'height_m': float(m.height_m), 'pitch_deg': float(m.pitch_deg),
                        'roll_deg': float(m.roll_deg)}
    return out


def save_rig(rig: Rig, path: str | Path, *, exclusive: bool = False) -> Path:
    """
    Write rig.yaml; an ocam calibration file is copied next to it so the folder stands alone.

    exclusive: never write over an existing file (RigError instead, before anything is written);
    an ocam file already there with the same bytes is used as it is.
    """
    path = Path(path)
    if exclusive and path.exists():
        raise RigError(f'{path} exists already; not writing over it')
    name, copy = None, None
    if rig.fisheye.model == 'ocam' and rig.fisheye.ocam_file is not None:
        name = rig.fisheye.ocam_file.name
        target = path.parent / name
        if target.resolve() != rig.fisheye.ocam_file.resolve():
            data = rig.fisheye.ocam_file.read_bytes()
            if not (exclusive and target.exists()):
                copy = (target, data)
            elif target.read_bytes() != data:
                raise RigError(
                    f'{target} exists already with another calibration; not writing over it'
                )
    text = yaml.safe_dump(rig_to_dict(rig, ocam_file_name=name), sort_keys=False)
    if copy is not None:
        copy[0].write_bytes(copy[1])
    with open(path, 'x' if exclusive else 'w') as handle:
        handle.write(text)
    return path


def with_extrinsics(rig: Rig, R: np.ndarray, t: np.ndarray) -> Rig:
    return replace(rig, R=np.asarray(R, float), t=np.asarray(t, float))


def with_mount(rig: Rig, mount: Mount | None) -> Rig:
    return replace(rig, mount=mount)
