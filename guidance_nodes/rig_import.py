# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Rig files from calibrations made elsewhere.

Kalibr's camchain.yaml and Basalt's calibration.json.

    cameras = read_calibration(path)              # [CalibratedCamera], in the file's order
    rig = rig_from_calibration(cameras, base=load_rig('config/rig.yaml'), fisheye_index=1,
                               depth_index=0)

What maps onto the rig file (anything else is refused with the reason, never approximated):
- Kalibr ``pinhole`` + ``equidistant`` -> ``equidistant``; ``omni`` + ``radtan``/``none`` ->
  ``omni``; ``ds`` + ``none`` -> ``ds``; ``pinhole`` + ``radtan``/``none`` -> ``omni`` with xi = 0
  (the unified model is a pinhole there); as the depth camera only an undistorted ``pinhole``.
- Basalt ``ds`` -> ``ds``; ``kb4`` -> ``equidistant``; ``ucm`` (alpha) -> ``omni`` with xi = alpha
  / (1 - alpha) and focal lengths / (1 - alpha); ``pinhole``. Not: ``eucm``, ``fov`` (no such model
  in the rig file). Extrinsics: Kalibr's T_cn_cnm1 maps cam n-1 into cam n (p_n = T p_n-1);
  Basalt's T_imu_cam maps each camera into the IMU. A file with one camera gives the fisheye; the
  depth camera and the extrinsics then stay those of the base rig.
"""
from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field
import json
import math
from pathlib import Path
from typing import Any

from guidance_nodes.errors import RigError
from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.rig import DepthIntrinsics
from guidance_nodes.rig import FisheyeIntrinsics
from guidance_nodes.rig import Rig
from guidance_nodes.rig import rig_from_dict
from guidance_nodes.rig import rig_to_dict
from msg_adapters import quaternion_to_rotation
import numpy as np
import yaml


class CalibrationImportError(RigError):
    """A calibration file cannot be read, or says something the rig file cannot represent."""


@dataclass(frozen=True)
class CalibratedCamera:
    """One camera of a calibration file, in the rig file's terms (model '' = not representable)."""

    name: str
    width: int
    height: int
    model: str                          # 'pinhole', 'equidistant', 'ds', 'omni' or ''
    params: dict = field(default_factory=dict)   # fx fy cx cy and k / xi alpha / xi radtan
    # why `model` is '' (what the file says that we cannot take)
    refused: str = ''
    T_cam_ref: np.ndarray | None = field(default=None, repr=False)   # p_cam = T p_ref, 4x4


def _fail(path: Path, what: str) -> CalibrationImportError:
    return CalibrationImportError(f'{path}: {what}')


def _numbers(path: Path, where: str, value: Any, count: int) -> list[float]:
    if (not isinstance(value, list) or len(value) != count
            or not all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
                       for x in value)):
        raise _fail(path, f'{where} must be a list of {count} numbers, got {value!r}')
    return [float(x) for x in value]


def _kalibr_model(model: str, distortion: str, intr: list[float],
                  coeffs: list[float]) -> tuple[str, dict, str]:
    """(rig model, params, refusal) of one Kalibr camera."""
    undistorted = distortion == 'none' or not any(coeffs)
    if model == 'pinhole':
        fx, fy, cx, cy = intr
        base = {'fx': fx, 'fy': fy, 'cx': cx, 'cy': cy}
        if distortion == 'equidistant':
            return 'equidistant', dict(base, k=coeffs), ''
        if distortion in ('radtan', 'none'):
            return ('pinhole' if undistorted else 'omni'), dict(base, xi=0.0, radtan=coeffs
                                                                or [0.0] * 4), ''
    elif model == 'omni' and distortion in ('radtan', 'none'):
        xi, fx, fy, cx, cy = intr
        return 'omni', {'fx': fx, 'fy': fy, 'cx': cx, 'cy': cy, 'xi': xi,
                        'radtan': coeffs or [0.0] * 4}, ''
    elif model == 'ds' and undistorted:
        xi, alpha, fx, fy, cx, cy = intr
        return 'ds', {'fx': fx, 'fy': fy, 'cx': cx, 'cy': cy, 'xi': xi, 'alpha': alpha}, ''
    return (
        '',
        {},
        (
            f'camera_model {model} with distortion_model {distortion} has no model in the rig file'
            ' (it takes pinhole-equidistant, pinhole-radtan, omni-radtan, omni-none, ds-none)'),
    )


_KALIBR_INTRINSICS = {'pinhole': 4, 'omni': 5, 'ds': 6, 'eucm': 6}
_KALIBR_DISTORTION = {'none': 0, 'radtan': 4, 'equidistant': 4, 'fov': 1}


