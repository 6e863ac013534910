# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""CameraInfo built from the rig: depth pinhole, fisheye equidistant and ocam."""
from __future__ import annotations

import dataclasses
from pathlib import Path

from guidance_nodes.paths import default_rig_file
from guidance_nodes.rig import load_rig
from msg_adapters import camera_info_from_rig
from msg_adapters import make_header
from msg_adapters import MessageError
import numpy as np
import pytest


@pytest.fixture(scope='module')
def rig():
    return load_rig(default_rig_file())


def test_depth(types, transport, rig):
    d = rig.depth
    msg = transport(camera_info_from_rig(d, make_header(7, d.frame_id, types=types), types=types),
                    types)
    assert (msg.width, msg.height, msg.distortion_model) == (d.width, d.height, 'plumb_bob')
    assert list(msg.d) == [0.0] * 5
    K = np.asarray(msg.k).reshape(3, 3)
    np.testing.assert_array_equal(K, [[d.fx, 0, d.cx], [0, d.fy, d.cy], [0, 0, 1]])
    np.testing.assert_array_equal(np.asarray(msg.r).reshape(3, 3), np.eye(3))
    P = np.asarray(msg.p).reshape(3, 4)
    np.testing.assert_array_equal(P[:, :3], K)
    np.testing.assert_array_equal(P[:, 3], 0)
    assert msg.header.frame_id == d.frame_id


def test_fisheye_equidistant(types, transport, rig):
    f = dataclasses.replace(rig.fisheye, model='equidistant', k=(0.01, -0.002, 0.0003, -0.00004))
    msg = transport(camera_info_from_rig(f, make_header(7, f.frame_id, types=types), types=types),
                    types)
    assert msg.distortion_model == 'equidistant'
    assert list(msg.d) == [0.01, -0.002, 0.0003, -0.00004]
    assert list(msg.k) == [f.fx, 0.0, f.cx, 0.0, f.fy, f.cy, 0.0, 0.0, 1.0]
    assert list(msg.p) == [f.fx, 0.0, f.cx, 0.0, 0.0, f.fy, f.cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    assert (msg.width, msg.height) == (f.width, f.height)


def test_fisheye_ocam(types, transport, rig):
    f = dataclasses.replace(rig.fisheye, model='ocam',
                            ocam_file=Path('/nonexistent/calib_results.txt'))
    msg = transport(camera_info_from_rig(f, make_header(7, f.frame_id, types=types), types=types),
                    types)
    assert msg.distortion_model == 'ocam' and len(msg.d) == 0
    assert not np.any(msg.k) and not np.any(msg.p)       # nothing made up
    np.testing.assert_array_equal(np.asarray(msg.r).reshape(3, 3), np.eye(3))


def test_unknown_model(rig):
    with pytest.raises(MessageError, match="camera model 'scaramuzza2'"):
        camera_info_from_rig(dataclasses.replace(rig.fisheye, model='scaramuzza2'),
                             make_header(0, 'f'))


@pytest.mark.parametrize('extra, d', [({'model': 'ds', 'xi': -0.02, 'alpha': 0.56}, [-0.02, 0.56]),
                                      ({'model': 'omni', 'xi': 0.8,
                                        'radtan': (-0.3, 0.1, 0.0005, 0.0006)},
                                       [0.8, -0.3, 0.1, 0.0005, 0.0006])])
def test_fisheye_double_sphere_and_omni(types, transport, rig, extra, d):
    f = dataclasses.replace(rig.fisheye, **extra)
    msg = transport(camera_info_from_rig(f, make_header(5, f.frame_id, types=types), types=types),
                    types)
    assert msg.distortion_model == extra['model']
    np.testing.assert_allclose(list(msg.d), d)
    np.testing.assert_allclose(list(msg.k), [f.fx, 0, f.cx, 0, f.fy, f.cy, 0, 0, 1])
