# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Great circles in fisheye images.

Synthetic edges with known planes, and a real OCamCalib picture.
"""
from __future__ import annotations

import math
from pathlib import Path

from calibration_fixtures import default_rig
from calibration_fixtures import great_circle_image
import cv2
from guidance_nodes.calibration.fisheye_lines import arc_angles
from guidance_nodes.calibration.fisheye_lines import distance_px
from guidance_nodes.calibration.fisheye_lines import fisheye_lines
from guidance_nodes.calibration.fisheye_lines import fit_great_circle
from guidance_nodes.calibration.fisheye_lines import normal_covariance
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.camera_models import read_ocam_calib
from guidance_nodes.paths import shared_data_dir
from guidance_nodes.rig import FisheyeIntrinsics
import numpy as np
import pytest

CORRIDOR = shared_data_dir() / 'ocam_corridor_komatsu'


def _unit(v) -> np.ndarray:
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def _angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    return math.degrees(math.acos(min(1.0, abs(float(a @ b)))))


def test_a_great_circle_fit_recovers_the_plane_and_its_short_arc_tilt_is_looser():
    n = _unit([0.2, -0.5, 0.8])
    e1 = _unit(np.cross(n, [1.0, 0, 0]))
    e2 = np.cross(n, e1)
    phi = np.linspace(-0.1, 0.1, 50)
    rays = np.outer(np.cos(phi), e1) + np.outer(np.sin(phi), e2)
    assert _angle_deg(fit_great_circle(rays), n) < 1e-6
    assert np.abs(arc_angles(n, rays) - phi).max() < 1e-9
    rng = np.random.default_rng(0)
    noisy = rays + rng.normal(scale=1e-3, size=rays.shape)
    cov = normal_covariance(fit_great_circle(noisy),
                            noisy / np.linalg.norm(noisy, axis=1, keepdims=True), 0.0)
    # tilting about the arc's middle (e1) is far less certain than moving the plane across it (e2)
    assert e2 @ cov @ e2 > 20 * (e1 @ cov @ e1)
    assert abs(n @ cov @ n) < 1e-3 * (e2 @ cov @ e2)   # nothing along the normal itself


def _wide_model():
    """Return an equidistant lens of 200 deg whose whole image circle is in the picture."""
    return fisheye_model(FisheyeIntrinsics('fisheye_optical_frame', 1400, 1400, 200.0,
                                           'equidistant',
                                           fx=330.0, fy=330.0, cx=699.5, cy=699.5))


@pytest.mark.parametrize('wide', [False, True], ids=['rig_182deg', 'lens_200deg'])
def test_edges_of_known_planes_are_found_as_their_great_circles(wide):
    model = _wide_model() if wide else fisheye_model(default_rig().fisheye)
    normals = np.array([_unit([1.0, 0.05, 0.1]),      # a vertical line in front
                        _unit([0.05, 1.0, -0.3]),     # a horizontal line below the centre
                        # a circle that passes 90 deg off the axis (left)
                        _unit([0.35, 0.02, 1.0])])
    image = great_circle_image(model, normals, levels=(70.0, 50.0, 40.0),
                               rng=np.random.default_rng(1))
    circles = fisheye_lines(image, model)
    for n in normals:
        best = min(circles, key=lambda c: _angle_deg(c.normal, n))
        assert _angle_deg(best.normal, n) < 0.05, 'a synthetic edge was not fitted to its plane'
        assert best.arc_deg > 40 and best.rms_px < 0.5
        assert np.nanmedian(distance_px(best, model)) < 0.3
    # nothing but the three edges: every circle found lies on one of them
    assert all(min(_angle_deg(c.normal, n) for n in normals) < 0.2 for c in circles)
    if wide:   # rays beyond 90 deg off the axis are lifted and fitted like any other
        far = [c for c in circles if _angle_deg(c.normal, normals[2]) < 0.2]
        off_axis_deg = np.degrees(np.arccos(np.clip(np.concatenate([c.rays[:, 2] for c in far]),
                                                    -1, 1)))
        assert off_axis_deg.max() > 97.0


def test_a_blank_image_has_no_lines():
    model = fisheye_model(default_rig().fisheye)
    rays, valid = model.pixel_rays()
    image = np.where(valid, 128, 0).astype(np.uint8)   # the image circle's rim is no line
    assert fisheye_lines(image, model) == []
    with pytest.raises(ValueError):
        fisheye_lines(image[:100], model)


@pytest.mark.skipif(not (CORRIDOR / 'img0.jpg').is_file(),
                    reason=f'no real fisheye data in {CORRIDOR}')
def test_real_fisheye_lines_lie_on_the_edges_within_a_pixel():
    calib_file = CORRIDOR / 'calib_results_0.txt'
    calib = read_ocam_calib(calib_file)
    model = fisheye_model(FisheyeIntrinsics('fisheye_optical_frame', calib.width, calib.height,
                                            185.0, 'ocam',
                                            ocam_file=Path(calib_file)))
    bgr = cv2.imread(str(CORRIDOR / 'img0.jpg'))
    circles = fisheye_lines(bgr, model)
    assert len(circles) >= 40                     # doors, wall corners, skirting, tiles
    distances = np.concatenate([distance_px(c, model) for c in circles])
    assert np.nanmedian(distances) < 0.3 and np.nanpercentile(distances, 95) < 1.0
    assert sum(c.arc_deg > 20 for c in circles) >= 10   # long lines: door jambs and wall tops
