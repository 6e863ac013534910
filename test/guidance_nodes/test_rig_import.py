# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Rig files from Kalibr camchains and Basalt calibrations (guidance-rig import)."""
from __future__ import annotations

import math
from pathlib import Path
import subprocess
import sys

import cv2
from guidance_nodes import paths
from guidance_nodes.geometry.camera_models import EquidistantModel
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.sphere_models import DoubleSphereModel
from guidance_nodes.geometry.sphere_models import UnifiedModel
from guidance_nodes.rig import load_rig
from guidance_nodes.rig_cli import main as rig_main
from guidance_nodes.rig_import import CalibrationImportError
from guidance_nodes.rig_import import read_calibration
from guidance_nodes.rig_import import rig_from_calibration
import numpy as np
import pytest
import yaml

KOMATSU = Path(__file__).resolve().parents[1] / 'data' / 'real' / 'ds_outdoor_komatsu'
BASE = load_rig(paths.default_rig_file())


def _turn(deg: float, t: list[float]) -> list[list[float]]:
    a = math.radians(deg)
    return [[math.cos(a), 0.0, math.sin(a), t[0]], [0.0, 1.0, 0.0, t[1]],
            [-math.sin(a), 0.0, math.cos(a), t[2]], [0.0, 0.0, 0.0, 1.0]]


def _camchain(tmp_path: Path, **cams) -> Path:
    path = tmp_path / 'camchain.yaml'
    path.write_text(yaml.safe_dump(cams))
    return path


DEPTH_CAM = {'camera_model': 'pinhole', 'intrinsics': [570.3, 570.3, 319.5, 239.5],
             'distortion_model': 'radtan', 'distortion_coeffs': [0.0, 0.0, 0.0, 0.0],
             'resolution': [640, 480], 'rostopic': '/depth/image_raw'}
OMNI_CAM = {'camera_model': 'omni', 'intrinsics': [0.80065662, 833.006, 830.345, 373.850, 253.749],
            'distortion_model': 'radtan',
            'distortion_coeffs': [-0.33518750, 0.13211436, 0.00055967, 0.00057686],
            'resolution': [752, 480], 'T_cn_cnm1': _turn(10.0, [0.0, -0.06, 0.01])}


def test_basalt_double_sphere_on_a_real_calibration_and_image(tmp_path):
    cameras = read_calibration(KOMATSU / 'calibration.json')
    assert [c.model for c in cameras] == ['ds']
    rig, notes = rig_from_calibration(cameras, base=BASE, source='calibration.json')
    f = rig.fisheye
    assert (f.model, f.width, f.height) == ('ds', 640, 480)
    assert (f.fx, f.fy, f.cx, f.cy, f.xi, f.alpha) == pytest.approx(
        (122.5533262583915, 121.79271712838818, 318.86121757059797, 235.7432966284313,
         -0.02235598738719681, 0.562863934931952))
    assert any('one camera' in n for n in notes) and np.array_equal(rig.R, BASE.R)
    model = fisheye_model(f)
    assert isinstance(model, DoubleSphereModel)
    # The real picture: every pixel the lens lights is a valid ray, and its image circle (the
    # median radius of lit pixels, ~235 px) lies at the field of view the importer chose.
    grey = cv2.cvtColor(cv2.imread(str(KOMATSU / 'sample.jpg')), cv2.COLOR_BGR2GRAY)
    rays, valid = model.pixel_rays()
    lit = grey > 10
    assert (lit & ~valid).sum() < 0.001 * lit.sum()
    v, u = np.nonzero(lit)
    radius, azimuth = np.hypot(u - f.cx, v
                               - f.cy), np.degrees(np.arctan2(v - f.cy, u - f.cx)).astype(int)
    circle_px = np.median([radius[azimuth == a].max() for a in np.unique(azimuth)])
    ray, ok = model.unproject(np.array([[f.cx + circle_px, f.cy]]))
    assert ok[0] and math.degrees(math.acos(ray[0, 2])) == pytest.approx(f.fov_deg / 2, abs=3.0)
    assert 180 < f.fov_deg < 200


def test_kalibr_camchain_with_an_omni_fisheye(tmp_path):
    path = _camchain(tmp_path, cam0=DEPTH_CAM, cam1=OMNI_CAM)
    rig, _notes = rig_from_calibration(read_calibration(path), base=BASE, fov_deg=180)
    f = rig.fisheye
    assert (f.model, f.xi, f.radtan, f.fov_deg) == ('omni', 0.80065662,
                                                    tuple(OMNI_CAM['distortion_coeffs']), 180)
    assert (rig.depth.fx, rig.depth.width, rig.depth.depth_scale) == (570.3, 640,
                                                                      BASE.depth.depth_scale)
    np.testing.assert_allclose(rig.T_fisheye_depth, np.array(OMNI_CAM['T_cn_cnm1']), atol=1e-12)
    assert isinstance(fisheye_model(f), UnifiedModel)


def test_kalibr_chain_of_three_cameras_composes_the_extrinsics(tmp_path):
    middle = dict(DEPTH_CAM, T_cn_cnm1=_turn(20.0, [0.1, 0.0, 0.0]))
    fisheye = {'camera_model': 'ds', 'intrinsics': [-0.2, 0.57, 350.0, 350.0, 640.0, 480.0],
               'distortion_model': 'none', 'distortion_coeffs': [], 'resolution': [1280, 960],
               'T_cn_cnm1': _turn(-5.0, [0.0, 0.02, 0.0])}
    path = _camchain(tmp_path, cam0=DEPTH_CAM, cam1=middle, cam2=fisheye)
    rig, _notes = rig_from_calibration(read_calibration(path), base=BASE, fisheye_index=2,
                                       depth_index=0)
    expected = np.array(fisheye['T_cn_cnm1']) @ np.array(middle['T_cn_cnm1'])
    np.testing.assert_allclose(rig.T_fisheye_depth, expected, atol=1e-12)
    assert (rig.fisheye.model, rig.fisheye.xi, rig.fisheye.alpha) == ('ds', -0.2, 0.57)


