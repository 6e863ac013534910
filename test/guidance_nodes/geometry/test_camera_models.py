# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Camera models: exact round trips over the whole field of view, invalid outside it."""
from __future__ import annotations

import math

from guidance_nodes.errors import CalibrationError
from guidance_nodes.geometry.camera_models import depth_model
from guidance_nodes.geometry.camera_models import EquidistantModel
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.camera_models import ocam_cam2world
from guidance_nodes.geometry.camera_models import ocam_world2cam
from guidance_nodes.geometry.camera_models import OcamModel
from guidance_nodes.geometry.camera_models import PinholeModel
from guidance_nodes.geometry.camera_models import read_ocam_calib
from guidance_nodes.paths import default_rig_file
from guidance_nodes.paths import real_data
from guidance_nodes.paths import real_data_sets
from guidance_nodes.rig import load_rig
import numpy as np
import pytest

OCAM_FILES = [f for folder in real_data_sets() for f in sorted(folder.glob('calib_results*.txt'))]


def _rig_models():
    rig = load_rig(default_rig_file())
    return [depth_model(rig.depth), fisheye_model(rig.fisheye),
            EquidistantModel(width=1280, height=960, fx=330, fy=331, cx=640.2, cy=478.9,
                             k=(0.02, -0.01, 0.003, -0.0004), fov_deg=182)]


def _ocam_models():
    return [OcamModel(calib=read_ocam_calib(f), fov_deg=185) for f in OCAM_FILES]


def _round_trip_error(model) -> float:
    rays, valid = model.pixel_rays()
    uv = model.pixel_grid()[valid.ravel()]
    back, ok = model.project(rays.reshape(-1, 3)[valid.ravel()].astype(np.float64))
    assert ok.all(), 'a valid pixel ray projected as invalid'
    return float(np.max(np.abs(back - uv)))


@pytest.mark.parametrize('model', _rig_models(), ids=['pinhole', 'equidistant', 'equidistant-k'])
def test_round_trip_over_the_whole_field_of_view(model):
    assert _round_trip_error(model) < 0.01


@pytest.mark.skipif(not OCAM_FILES,
                    reason='no real OCamCalib files (test/data/real, shared/data/real)')
@pytest.mark.parametrize('path', OCAM_FILES, ids=[f.parent.name for f in OCAM_FILES])
def test_ocam_round_trip_on_real_calibrations(path):
    model = OcamModel(calib=read_ocam_calib(path), fov_deg=185)
    assert _round_trip_error(model) < 0.01


def test_equidistant_reaches_beyond_90_degrees():
    model = _rig_models()[1]
    off_axis = math.radians(90.5)
    # slightly behind the lens plane
    ray = np.array([[math.sin(off_axis), 0.0, math.cos(off_axis)]])
    uv, valid = model.project(ray)
    assert valid[0] and uv[0, 0] == pytest.approx(639.5 + 330 * off_axis)
    rays, valid = model.unproject(uv)
    assert valid[0] and rays[0, 2] < 0


@pytest.mark.parametrize('model', _rig_models() + _ocam_models())
def test_behind_and_outside_the_field_of_view_is_invalid(model):
    behind = np.array([[0.0, 0.0, -1.0], [0.01, 0.0, -1.0], [0.0, 0.0, 0.0]])
    uv, valid = model.project(behind)
    assert not valid.any() and np.isnan(uv).all()
    outside_image = np.array([[-5.0, 10.0], [model.width + 3.0, 0.0], [0.0, model.height + 1.0]])
    rays, valid = model.unproject(outside_image)
    assert not valid.any() and np.isnan(rays).all()


def test_fisheye_pixels_outside_the_image_circle_are_invalid():
    model = _rig_models()[1]
    _rays, valid = model.pixel_rays()
    # The 182 deg circle has radius 330 * 91 deg = 524 px: the left and right edges are outside.
    assert not valid[480, 0] and not valid[480, 1279] and valid[480, 640]
    assert valid[0, 640]   # top centre is 480 px from the centre: inside


