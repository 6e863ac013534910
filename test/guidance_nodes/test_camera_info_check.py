# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""camera_info_check: a camera_info that does not fit the rig is said with what differs."""
from __future__ import annotations

import dataclasses
import math

from guidance_nodes import paths
from guidance_nodes.camera_info_check import CameraInfoCheck
from guidance_nodes.failure import Reason
from guidance_nodes.rig import load_rig
from msg_adapters import camera_info_from_rig
from msg_adapters import make_header

RIG = load_rig(paths.default_rig_file())


def _info(intrinsics, **changes):
    msg = camera_info_from_rig(intrinsics, make_header(1, 'f'))
    for name, value in changes.items():
        setattr(msg, name, value)
    return msg


def test_the_drivers_camera_info_fits():
    for intrinsics in (RIG.depth, RIG.fisheye):
        assert CameraInfoCheck(intrinsics).check(_info(intrinsics)) is None


def test_each_difference_is_said():
    depth = CameraInfoCheck(RIG.depth)
    k = list(_info(RIG.depth).k)
    cases = {
        'px, the rig says 640x480': _info(RIG.depth, width=320, height=240),
        'must be positive': _info(RIG.depth, k=[-k[0]] + k[1:]),
        'NaN or inf': _info(RIG.depth, d=[0.0, math.nan, 0.0, 0.0, 0.0]),
        'K is not nine finite': _info(RIG.depth, k=[math.nan] + k[1:]),
        'the rig says 570.3': _info(RIG.depth, k=[525.0] + k[1:4] + [525.0] + k[5:]),
        "distortion model 'equidistant'": _info(RIG.depth, distortion_model='equidistant')}
    for expected, msg in cases.items():
        failure = depth.check(msg)
        assert (
            failure is not None
            and failure.code is Reason.BAD_CAMERA_INFO
            and expected in failure.message
        ), (expected, failure)
    fisheye = CameraInfoCheck(RIG.fisheye)
    other = dataclasses.replace(RIG.fisheye, k=(0.1, 0.0, 0.0, 0.0))
    assert 'distortion' in fisheye.check(_info(other)).message
