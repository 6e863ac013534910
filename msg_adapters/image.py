# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
sensor_msgs/Image <-> numpy, for every encoding the graph uses (REP 118 for depth).

Reading returns a read-only view of the message's buffer when the layout allows (no copy for
unpadded or padded rows of a native-endian image); big-endian multi-byte images are converted.
Writing copies the array once into the message (see factories.RclpyTypes.sequence).
"""
from __future__ import annotations

import sys
from typing import Any, NamedTuple

import cv2
from msg_adapters._buffers import as_bytes
from msg_adapters.errors import MessageError
from msg_adapters.factories import MessageTypes
from msg_adapters.factories import RCLPY
import numpy as np


class Encoding(NamedTuple):
    dtype: np.dtype
    channels: int


ENCODINGS: dict[str, Encoding] = {
    'mono8': Encoding(np.dtype(np.uint8), 1), '8UC1': Encoding(np.dtype(np.uint8), 1),
    'bgr8': Encoding(np.dtype(np.uint8), 3), 'rgb8': Encoding(np.dtype(np.uint8), 3),
    '8UC3': Encoding(np.dtype(np.uint8), 3),
    'bgra8': Encoding(np.dtype(np.uint8), 4), 'rgba8': Encoding(np.dtype(np.uint8), 4),
    'mono16': Encoding(np.dtype(np.uint16), 1), '16UC1': Encoding(np.dtype(np.uint16), 1),
    '32FC1': Encoding(np.dtype(np.float32), 1)}
_NATIVE_BIG = sys.byteorder == 'big'


def image_shape(msg: Any) -> str:
    """'640x480 16UC1' for messages in error texts."""
    return f'{msg.width}x{msg.height} {msg.encoding}'


def _encoding(name: str) -> Encoding:
    try:
        return ENCODINGS[name]
    except KeyError:
        raise MessageError(f'unsupported image encoding {name!r} '
                           f'(supported: {", ".join(ENCODINGS)})') from None


def image_to_array(msg: Any) -> np.ndarray:
    """(H, W) or (H, W, C) array of an Image; a read-only view of msg.data when possible."""
    enc = _encoding(msg.encoding)
    height, width, step = int(msg.height), int(msg.width), int(msg.step)
    row_bytes = width * enc.channels * enc.dtype.itemsize
    if step < row_bytes:
        raise MessageError(f'image {image_shape(msg)}: step {step} is smaller than a row '
                           f'({width} px x {enc.channels} channel(s) x {enc.dtype.itemsize} bytes '
                           f'= {row_bytes})')
    data = as_bytes(msg.data)
    if data.size != step * height:
        raise MessageError(f'image {image_shape(msg)}: data has {data.size} bytes, '
                           f'expected step x height = {step} x {height} = {step * height}')
    big = bool(msg.is_bigendian) and enc.dtype.itemsize > 1
    dtype = enc.dtype.newbyteorder('>' if big else '<') if enc.dtype.itemsize > 1 else enc.dtype
    # Rows may be padded: view the buffer as (H, step) bytes, then keep each row's pixels.
    rows = data.reshape(height, step)[:, :row_bytes]
    if height == 0 or width == 0:
        pixels = np.zeros((height, width * enc.channels), dtype=enc.dtype)
    elif enc.dtype.itemsize == 1:
        pixels = rows
    elif step % enc.dtype.itemsize == 0 and data.ctypes.data % enc.dtype.itemsize == 0:
        pixels = rows.view(dtype)
    else:   # rows not aligned to the pixel size: one copy
        pixels = np.ascontiguousarray(rows).view(dtype)
    if not pixels.dtype.isnative:
        pixels = pixels.astype(enc.dtype)   # byte-swapping copy to native order
        pixels.flags.writeable = False
    shape = (height, width) if enc.channels == 1 else (height, width, enc.channels)
    return pixels.reshape(shape)


def _check_array(array: np.ndarray, encoding: str, enc: Encoding) -> np.ndarray:
    arr = np.asarray(array)
    if arr.ndim == 3 and arr.shape[2] == 1 and enc.channels == 1:
        arr = arr[:, :, 0]
    want_ndim = 2 if enc.channels == 1 else 3
    if (arr.ndim != want_ndim or (want_ndim == 3 and arr.shape[2] != enc.channels)
            or arr.dtype.base.newbyteorder('=') != enc.dtype):
        want = '(H, W)' if enc.channels == 1 else f'(H, W, {enc.channels})'
        raise MessageError(f'encoding {encoding} needs a {enc.dtype.name} array of shape {want}, '
                           f'got {arr.dtype.name} {arr.shape}')
    return arr


def array_to_image(array: np.ndarray, encoding: str, header: Any, *,
                   types: MessageTypes = RCLPY) -> Any:
    """
    Image of an (H, W) / (H, W, C) array of the encoding's dtype (byte order of the array kept).

    RCLPY: one memcpy into an array.array (the message owns its data). ROSBAGS: no copy for a
    contiguous array; the message's data then views the array, so serialise it before changing
    the array in place.
    """
    enc = _encoding(encoding)
    arr = _check_array(array, encoding, enc)
    big = arr.dtype.byteorder == '>' or (arr.dtype.byteorder == '=' and _NATIVE_BIG)
    height, width = arr.shape[:2]
    step = width * enc.channels * enc.dtype.itemsize
    return types.new('sensor_msgs/msg/Image', header=header, height=height, width=width,
                     encoding=encoding, is_bigendian=int(big and enc.dtype.itemsize > 1),
                     step=step, data=types.sequence(np.ascontiguousarray(arr).view(np.uint8),
                                                    np.uint8))


def depth_to_metres(msg: Any, depth_scale: float) -> np.ndarray:
    """
    float32 (H, W) metres of a depth Image; NaN where there is no return.

    16UC1 / mono16: units of depth_scale, 0 = no return. 32FC1: metres; NaN, inf and <= 0 are
    no return (REP 118).
    """
    if msg.encoding in ('16UC1', 'mono16'):
        raw = image_to_array(msg)
        depth_m = raw.astype(np.float32) * np.float32(depth_scale)
        depth_m[raw == 0] = np.nan
        return depth_m
    if msg.encoding == '32FC1':
        depth_m = np.array(image_to_array(msg), dtype=np.float32)
        with np.errstate(invalid='ignore'):
            depth_m[~(np.isfinite(depth_m) & (depth_m > 0))] = np.nan
        return depth_m
    raise MessageError(f'a depth image must be 16UC1, mono16 or 32FC1, got {msg.encoding!r} '
                       f'({msg.width}x{msg.height})')


def image_to_bgr(msg: Any) -> np.ndarray:
    """uint8 (H, W, 3) BGR of a bgr8 / rgb8 / mono8 / bgra8 / rgba8 Image (view for bgr8)."""
    enc = msg.encoding
    if enc in ('bgr8', '8UC3'):
        return image_to_array(msg)
    if enc not in ('rgb8', 'mono8', '8UC1', 'bgra8', 'rgba8'):
        raise MessageError(f'a colour image must be bgr8, rgb8 or mono8 (also bgra8, rgba8), '
                           f'got {enc!r} ({msg.width}x{msg.height})')
    pixels = image_to_array(msg)
    if pixels.size == 0:
        return np.zeros((pixels.shape[0], pixels.shape[1], 3), np.uint8)
    code = {'rgb8': cv2.COLOR_RGB2BGR, 'mono8': cv2.COLOR_GRAY2BGR, '8UC1': cv2.COLOR_GRAY2BGR,
            'bgra8': cv2.COLOR_BGRA2BGR, 'rgba8': cv2.COLOR_RGBA2BGR}[enc]
    return cv2.cvtColor(np.ascontiguousarray(pixels), code)