def test_pixel_rays_are_cached_and_read_only():
    model = _rig_models()[1]
    rays, valid = model.pixel_rays()
    assert model.pixel_rays()[0] is rays
    with pytest.raises(ValueError):
        rays[0, 0, 0] = 1.0
    norms = np.linalg.norm(rays[valid], axis=1)
    np.testing.assert_allclose(norms, 1.0, atol=1e-6)


def test_pinhole_backproject_matches_unproject():
    model = PinholeModel(width=64, height=48, fx=57.0, fy=57.0, cx=31.5, cy=23.5)
    depth = np.full((48, 64), 2.0, np.float32)
    depth[0, 0] = np.nan
    points = model.backproject(depth)
    rays, _ = model.unproject(np.array([[10.0, 20.0]]))
    np.testing.assert_allclose(points[20, 10], rays[0] * 2.0 / rays[0, 2], rtol=1e-6)
    assert np.isnan(points[0, 0]).all()


@pytest.mark.skipif(not OCAM_FILES,
                    reason='no real OCamCalib files (test/data/real, shared/data/real)')
def test_ocam_matches_the_reference_formulas_on_a_real_file():
    path = real_data('ocam_corridor_komatsu') / 'calib_results_0.txt'
    calib = read_ocam_calib(path)
    assert calib.pol[0] == pytest.approx(-4.714441e+02) and len(calib.invpol) == 10
    assert (calib.xc, calib.yc, calib.height, calib.width) == (794.308657, 798.175741, 1600, 1600)
    # The reference C code, written out for one pixel (row 300, column 1000).
    row, col = 300.0, 1000.0
    invdet = 1 / (calib.c - calib.d * calib.e)
    xp = invdet * ((row - calib.xc) - calib.d * (col - calib.yc))
    yp = invdet * (-calib.e * (row - calib.xc) + calib.c * (col - calib.yc))
    r = math.hypot(xp, yp)
    zp = sum(a * r ** i for i, a in enumerate(calib.pol))
    ref = np.array([xp, yp, zp]) / math.sqrt(xp * xp + yp * yp + zp * zp)
    np.testing.assert_allclose(ocam_cam2world(calib, np.array([row]), np.array([col]))[0], ref,
                               atol=1e-12)
    norm = math.hypot(ref[0], ref[1])
    theta = math.atan(ref[2] / norm)
    rho = sum(a * theta ** i for i, a in enumerate(calib.invpol))
    x, y = ref[0] / norm * rho, ref[1] / norm * rho
    ref_row, ref_col = x * calib.c + y * calib.d + calib.xc, x * calib.e + y + calib.yc
    rows, cols = ocam_world2cam(calib, ref[None, :])
    assert (rows[0], cols[0]) == (pytest.approx(ref_row, abs=1e-9),
                                  pytest.approx(ref_col, abs=1e-9))
    # the file's invpol is that good
    assert abs(ref_row - row) < 0.05 and abs(ref_col - col) < 0.05
    # The model in the optical frame: x = y_ocam, y = x_ocam, z = -z_ocam; u = column, v = row.
    model = OcamModel(calib=calib, fov_deg=185)
    rays, valid = model.unproject(np.array([[col, row]]))
    np.testing.assert_allclose(rays[0], [ref[1], ref[0], -ref[2]], atol=1e-12)
    uv, ok = model.project(rays)
    assert ok[0] and np.abs(uv[0] - [col, row]).max() < 1e-6


def test_bad_ocam_files_raise_calibration_error(tmp_path):
    bad = tmp_path / 'calib_results.txt'
    bad.write_text('#pol\n3 1.0 0 0\n#inv\n2 1 2\n#c\n1 2\n#aff\n1 0 0\n#size\n10 10\n')
    with pytest.raises(CalibrationError, match='pol\\[0\\] must be negative'):
        read_ocam_calib(bad)
    bad.write_text('nothing here\n')
    with pytest.raises(CalibrationError, match='not an OCamCalib'):
        read_ocam_calib(bad)
    with pytest.raises(CalibrationError, match='cannot read'):
        read_ocam_calib(tmp_path / 'absent.txt')
