# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""frame_mismatch and depth_in_rig_units."""
from guidance_nodes.drivers.frame_check import depth_in_rig_units
from guidance_nodes.drivers.frame_check import frame_mismatch
import numpy as np


def test_a_frame_of_the_rig_size_fits():
    assert frame_mismatch(np.zeros((480, 640), np.uint16), width=640, height=480, channels=1,
                          dtype=np.uint16, camera='depth') is None
    assert frame_mismatch(np.zeros((960, 1280, 3), np.uint8), width=1280, height=960, channels=3,
                          dtype=np.uint8, camera='fisheye') is None


def test_size_and_layout_mismatches_say_what_differs():
    size = frame_mismatch(np.zeros((240, 320), np.uint16), width=640, height=480, channels=1,
                          dtype=np.uint16, camera='depth')
    assert 'depth frame is 320x240 but the rig file calibrates 640x480' in size
    layout = frame_mismatch(np.zeros((960, 1280), np.uint8), width=1280, height=960, channels=3,
                            dtype=np.uint8, camera='fisheye')
    assert 'fisheye frame is uint8 (960, 1280), expected uint8 with 3 channel(s)' in layout
    dtype = frame_mismatch(np.zeros((480, 640), np.float32), width=640, height=480, channels=1,
                           dtype=np.uint16, camera='depth')
    assert 'float32' in dtype and 'uint16' in dtype


def test_depth_units():
    mm = np.array([[0, 1, 1234, 65535]], np.uint16)
    assert depth_in_rig_units(mm, 0.001) is mm                     # the rig's unit: untouched
    # saturates
    np.testing.assert_array_equal(depth_in_rig_units(mm, 0.0001), [[0, 10, 12340, 65535]])
    # a return stays > 0
    np.testing.assert_array_equal(depth_in_rig_units(mm, 0.01), [[0, 1, 123, 6554]])
    np.testing.assert_array_equal(mm, [[0, 1, 1234, 65535]])      # input unchanged
