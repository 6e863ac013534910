# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Real frames through the adapters: fisheye JPEG as CompressedImage, TUM depth PNG as 16UC1."""
from __future__ import annotations

import cv2
from guidance_nodes.paths import real_data
from msg_adapters import array_to_image
from msg_adapters import colour_image_to_bgr
from msg_adapters import depth_to_metres
from msg_adapters import image_to_array
from msg_adapters import make_header
import numpy as np
import pytest

FISHEYE_JPEG = real_data('ocam_corridor_komatsu') / 'img0.jpg'
TUM_DEPTH = real_data('open3d_rgbd') / 'TUM_depth.png'


@pytest.mark.skipif(not FISHEYE_JPEG.is_file(),
                    reason=f'real fisheye frame absent ({FISHEYE_JPEG})')
def test_fisheye_jpeg_as_compressed_image(types, transport):
    jpeg = np.fromfile(FISHEYE_JPEG, np.uint8)
    msg = types.new('sensor_msgs/msg/CompressedImage',
                    header=make_header(1, 'fisheye_optical_frame', types=types),
                    format='jpeg', data=types.sequence(jpeg, np.uint8))
    bgr = colour_image_to_bgr(transport(msg, types))
    assert np.array_equal(bgr, cv2.imread(str(FISHEYE_JPEG), cv2.IMREAD_COLOR))
    # the decoded frame survives a raw bgr8 Image bit-exact too
    raw = transport(array_to_image(bgr, 'bgr8', make_header(1, 'fisheye_optical_frame',
                                                            types=types),
                                   types=types), types)
    assert np.array_equal(image_to_array(raw), bgr)


@pytest.mark.skipif(not TUM_DEPTH.is_file(), reason=f'real depth frame absent ({TUM_DEPTH})')
def test_tum_depth_as_16uc1(types, transport):
    raw = cv2.imread(str(TUM_DEPTH), cv2.IMREAD_UNCHANGED)
    assert raw.dtype == np.uint16 and raw.shape == (480, 640)
    msg = transport(array_to_image(raw, '16UC1', make_header(1, 'camera_depth_optical_frame',
                                                             types=types),
                                   types=types), types)
    assert np.array_equal(image_to_array(msg), raw)
    depth_m = depth_to_metres(msg, 1 / 5000)           # TUM: depth_m = value / 5000, 0 = no return
    assert np.array_equal(np.isnan(depth_m), raw == 0)
    valid = raw > 0
    np.testing.assert_allclose(depth_m[valid], raw[valid] / 5000.0, rtol=1e-6)
    assert 0.5 < np.nanmedian(depth_m) < 5.0