def read_kalibr_camchain(path: Path) -> list[CalibratedCamera]:
    """Read the cameras of a Kalibr camchain.yaml (cam0, cam1, ...), chained into cam0's frame."""
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as err:
        raise _fail(path, f'cannot read it as YAML: {err}') from None
    names = sorted((k for k in (data or {}) if k.startswith('cam') and k[3:].isdigit()),
                   key=lambda k: int(k[3:]))
    if not names or names != [f'cam{i}' for i in range(len(names))]:
        raise _fail(path, f'a camchain has cam0, cam1, ... in order; found {list(data or {})}')
    cameras, T_prev = [], np.eye(4)
    for i, name in enumerate(names):
        cam = data[name]
        model, distortion = cam.get('camera_model'), cam.get('distortion_model', 'none')
        if model not in _KALIBR_INTRINSICS or distortion not in _KALIBR_DISTORTION:
            raise _fail(
                path, f'{name}: unknown camera_model {model!r} / distortion_model {distortion!r}'
            )
        intr = _numbers(path, f'{name}.intrinsics', cam.get('intrinsics'),
                        _KALIBR_INTRINSICS[model])
        coeffs = _numbers(path, f'{name}.distortion_coeffs', cam.get('distortion_coeffs', []),
                          _KALIBR_DISTORTION[distortion])
        width, height = (int(x) for x in _numbers(path, f'{name}.resolution',
                                                  cam.get('resolution'), 2))
        if i > 0:
            if 'T_cn_cnm1' not in cam:
                raise _fail(path, f'{name} has no T_cn_cnm1 (its pose relative to cam{i - 1})')
            T = np.array([_numbers(path, f'{name}.T_cn_cnm1', row, 4) for row in cam['T_cn_cnm1']])
            T_prev = _rigid(path, f'{name}.T_cn_cnm1', T) @ T_prev
        rig_model, params, refused = _kalibr_model(model, distortion, intr, coeffs)
        cameras.append(CalibratedCamera(name, width, height, rig_model, params, refused,
                                        T_prev.copy()))
    return cameras


def _rigid(path: Path, where: str, T: np.ndarray) -> np.ndarray:
    if T.shape != (4, 4) or not np.allclose(T[3], [0, 0, 0, 1]) \
            or not np.allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-4):
        raise _fail(path, f'{where} is not a rigid 4x4 transform')
    return T


def _basalt_model(camera_type: str, p: dict) -> tuple[str, dict, str]:
    base = {key: float(p[key]) for key in ('fx', 'fy', 'cx', 'cy')}
    if camera_type == 'ds':
        return 'ds', dict(base, xi=float(p['xi']), alpha=float(p['alpha'])), ''
    if camera_type == 'kb4':
        return 'equidistant', dict(base, k=[float(p[f'k{i}']) for i in range(1, 5)]), ''
    if camera_type == 'pinhole':
        return 'pinhole', base, ''
    if camera_type == 'ucm':   # f x / (alpha d + (1 - alpha) z) = f / (1 - alpha) x / (z + xi d)
        alpha = float(p['alpha'])
        scale = 1.0 / (1.0 - alpha)
        return 'omni', dict(base, fx=base['fx'] * scale, fy=base['fy'] * scale, xi=alpha * scale,
                            radtan=[0.0] * 4), ''
    return (
        '', {},
        f'camera_type {camera_type} has no model in the rig file (it takes ds, kb4, ucm, pinhole)',
    )


def read_basalt_calibration(path: Path) -> list[CalibratedCamera]:
    """Read the cameras of a Basalt calibration.json, each with its pose relative to the IMU."""
    try:
        data = json.loads(path.read_text())['value0']
        poses, intrinsics, sizes = data['T_imu_cam'], data['intrinsics'], data['resolution']
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise _fail(
            path,
            'not a Basalt calibration.json (value0 with T_imu_cam, intrinsics, resolution): '
            f'{err}',
        ) from None
    if not len(poses) == len(intrinsics) == len(sizes) or not poses:
        raise _fail(path, 'T_imu_cam, intrinsics and resolution must list the same cameras')
    cameras = []
    for i, (pose, intr, size) in enumerate(zip(poses, intrinsics, sizes)):
        try:
            q = np.array([pose[k] for k in ('qx', 'qy', 'qz', 'qw')], float)
            T_imu_cam = np.eye(4)
            T_imu_cam[:3, :3] = quaternion_to_rotation(q / np.linalg.norm(q))
            T_imu_cam[:3, 3] = [pose[k] for k in ('px', 'py', 'pz')]
            model, params, refused = _basalt_model(intr['camera_type'], intr['intrinsics'])
        except (KeyError, TypeError, ValueError) as err:
            raise _fail(path, f'camera {i}: missing or bad value {err}') from None
        width, height = (int(x) for x in _numbers(path, f'resolution[{i}]', size, 2))
        cameras.append(CalibratedCamera(f'cam{i}', width, height, model, params, refused,
                                        invert_transform(T_imu_cam)))
    return cameras


