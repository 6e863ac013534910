# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Colour frames from a V4L2 camera through OpenCV's CAP_V4L2 backend (BGR uint8).

The device is a path (/dev/video0, or better a stable /dev/v4l/by-id/... link, which keeps
its name when the camera is plugged into another port) or an index. MJPG is asked for first
because it is the only way most USB cameras deliver 1280x960 at full rate.
"""
from __future__ import annotations

import os
from pathlib import Path

import cv2
from guidance_nodes.drivers.source import host_stamp_ns
from guidance_nodes.drivers.source import SourceUnavailable
import numpy as np

LIST_HINT = '`v4l2-ctl --list-devices` lists the cameras; set device:=/dev/videoN'
_V4L2_EXPOSURE_MANUAL = 1              # V4L2_CID_EXPOSURE_AUTO menu values
_V4L2_EXPOSURE_APERTURE_PRIORITY = 3   # "auto" on UVC cameras
_V4L2_EXPOSURE_UNIT_US = 100.0         # V4L2_CID_EXPOSURE_ABSOLUTE counts 100 us


def _quiet_opencv() -> None:
    """Silence OpenCV's own warnings: they would add lines of their own to our one-line errors."""
    try:
        cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_ERROR)
    except AttributeError:
        pass


def fourcc_text(code: float) -> str:
    value = int(code)
    return ''.join(chr((value >> (8 * i)) & 0xFF) for i in range(4)).strip('\x00') or '?'


class V4L2Source:
    """FrameSource of a V4L2 camera; frames are BGR uint8 (H, W, 3)."""

    def __init__(self, *, device: str = '/dev/video0', width: int = 1280, height: int = 960,
                 fps: float = 30.0, exposure_us: float = 0.0, fourcc: str = 'MJPG',
                 read_timeout_s: float = 2.0) -> None:
        self.device, self.width, self.height, self.fps = device, width, height, fps
        self.exposure_us, self.fourcc, self.read_timeout_s = exposure_us, fourcc, read_timeout_s
        self.name = f'V4L2 camera {device}'
        self.warnings: list[str] = []
        self._capture: cv2.VideoCapture | None = None

    def open(self) -> None:  # noqa: A003  (the FrameSource interface's method)
        _quiet_opencv()
        target = self._target()
        capture = cv2.VideoCapture(target, cv2.CAP_V4L2)
        if not capture.isOpened():
            capture.release()
            raise SourceUnavailable(f'cannot open {self.name} with OpenCV V4L2 (is it a capture '
                                    f'device? {LIST_HINT})')
        self._capture = capture
        self.warnings = self._configure(capture)

    def read(self) -> tuple[int, np.ndarray]:
        if self._capture is None:
            raise SourceUnavailable(f'{self.name} is not open')
        if not self._capture.grab():
            raise SourceUnavailable(f'{self.name} delivered no frame (unplugged?)')
        stamp_ns = host_stamp_ns()   # at capture: before decoding the MJPG frame
        ok, frame = self._capture.retrieve()
        if not ok or frame is None:
            raise SourceUnavailable(f'{self.name}: the frame could not be decoded')
        return stamp_ns, frame

    def close(self) -> None:
        capture, self._capture = self._capture, None
        if capture is not None:
            capture.release()

    def _target(self) -> int | str:
        if self.device.isdigit():
            return int(self.device)
        path = Path(self.device)
        if not path.exists():
            raise SourceUnavailable(
                f'no V4L2 device {self.device} (is the camera plugged in? {LIST_HINT})'
            )
        if not os.access(path, os.R_OK | os.W_OK):
            raise SourceUnavailable(f'no permission to open {self.device}: add the user to the '
                                    f'video group (sudo usermod -aG video $USER) and log in again')
        return str(path)

    def _configure(self, capture: cv2.VideoCapture) -> list[str]:
        """Ask for format, size, rate and exposure; say what the camera would not do."""
        warnings = []
        if self.fourcc:
            capture.set(cv2.CAP_PROP_FOURCC, cv2.VideoWriter_fourcc(*self.fourcc[:4].ljust(4)))
        capture.set(cv2.CAP_PROP_FRAME_WIDTH, self.width)
        capture.set(cv2.CAP_PROP_FRAME_HEIGHT, self.height)
        capture.set(cv2.CAP_PROP_FPS, self.fps)
        capture.set(cv2.CAP_PROP_BUFFERSIZE, 1)   # the newest frame, not a queue of old ones
        capture.set(cv2.CAP_PROP_READ_TIMEOUT_MSEC, self.read_timeout_s * 1000.0)
        if self.exposure_us > 0:
            capture.set(cv2.CAP_PROP_AUTO_EXPOSURE, _V4L2_EXPOSURE_MANUAL)
            if not capture.set(cv2.CAP_PROP_EXPOSURE, self.exposure_us / _V4L2_EXPOSURE_UNIT_US):
                warnings.append(f'{self.name} refused exposure {self.exposure_us:g} us')
        else:
            capture.set(cv2.CAP_PROP_AUTO_EXPOSURE, _V4L2_EXPOSURE_APERTURE_PRIORITY)
        got_fourcc = fourcc_text(capture.get(cv2.CAP_PROP_FOURCC))
        if self.fourcc and got_fourcc != self.fourcc:
            warnings.append(f'{self.name} does not offer {self.fourcc}; it streams {got_fourcc}')
        size = (int(capture.get(cv2.CAP_PROP_FRAME_WIDTH)),
                int(capture.get(cv2.CAP_PROP_FRAME_HEIGHT)))
        if size != (self.width, self.height):
            warnings.append(
                f'{self.name} refused {self.width}x{self.height}; it streams {size[0]}x{size[1]}'
            )
        return warnings
