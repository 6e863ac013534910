# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Colour frames from an IDS uEye camera (the rig's UI-3580CP) through `pyueye` (BGR uint8).

pyueye is a thin ctypes layer over libueye_api.so of the IDS Software Suite, which also runs
the USB daemon (ueyeusbdrc). Both are optional: without them this source says exactly what
is missing and how to install it. The camera is put into continuous capture into one image
buffer; each read waits for the frame event, stamps it with the host clock and copies it out.
"""
from __future__ import annotations

import ctypes.util
import importlib
import importlib.util
import os

from guidance_nodes.drivers.source import DriverMissing
from guidance_nodes.drivers.source import host_stamp_ns
from guidance_nodes.drivers.source import SourceUnavailable
import numpy as np

SDK_HINT = ('install the IDS Software Suite (uEye SDK) for Linux from '
            'https://en.ids-imaging.com/downloads.html and start its daemon '
            '(sudo systemctl start ueyeusbdrc)')
PYUEYE_HINT = 'pip install pyueye'
_BITS_PER_PIXEL = 24   # IS_CM_BGR8_PACKED


def missing_parts() -> list[str]:
    """List what of pyueye and libueye_api.so is not installed, each with how to fix it."""
    missing = []
    if importlib.util.find_spec('pyueye') is None:
        missing.append(f'the pyueye Python package ({PYUEYE_HINT})')
    if ctypes.util.find_library('ueye_api') is None and not os.environ.get('PYUEYE_DLL_PATH'):
        missing.append(f'the IDS uEye SDK library libueye_api.so ({SDK_HINT})')
    return missing


def _ueye():
    missing = missing_parts()
    if missing:
        raise DriverMissing('uEye camera support needs ' + ' and '.join(missing))
    try:
        return importlib.import_module('pyueye.ueye')
    except Exception as err:   # noqa: BLE001 - pyueye loads libueye_api.so when imported
        raise DriverMissing(
            f'pyueye could not load the uEye SDK ({type(err).__name__}: {err}); {SDK_HINT}'
        ) from None


class UEyeSource:
    """FrameSource of a uEye camera: camera_id 0 = the first one found."""

    def __init__(self, *, camera_id: int = 0, width: int = 1280, height: int = 960,
                 fps: float = 15.0,
                 exposure_us: float = 0.0, binning: int = 2, read_timeout_s: float = 2.0) -> None:
        self.camera_id, self.width, self.height, self.fps = camera_id, width, height, fps
        self.exposure_us, self.binning, self.read_timeout_s = exposure_us, binning, read_timeout_s
        self.name = f'uEye camera {camera_id}' if camera_id else 'uEye camera'
        self.warnings: list[str] = []
        self._ueye = None
        self._camera = None
        self._memory = None   # (pointer, id)
        self._pitch = 0

    def open(self) -> None:  # noqa: A003  (the FrameSource interface's method)
        ueye = self._ueye = _ueye()
        count = ueye.INT()
        if ueye.is_GetNumberOfCameras(count) != ueye.IS_SUCCESS or count.value == 0:
            raise SourceUnavailable(
                'no uEye camera found (is it plugged in? is the daemon running: '
                'sudo systemctl start ueyeusbdrc; `idscameramanager` lists cameras)')
        camera = ueye.HIDS(self.camera_id)
        status = ueye.is_InitCamera(camera, None)
        if status != ueye.IS_SUCCESS:
            raise SourceUnavailable(f'cannot open {self.name} (is_InitCamera returned {status}; '
                                    f'is another program using it?)')
        self._camera = camera
        try:
            self.warnings = self._configure(ueye, camera)
            self._start(ueye, camera)
        except SourceUnavailable:
            self.close()
            raise

    def read(self) -> tuple[int, np.ndarray]:
        ueye = self._ueye
        if self._camera is None or ueye is None:
            raise SourceUnavailable(f'{self.name} is not open')
        status = ueye.is_WaitEvent(self._camera, ueye.IS_SET_EVENT_FRAME,
                                   int(self.read_timeout_s * 1000))
        if status != ueye.IS_SUCCESS:
            raise SourceUnavailable(
                f'{self.name} delivered no frame for {self.read_timeout_s:.1f} s '
                f'(is_WaitEvent returned {status}; unplugged?)')
        stamp_ns = host_stamp_ns()
        pointer, _mem_id = self._memory
        data = ueye.get_data(pointer, self.width, self.height, _BITS_PER_PIXEL, self._pitch,
                             copy=True)
        rows = np.asarray(data, dtype=np.uint8).reshape(self.height, self._pitch)
        return stamp_ns, rows[:, :self.width * 3].reshape(self.height, self.width, 3).copy()

    def close(self) -> None:
        ueye, camera, memory = self._ueye, self._camera, self._memory
        self._camera = self._memory = None
        if ueye is None or camera is None:
            return
        for call in (lambda: ueye.is_StopLiveVideo(camera, ueye.IS_FORCE_VIDEO_STOP),
                     lambda: ueye.is_DisableEvent(camera, ueye.IS_SET_EVENT_FRAME),
                     lambda: memory and ueye.is_FreeImageMem(camera, memory[0], memory[1]),
                     lambda: ueye.is_ExitCamera(camera)):
            try:
                call()
            except Exception:   # noqa: BLE001 - a camera that is gone refuses; nothing to do
                pass

    def _configure(self, ueye, camera) -> list[str]:
        """Colour mode, binning, centred AOI, frame rate, exposure; say what did not take."""
        warnings = []
        _check(ueye.is_SetColorMode(camera, ueye.IS_CM_BGR8_PACKED), ueye,
               f'{self.name}: BGR8 colour mode')
        if self.binning == 2:
            mode = ueye.IS_BINNING_2X_VERTICAL | ueye.IS_BINNING_2X_HORIZONTAL
            if ueye.is_SetBinning(camera, mode) != ueye.IS_SUCCESS:
                warnings.append(f'{self.name} refused 2x binning')
        rect = ueye.IS_RECT()
        ueye.is_AOI(camera, ueye.IS_AOI_IMAGE_GET_AOI, rect, ueye.sizeof(rect))
        full_w, full_h = int(rect.s32Width), int(rect.s32Height)
        rect.s32X, rect.s32Y = max(0, (full_w
                                       - self.width) // 2), max(0, (full_h - self.height) // 2)
        rect.s32Width, rect.s32Height = self.width, self.height
        _check(
            ueye.is_AOI(camera, ueye.IS_AOI_IMAGE_SET_AOI, rect, ueye.sizeof(rect)), ueye,
            f'{self.name}: image area {self.width}x{self.height} (sensor gives {full_w}x{full_h})')
        new_fps = ueye.double()
        if ueye.is_SetFrameRate(camera, ueye.double(self.fps), new_fps) != ueye.IS_SUCCESS:
            warnings.append(f'{self.name} refused {self.fps:g} fps')
        elif abs(new_fps.value - self.fps) > 0.5:
            warnings.append(f'{self.name} runs at {new_fps.value:.1f} fps instead of {self.fps:g}')
        if self.exposure_us > 0:
            exposure_ms = ueye.double(self.exposure_us / 1000.0)
            if ueye.is_Exposure(camera, ueye.IS_EXPOSURE_CMD_SET_EXPOSURE, exposure_ms,
                                ueye.sizeof(exposure_ms)) != ueye.IS_SUCCESS:
                warnings.append(f'{self.name} refused exposure {self.exposure_us:g} us')
        else:
            ueye.is_SetAutoParameter(camera, ueye.IS_SET_ENABLE_AUTO_SHUTTER, ueye.double(1),
                                     ueye.double(0))
        return warnings

    def _start(self, ueye, camera) -> None:
        pointer, mem_id = ueye.c_mem_p(), ueye.int()
        _check(ueye.is_AllocImageMem(camera, self.width, self.height, _BITS_PER_PIXEL, pointer,
                                     mem_id),
               ueye, f'{self.name}: image memory')
        self._memory = (pointer, mem_id)
        _check(ueye.is_SetImageMem(camera, pointer, mem_id), ueye, f'{self.name}: image memory')
        pitch = ueye.INT()
        _check(ueye.is_GetImageMemPitch(camera, pitch), ueye, f'{self.name}: image pitch')
        self._pitch = int(pitch.value)
        _check(ueye.is_EnableEvent(camera, ueye.IS_SET_EVENT_FRAME), ueye,
               f'{self.name}: frame event')
        _check(ueye.is_CaptureVideo(camera, ueye.IS_DONT_WAIT), ueye, f'{self.name}: live capture')


def _check(status: int, ueye, what: str) -> None:
    if status != ueye.IS_SUCCESS:
        raise SourceUnavailable(f'{what} failed (uEye status {status})')