def read_calibration(path: str | Path) -> list[CalibratedCamera]:
    """Kalibr (.yaml / .yml) or Basalt (.json), by the file's name."""
    path = Path(path)
    if not path.is_file():
        raise CalibrationImportError(f'no calibration file {path}')
    if path.suffix.lower() == '.json':
        return read_basalt_calibration(path)
    if path.suffix.lower() in ('.yaml', '.yml'):
        return read_kalibr_camchain(path)
    raise _fail(path, 'expected a Kalibr camchain (.yaml) or a Basalt calibration (.json)')


def _pick(cameras: list[CalibratedCamera], index: int, role: str) -> CalibratedCamera:
    if not 0 <= index < len(cameras):
        raise CalibrationImportError(
            f'no camera {index} for the {role} (the file has {len(cameras)}: '
            f'{", ".join(c.name for c in cameras)})')
    camera = cameras[index]
    if not camera.model:
        raise CalibrationImportError(f'{camera.name} ({role}): {camera.refused}')
    return camera


def _fisheye_section(camera: CalibratedCamera, base: FisheyeIntrinsics) -> dict:
    params = dict(camera.params)
    model = camera.model
    if model == 'pinhole':   # the unified model with xi = 0 is the pinhole
        model, params = 'omni', dict(params, xi=0.0, radtan=[0.0] * 4)
    return dict(frame_id=base.frame_id, width=camera.width, height=camera.height, fov_deg=359.0,
                model=model, **params)


def _depth_section(camera: CalibratedCamera, base: DepthIntrinsics) -> dict:
    if camera.model != 'pinhole':
        raise CalibrationImportError(
            f'{camera.name} (depth camera): the rig file takes the depth camera as an undistorted'
            ' pinhole (Kalibr pinhole with distortion none or zeros, Basalt pinhole), this one is'
            f' {camera.model}')
    p = camera.params
    return {'frame_id': base.frame_id, 'width': camera.width, 'height': camera.height,
            'fx': p['fx'], 'fy': p['fy'], 'cx': p['cx'], 'cy': p['cy'],
            'depth_scale': base.depth_scale, 'min_range': base.min_range,
            'max_range': base.max_range}


def inscribed_fov_deg(fisheye: FisheyeIntrinsics) -> float:
    """
    Return the fisheye's field of view that fits the picture.

    Twice the angle off the axis at the nearest image edge through the principal point (the
    largest image circle wholly in the picture), or the model's own limit when that comes first.
    """
    from guidance_nodes.geometry.camera_models import fisheye_model
    model = fisheye_model(fisheye)
    cx, cy = fisheye.cx, fisheye.cy
    edges = np.array([[-0.5, cy], [fisheye.width - 0.5, cy], [cx, -0.5],
                      [cx, fisheye.height - 0.5]])
    inside = edges + np.sign([[cx, cy]] - edges) * 1e-6   # just inside the picture
    rays, valid = model.unproject(inside)
    if not valid.all():
        return 2 * math.degrees(model.max_angle_rad)
    return 2 * math.degrees(float(np.min(np.arctan2(np.hypot(rays[:, 0], rays[:, 1]),
                                                    rays[:, 2]))))


def rig_from_calibration(cameras: list[CalibratedCamera], *, base: Rig, fisheye_index: int
                         | None = None,
                         depth_index: int | None = None, fov_deg: float | None = None,
                         source: str = '<calibration>') -> tuple[Rig, list[str]]:
    """
    Return the rig (validated as rig.yaml is) and notes for the user.

    The notes say what came from the base rig, and the fov.
    """
    notes: list[str] = []
    if fisheye_index is None:
        fisheye_index = 1 if len(cameras) > 1 else 0
    if depth_index is None and len(cameras) > 1:
        depth_index = 0 if fisheye_index != 0 else 1
    if depth_index == fisheye_index:
        raise CalibrationImportError(
            f'the depth camera and the fisheye are both camera {depth_index}'
        )
    fisheye_cam = _pick(cameras, fisheye_index, 'fisheye')
    data = rig_to_dict(base)
    data.pop('fisheye')
    data['fisheye'] = _fisheye_section(fisheye_cam, base.fisheye)
    if depth_index is None:
        notes.append(
            f'{source} has one camera: the depth camera and the extrinsics are those of the'
            ' base rig')
    else:
        depth_cam = _pick(cameras, depth_index, 'depth camera')
        data['depth'] = _depth_section(depth_cam, base.depth)
        T = fisheye_cam.T_cam_ref @ invert_transform(depth_cam.T_cam_ref)   # p_fisheye = T p_depth
        data['extrinsics'] = {'R': T[:3, :3].tolist(), 't': T[:3, 3].tolist()}
    if fov_deg is None:
        fov_deg = math.floor(inscribed_fov_deg(rig_from_dict(data, source=source).fisheye)
                             * 10) / 10
        notes.append(
            f'fov_deg {fov_deg}: the largest image circle inside the picture (give --fov-deg for '
            "the lens's own field of view)")
    data['fisheye']['fov_deg'] = float(fov_deg)
    if base.mount is not None:
        notes.append('mount (how the rig is worn) is that of the base rig')
    return rig_from_dict(data, source=source), notes