def test_kalibr_pinhole_equidistant_becomes_the_equidistant_model(tmp_path):
    equi = {'camera_model': 'pinhole', 'intrinsics': [330.0, 331.0, 639.5, 479.5],
            'distortion_model': 'equidistant',
            'distortion_coeffs': [0.01, -0.002, 0.0003, -0.00001], 'resolution': [1280, 960],
            'T_cn_cnm1': _turn(0.0, [0.0, -0.06, 0.0])}
    rig, _notes = rig_from_calibration(
        read_calibration(_camchain(tmp_path, cam0=DEPTH_CAM, cam1=equi)), base=BASE, fov_deg=182)
    assert (rig.fisheye.model, rig.fisheye.k) == ('equidistant', (0.01, -0.002, 0.0003, -0.00001))
    assert isinstance(fisheye_model(rig.fisheye), EquidistantModel)


@pytest.mark.parametrize('cam1, depth_distortion, message', [
    (dict(OMNI_CAM, camera_model='eucm', intrinsics=[0.6, 1.1, 300.0, 300.0, 640.0, 480.0],
          distortion_model='none', distortion_coeffs=[]), None,
     'camera_model eucm with distortion_model none'),
    (dict(OMNI_CAM, distortion_model='equidistant'), None,
     'camera_model omni with distortion_model equidistant'),
    (OMNI_CAM, [0.1, -0.05, 0.0, 0.0], 'the depth camera as an undistorted pinhole'),
])
def test_what_the_rig_file_cannot_represent_is_refused_with_the_reason(
    tmp_path, cam1, depth_distortion, message
):
    depth = dict(DEPTH_CAM, distortion_coeffs=depth_distortion or DEPTH_CAM['distortion_coeffs'])
    with pytest.raises(CalibrationImportError, match=message):
        rig_from_calibration(read_calibration(_camchain(tmp_path, cam0=depth, cam1=cam1)),
                             base=BASE)


def test_basalt_two_cameras_and_the_unified_camera_type(tmp_path):
    import json
    data = json.loads((KOMATSU / 'calibration.json').read_text())
    value = data['value0']
    half = math.sqrt(0.5)   # depth camera turned 90 deg about the IMU's z, 5 cm to its side
    value['T_imu_cam'].insert(0, {'px': 0.05, 'py': 0.0, 'pz': 0.0,
                                  'qx': 0.0, 'qy': 0.0, 'qz': half, 'qw': half})
    value['intrinsics'].insert(0, {'camera_type': 'pinhole',
                                   'intrinsics': {'fx': 570.3, 'fy': 570.3,
                                                  'cx': 319.5, 'cy': 239.5}})
    value['resolution'].insert(0, [640, 480])
    value['intrinsics'][1] = {'camera_type': 'ucm',
                              'intrinsics': {'fx': 300.0, 'fy': 301.0, 'cx': 320.0, 'cy': 240.0,
                                             'alpha': 0.6}}
    path = tmp_path / 'calibration.json'
    path.write_text(json.dumps(data))
    rig, _notes = rig_from_calibration(read_calibration(path), base=BASE, fov_deg=200)
    # p_fisheye = T_imu_fisheye^-1 T_imu_depth p_depth; the fisheye is the IMU frame here.
    np.testing.assert_allclose(rig.R, [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-12)
    np.testing.assert_allclose(rig.t, [0.05, 0.0, 0.0], atol=1e-12)
    f = rig.fisheye
    assert (f.model, f.xi, f.fx) == ('omni', pytest.approx(1.5), pytest.approx(750.0))
    # Basalt's ucm projection, f x / (alpha d + (1 - alpha) z) + c, equals the converted model's.
    point = np.array([[0.3, -0.2, 0.5]])
    d = np.linalg.norm(point)
    basalt_u = 300.0 * 0.3 / (0.6 * d + 0.4 * 0.5) + 320.0
    assert fisheye_model(f).project(point)[0][0, 0] == pytest.approx(basalt_u, abs=1e-9)


def test_guidance_rig_import_writes_a_rig_file_and_never_overwrites(tmp_path, capsys):
    out = tmp_path / 'rig.yaml'
    assert rig_main(['import', str(KOMATSU / 'calibration.json'), '--out', str(out)]) == 0
    assert load_rig(out).fisheye.model == 'ds'
    assert 'fisheye ds 640x480' in capsys.readouterr().out
    assert rig_main(['import', str(KOMATSU / 'calibration.json'), '--out', str(out)]) == 1
    assert 'exists' in capsys.readouterr().err
    assert rig_main(['import', str(tmp_path / 'missing.json'), '--out',
                     str(tmp_path / 'x.yaml')]) == 1
    assert 'no calibration file' in capsys.readouterr().err


def test_guidance_rig_is_installed():
    exe = Path(sys.executable).parent / 'guidance-rig'
    result = subprocess.run([str(exe), 'import', '--help'], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0 and '--fov-deg' in result.stdout
