# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Depth frames from an OpenNI2 device (Asus Xtion) or an .oni recording, via `primesense`.

The library is Debian's libOpenNI2 (package libopenni2-0), found in OPENNI2_REDIST64 /
OPENNI2_REDIST, the given library_dir, or the usual system folders. Frames are uint16
millimetres (PIXEL_FORMAT_DEPTH_1_MM, 0 = no return), stamped with the host clock as soon as
OpenNI2 hands them over.
"""
from __future__ import annotations

import os
from pathlib import Path
import sysconfig
import time

from guidance_nodes.drivers.source import DriverMissing
from guidance_nodes.drivers.source import host_stamp_ns
from guidance_nodes.drivers.source import SourceUnavailable
import numpy as np

LIBRARY_NAME = 'libOpenNI2.so'
PLUGGED_HINT = 'is the Xtion plugged in? lsusb should list 1d27:0600 or 1d27:0601'
NO_DEVICE_HINT = f'{PLUGGED_HINT}; use uri:=FILE.oni to replay a recording'
# OpenNI2 drivers' frame threads must wind down before a stream is destroyed
_STOP_SETTLE_S = 0.05


def _openni2():
    try:
        from primesense import openni2
    except ImportError as err:
        raise DriverMissing(
            f'the primesense Python package (OpenNI2 bindings) is missing ({err}); '
            'install it with: pip install primesense'
        ) from None
    return openni2


def library_dirs(library_dir: str = '') -> list[str]:
    """Folders to look for libOpenNI2.so in, most specific first."""
    dirs = [library_dir] if library_dir else []
    dirs += [os.environ[name] for name in ('OPENNI2_REDIST64',
                                           'OPENNI2_REDIST') if os.environ.get(name)]
    multiarch = sysconfig.get_config_var('MULTIARCH') or ''
    dirs += [f'/usr/lib/{multiarch}' if multiarch else '', '/usr/lib', '/usr/local/lib']
    return [d for d in dict.fromkeys(dirs) if d]


def initialize(library_dir: str = '') -> str:
    """Load libOpenNI2 once per process; returns the folder it came from."""
    openni2 = _openni2()
    if openni2.is_initialized():
        return openni2.loaded_dll_directory or ''
    dirs = library_dirs(library_dir)
    found = [d for d in dirs if (Path(d) / LIBRARY_NAME).is_file()]
    if not found:
        raise DriverMissing(f'the OpenNI2 library {LIBRARY_NAME} was not found (looked in '
                            f'{", ".join(dirs)}); install it with: sudo apt install libopenni2-0, '
                            f'or point library_dir:=DIR or OPENNI2_REDIST64 at its folder')
    try:
        openni2.initialize(found)
    except Exception as err:   # noqa: BLE001 - primesense's InitializationError lists every folder
        first_line = str(err).splitlines()[-1].strip()
        raise DriverMissing(
            f'the OpenNI2 library could not be loaded from {found[0]}: {first_line}'
        ) from None
    return openni2.loaded_dll_directory or found[0]


class OpenNISource:
    """FrameSource of the depth stream of the first device, a device URI, or an .oni file."""

    def __init__(self, *, uri: str = '', library_dir: str = '', width: int = 640,
                 height: int = 480,
                 fps: int = 30, read_timeout_s: float = 2.0) -> None:
        self.uri, self.library_dir = uri, library_dir
        self.width, self.height, self.fps = width, height, fps
        self.read_timeout_s = read_timeout_s
        self.name = f'OpenNI2 recording {uri}' if uri.endswith('.oni') else (
            f'OpenNI2 device {uri}' if uri else 'OpenNI2 device')
        # what open() could not set up as asked (the node logs these)
        self.warnings: list[str] = []
        self._device = None
        self._stream = None

    # -- FrameSource -------------------------------------------------------------------------
    def open(self) -> None:  # noqa: A003  (the FrameSource interface's method)
        initialize(self.library_dir)
        openni2 = _openni2()
        self.warnings = []
        self._device = self._open_device(openni2)
        try:
            if not self._device.has_sensor(openni2.SENSOR_DEPTH):
                raise SourceUnavailable(f'{self.name} has no depth sensor')
            self._stream = self._device.create_depth_stream()
            if not self._device.is_file():
                self._configure(openni2)
            self._stream.start()
        except SourceUnavailable:
            self.close()
            raise
        except Exception as err:   # noqa: BLE001 - OpenNIError of a device that fails to start
            self.close()
            raise SourceUnavailable(
                f'{self.name}: cannot start the depth stream: {_text(err)}'
            ) from None

    def read(self) -> tuple[int, np.ndarray]:
        openni2 = _openni2()
        if self._stream is None:
            raise SourceUnavailable(f'{self.name} is not open')
        try:
            ready = openni2.wait_for_any_stream([self._stream], self.read_timeout_s)
            if ready is None:
                raise SourceUnavailable(f'no depth frame for {self.read_timeout_s:.1f} s '
                                        f'(unplugged? {PLUGGED_HINT})')
            frame = self._stream.read_frame()
        except SourceUnavailable:
            raise
        except Exception as err:   # noqa: BLE001 - OpenNIError when the device went away
            raise SourceUnavailable(f'reading a depth frame failed: {_text(err)}') from None
        stamp_ns = host_stamp_ns()
        try:
            return stamp_ns, _frame_to_millimetres(openni2, frame)
        finally:
            frame.close()

    def close(self) -> None:
        stream, device = self._stream, self._device
        self._stream = self._device = None
        if stream is not None:
            _quietly(stream.stop)
            time.sleep(_STOP_SETTLE_S)
            _quietly(stream.close)
        if device is not None:
            _quietly(device.close)

    # -- internals ---------------------------------------------------------------------------
    def _open_device(self, openni2):
        if self.uri.endswith('.oni'):
            if not Path(self.uri).is_file():
                raise SourceUnavailable(
                    f'no OpenNI2 recording {self.uri} (the file does not exist)'
                )
            try:
                device = openni2.Device.open_file(str(Path(self.uri).resolve()).encode())
            except Exception as err:   # noqa: BLE001
                raise SourceUnavailable(
                    f'cannot open the OpenNI2 recording {self.uri}: {_text(err)}'
                ) from None
            # a recording loops like a live feed
            _quietly(device.playback.set_repeat_enabled, True)
            return device
        if not self.uri and not openni2.Device.enumerate_uris():
            raise SourceUnavailable(f'no OpenNI2 device found ({NO_DEVICE_HINT})')
        try:
            return openni2.Device(self.uri.encode()) if self.uri else openni2.Device.open_any()
        except Exception as err:   # noqa: BLE001
            listed = [u.decode(errors='replace') for u in openni2.Device.enumerate_uris()]
            hint = (
                f'devices found: {", ".join(listed)}; check the USB permissions (udev rules of '
                'libopenni2-0, plugdev group)' if listed else NO_DEVICE_HINT)
            raise SourceUnavailable(f'cannot open {self.name}: {_text(err)} ({hint})') from None

    def _configure(self, openni2) -> None:
        mode = self._stream.get_video_mode()
        wanted = (self.width, self.height, self.fps, openni2.PIXEL_FORMAT_DEPTH_1_MM)
        try:
            if (mode.resolutionX, mode.resolutionY, mode.fps, mode.pixelFormat) != wanted:
                self._stream.configure_mode(*wanted)
        except Exception as err:   # noqa: BLE001 - keep the device's own mode and say so
            mode = self._stream.get_video_mode()
            self.warnings.append(
                f'{self.name} refused depth mode {self.width}x{self.height} @ {self.fps} fps '
                f'1 mm ({_text(err)}); it streams {mode.resolutionX}x{mode.resolutionY} '
                f'@ {mode.fps} fps')
        if self._stream.is_property_supported(openni2.c_api.ONI_STREAM_PROPERTY_MIRRORING):
            _quietly(self._stream.set_mirroring_enabled, False)   # the image as the lens sees it


def _frame_to_millimetres(openni2, frame) -> np.ndarray:
    """Copy the frame as uint16 (H, W) millimetres; rows may be padded (stride)."""
    height, width = int(frame.height), int(frame.width)
    stride_px = int(frame.stride) // 2 if frame.stride else width
    raw = np.frombuffer(frame.get_buffer_as_uint16(), dtype=np.uint16)
    if raw.size < height * stride_px or stride_px < width:
        raise SourceUnavailable(f'depth frame {width}x{height} has {raw.size} pixels, '
                                f'expected {height} rows of {stride_px}')
    pixels = raw[:height * stride_px].reshape(height, stride_px)[:, :width]
    fmt = frame.videoMode.pixelFormat
    if fmt == openni2.PIXEL_FORMAT_DEPTH_1_MM:
        return pixels.copy()
    if fmt == openni2.PIXEL_FORMAT_DEPTH_100_UM:   # 0.1 mm units: round to millimetres
        return ((pixels.astype(np.uint32) + 5) // 10).astype(np.uint16)
    raise SourceUnavailable(f'depth frames come as {fmt}, not in millimetres; the device ignored '
                            f'PIXEL_FORMAT_DEPTH_1_MM')


def _text(err: BaseException) -> str:
    """OpenNIError(status, b'message', ...) as its message; other errors as they print."""
    args = getattr(err, 'args', ())
    if len(args) >= 2 and isinstance(args[1], bytes):
        return args[1].decode(errors='replace')
    return str(err) or type(err).__name__


def _quietly(func, *args) -> None:
    try:
        func(*args)
    except Exception:   # noqa: BLE001 - releasing a device that is gone may fail
        pass
