# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
V4L2Source through OpenCV's CAP_V4L2.

No camera here: the failure messages and the format helper.
"""
import cv2
from guidance_nodes.drivers.source import SourceUnavailable
from guidance_nodes.drivers.v4l2_source import fourcc_text
from guidance_nodes.drivers.v4l2_source import V4L2Source
import pytest


def test_missing_device_is_named_with_the_fix():
    with pytest.raises(SourceUnavailable) as err:
        V4L2Source(device='/dev/video_nonexistent').open()
    assert (
        str(err.value) == 'no V4L2 device /dev/video_nonexistent (is the camera plugged in? '
        '`v4l2-ctl --list-devices` lists the cameras; set device:=/dev/videoN)')


def test_a_file_that_is_not_a_camera_is_refused(tmp_path):
    not_a_camera = tmp_path / 'video0'
    not_a_camera.write_bytes(b'')
    with pytest.raises(SourceUnavailable,
                       match=f'cannot open V4L2 camera {not_a_camera} with OpenCV V4L2'):
        V4L2Source(device=str(not_a_camera)).open()


def test_reading_before_open_reports_unavailable():
    with pytest.raises(SourceUnavailable, match='is not open'):
        V4L2Source().read()


def test_fourcc_text():
    assert fourcc_text(cv2.VideoWriter_fourcc(*'MJPG')) == 'MJPG'
    assert fourcc_text(cv2.VideoWriter_fourcc(*'YUYV')) == 'YUYV'
    assert fourcc_text(0) == '?'
