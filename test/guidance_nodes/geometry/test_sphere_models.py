# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Double sphere and unified (Mei) models.

Exact round trips over the field of view, invalid outside it.
"""
from __future__ import annotations

import math

from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.camera_models import PinholeModel
from guidance_nodes.geometry.sphere_models import DoubleSphereModel
from guidance_nodes.geometry.sphere_models import radtan_distort
from guidance_nodes.geometry.sphere_models import radtan_undistort
from guidance_nodes.geometry.sphere_models import UnifiedModel
from guidance_nodes.rig import FisheyeIntrinsics
import numpy as np
import pytest

# Basalt calibration of a real 640x480 fisheye (ds_outdoor_komatsu/calibration.json, MIT).
KOMATSU_DS = {'width': 640, 'height': 480, 'fx': 122.5533262583915, 'fy': 121.79271712838818,
              'cx': 318.86121757059797, 'cy': 235.7432966284313, 'xi': -0.02235598738719681,
              'alpha': 0.562863934931952}
# The omni-radtan camera of Kalibr's camchain.yaml example (752x480).
KALIBR_OMNI = {'width': 752, 'height': 480, 'fx': 833.006, 'fy': 830.345, 'cx': 373.850,
               'cy': 253.749, 'xi': 0.80065662,
               'radtan': (-0.33518750, 0.13211436, 0.00055967, 0.00057686)}


def _models():
    return {
        'ds-komatsu-190': DoubleSphereModel(**KOMATSU_DS, fov_deg=190.8),
        'ds-wide-alpha<0.5': DoubleSphereModel(1280, 960, 350.0, 351.0, 640.3, 478.2, xi=-0.2,
                                               alpha=0.45, fov_deg=200),
        'omni-kalibr-radtan': UnifiedModel(**KALIBR_OMNI, fov_deg=180),
        'omni-xi>1': UnifiedModel(1280, 960, 420.0, 420.0, 639.5, 479.5, xi=1.6, radtan=(0.0,) * 4,
                                  fov_deg=200),
        'omni-182-radtan': UnifiedModel(1280, 960, 520.0, 521.0, 641.0, 480.5, xi=0.95,
                                        radtan=(-0.05, 0.01, 0.0005, -0.0003), fov_deg=182),
    }


MODELS = _models()


def _directions(max_angle_rad: float, n_angle: int = 300, n_azimuth: int = 181) -> np.ndarray:
    theta, phi = np.meshgrid(np.linspace(0.0, max_angle_rad * (1 - 1e-9), n_angle),
                             np.linspace(-math.pi, math.pi, n_azimuth))
    return np.stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)],
                    -1).reshape(-1, 3)


@pytest.mark.parametrize('name', MODELS)
def test_pixel_round_trip_over_the_image(name):
    model = MODELS[name]
    rays, valid = model.pixel_rays()
    assert valid.mean() > 0.1
    uv = model.pixel_grid()[valid.ravel()]
    back, ok = model.project(rays.reshape(-1, 3)[valid.ravel()].astype(np.float64))
    assert ok.all(), 'a valid pixel ray projected as invalid'
    assert np.max(np.abs(back - uv)) < 0.01


@pytest.mark.parametrize('name', MODELS)
def test_ray_round_trip_over_the_field_of_view(name):
    model = MODELS[name]
    points = _directions(model.max_angle_rad) * 3.0
    uv, ok = model.project(points)
    assert ok.any()
    rays, ok2 = model.unproject(uv[ok])
    assert ok2.all(), 'a projected point did not unproject'
    np.testing.assert_allclose(rays, points[ok] / 3.0, atol=1e-9)
    again, ok3 = model.project(rays)
    assert ok3.all() and np.max(np.abs(again - uv[ok])) < 0.01


@pytest.mark.parametrize('name', MODELS)
def test_outside_the_field_of_view_and_the_image_is_invalid(name):
    model = MODELS[name]
    beyond = _directions(math.pi, 90, 37)
    off_axis = np.arctan2(np.hypot(beyond[:, 0], beyond[:, 1]), beyond[:, 2])
    uv, valid = model.project(beyond)
    outside = off_axis > model.max_angle_rad + 1e-9
    assert outside.any() and not valid[outside].any()
    assert np.isnan(uv[~valid]).all()
    pixels = np.array([[-1.0, 10.0], [model.width + 0.5, 10.0], [10.0, -0.6], [5.0, model.height]])
    rays, valid = model.unproject(pixels)
    assert not valid.any() and np.isnan(rays).all()
    _uv, valid = model.project(np.zeros((1, 3)))
    assert not valid.any()


def test_double_sphere_is_undefined_beyond_its_own_limit():
    """
    For alpha > 0.5, pixels with r^2 >= 1 / (2 alpha - 1) have no ray.

    The komatsu lens reaches 140 deg.
    """
    model = DoubleSphereModel(**KOMATSU_DS, fov_deg=359)
    assert math.degrees(model.max_angle_rad) == pytest.approx(140.13, abs=0.01)
    r_max = 1 / math.sqrt(2 * model.alpha - 1)
    wide = DoubleSphereModel(20000, 20000, model.fx, model.fy, 10000.0, 10000.0, model.xi,
                             model.alpha, 359)
    rays, valid = wide.unproject(np.array([[10000 + 0.99 * r_max * wide.fx, 10000.0],
                                           [10000 + 1.01 * r_max * wide.fx, 10000.0]]))
    assert valid.tolist() == [True, False]


def test_double_sphere_with_alpha_0_is_the_unified_model():
    ds = DoubleSphereModel(1280, 960, 300.0, 300.0, 640.0, 480.0, xi=0.7, alpha=0.0, fov_deg=180)
    ucm = UnifiedModel(1280, 960, 300.0, 300.0, 640.0, 480.0, xi=0.7, radtan=(0.0,) * 4,
                       fov_deg=180)
    points = _directions(math.radians(89), 50, 37)
    np.testing.assert_allclose(ds.project(points)[0], ucm.project(points)[0], atol=1e-9)


def test_unified_with_xi_0_is_the_pinhole():
    ucm = UnifiedModel(640, 480, 570.3, 570.3, 319.5, 239.5, xi=0.0, radtan=(0.0,) * 4,
                       fov_deg=120)
    pinhole = PinholeModel(640, 480, 570.3, 570.3, 319.5, 239.5)
    points = np.array([[0.1, -0.2, 1.0], [0.3, 0.2, 2.0], [-0.5, 0.1, 1.5]])
    np.testing.assert_allclose(ucm.project(points)[0], pinhole.project(points)[0], atol=1e-9)


def test_radtan_undistort_inverts_the_distortion():
    m = np.stack(np.meshgrid(np.linspace(-0.4, 0.4, 21), np.linspace(-0.3, 0.3, 15)),
                 -1).reshape(-1, 2)
    md = radtan_distort(m, KALIBR_OMNI['radtan'])
    back, ok = radtan_undistort(md, KALIBR_OMNI['radtan'])
    assert ok.all()
    np.testing.assert_allclose(back, m, atol=1e-10)


def test_fisheye_model_builds_both_from_the_rig_and_caches_rays():
    ds = FisheyeIntrinsics(frame_id='f', width=640, height=480, fov_deg=190.8, model='ds',
                           fx=KOMATSU_DS['fx'],
                           fy=KOMATSU_DS['fy'], cx=KOMATSU_DS['cx'], cy=KOMATSU_DS['cy'],
                           xi=KOMATSU_DS['xi'],
                           alpha=KOMATSU_DS['alpha'])
    omni = FisheyeIntrinsics(frame_id='f', width=752, height=480, fov_deg=180, model='omni',
                             fx=833.006,
                             fy=830.345, cx=373.85, cy=253.749, xi=0.80065662,
                             radtan=KALIBR_OMNI['radtan'])
    for intrinsics, cls in ((ds, DoubleSphereModel), (omni, UnifiedModel)):
        model = fisheye_model(intrinsics)
        assert isinstance(model, cls) and fisheye_model(intrinsics) is model
        rays, valid = model.pixel_rays()
        assert (
            model.pixel_rays()[0] is rays and not rays.flags.writeable
            and not valid.flags.writeable)
