# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
sensor_msgs/CompressedImage (jpeg, png) <-> BGR arrays, and one reader for colour images.

Given the size the image must have (`expected_size`, the rig's), the readers refuse an image of
another size before decoding it: a 691-byte JPEG may declare 30000x30000 px, and decoding it
would allocate gigabytes (issue 16). The size a JPEG or PNG declares is read from its header
(`declared_size`) without decoding anything.
"""
from __future__ import annotations

from typing import Any

import cv2
from msg_adapters._buffers import as_bytes
from msg_adapters.errors import MessageError
from msg_adapters.factories import MessageTypes
from msg_adapters.factories import RCLPY
from msg_adapters.image import image_to_bgr
import numpy as np

FORMATS = ('jpeg', 'png')
_EXTENSIONS = {'jpeg': '.jpg', 'png': '.png'}


def compressed_format(fmt: str) -> str:
    """
    Return 'jpeg' or 'png' of a CompressedImage.format.

    'jpeg', 'png', 'bgr8; jpeg compressed bgr8'.
    """
    text = str(fmt).lower()
    for name, aliases in (('jpeg', ('jpeg', 'jpg')), ('png', ('png',))):
        if any(alias in text for alias in aliases):
            return name
    raise MessageError(f'unsupported compressed image format {fmt!r} (supported: jpeg, png)')


_PNG_SIGNATURE = b'\x89PNG\r\n\x1a\n'
# JPEG frame headers (SOF0..SOF15 without DHT C4, JPG C8, DAC CC) carry the image's size.
_JPEG_SOF = frozenset(range(0xC0, 0xD0)) - {0xC4, 0xC8, 0xCC}
_JPEG_STANDALONE = frozenset({0x01, *range(0xD0, 0xD8)})   # markers without a length


def _jpeg_size(data: bytes) -> tuple[int, int]:
    """(width, height) from a JPEG's frame header (SOFn), walking its marker segments."""
    i, n = 2, len(data)
    while i + 3 < n:
        if data[i] != 0xFF:
            raise MessageError(f'JPEG data broken at byte {i} (no marker before the frame header)')
        marker = data[i + 1]
        if marker == 0xFF:            # fill byte
            i += 1
            continue
        if marker in _JPEG_STANDALONE:
            i += 2
            continue
        if marker in (0xD9, 0xDA):    # end of image, start of scan: no frame header came
            break
        length = int.from_bytes(data[i + 2:i + 4], 'big')
        if marker in _JPEG_SOF:
            if i + 9 > n or length < 8:
                break
            return int.from_bytes(data[i + 7:i + 9],
                                  'big'), int.from_bytes(data[i + 5:i + 7], 'big')
        i += 2 + length
    raise MessageError('JPEG data has no frame header (no image size)')


def declared_size(data: bytes | np.ndarray, fmt: str) -> tuple[int, int]:
    """
    Return the (width, height) a JPEG or PNG declares in its header, nothing decoded.

    MessageError if unreadable.
    """
    data = data if isinstance(data,
                              bytes) else bytes(memoryview(np.ascontiguousarray(data)).cast('B'))
    if fmt == 'png':
        if data[:8] != _PNG_SIGNATURE or data[12:16] != b'IHDR' or len(data) < 24:
            raise MessageError('PNG data has no IHDR header (no image size)')
        return int.from_bytes(data[16:20], 'big'), int.from_bytes(data[20:24], 'big')
    if data[:2] != b'\xff\xd8':
        raise MessageError('JPEG data does not start with a JPEG marker (FF D8)')
    return _jpeg_size(data)


def _check_size(width: int, height: int, expected_size: tuple[int, int] | None, what: str) -> None:
    if expected_size is not None and (int(width), int(height)) != tuple(expected_size):
        raise MessageError(
            f'{what} is {width}x{height} px, the rig says {expected_size[0]}x{expected_size[1]}: '
            'not decoded')


# libjpeg scales while it decodes (its IDCT drops the high frequencies): a JPEG decoded at 1/2
# takes 60 % of the time of a full decode and needs no resize (OpenCV resizes other formats).
DECODE_FLAGS = {1: cv2.IMREAD_COLOR, 2: cv2.IMREAD_REDUCED_COLOR_2, 4: cv2.IMREAD_REDUCED_COLOR_4,
                8: cv2.IMREAD_REDUCED_COLOR_8}


def compressed_to_bgr(msg: Any, *, reduction: int = 1, expected_size: tuple[int, int]
                      | None = None) -> np.ndarray:
    """
    Decode a jpeg or png CompressedImage to uint8 (H, W, 3) BGR at 1/reduction size.

    reduction is 1, 2, 4 or 8; with expected_size (width, height), one whose header declares
    another size is not decoded.
    """
    fmt = compressed_format(msg.format)
    if reduction not in DECODE_FLAGS:
        raise MessageError(
            f'reduction must be one of {", ".join(map(str, DECODE_FLAGS))}, got {reduction}'
        )
    data = as_bytes(msg.data)
    if data.size == 0:
        raise MessageError(f'compressed {fmt} image has no data')
    if expected_size is not None:
        _check_size(*declared_size(data, fmt), expected_size,
                    f'compressed {fmt} image (by its header)')
    bgr = cv2.imdecode(data, DECODE_FLAGS[reduction])
    if bgr is None:
        raise MessageError(f'cannot decode {data.size} bytes of compressed {fmt} data')
    return bgr


def colour_image_to_bgr(msg: Any, *, reduction: int = 1, expected_size: tuple[int, int]
                        | None = None) -> np.ndarray:
    """
    Return uint8 (H, W, 3) BGR of an Image or a CompressedImage.

    An Image (bgr8, rgb8, mono8) at full size, a CompressedImage (jpeg, png) decoded at
    1/reduction size (see compressed_to_bgr). With expected_size (width, height: the rig's), an
    image of another size is refused (MessageError) before it is converted or decoded.
    """
    if hasattr(msg, 'format') and not hasattr(msg, 'encoding'):
        return compressed_to_bgr(msg, reduction=reduction, expected_size=expected_size)
    _check_size(msg.width, msg.height, expected_size, f'image ({msg.encoding})')
    return image_to_bgr(msg)


def bgr_to_compressed(bgr: np.ndarray, header: Any, *, fmt: str = 'jpeg', quality: int = 90,
                      types: MessageTypes = RCLPY) -> Any:
    """Build a CompressedImage ('jpeg' or 'png') of a uint8 (H, W, 3) BGR or (H, W) mono array."""
    if fmt not in FORMATS:
        raise MessageError(f'unsupported compressed image format {fmt!r} (supported: jpeg, png)')
    arr = np.asarray(bgr)
    if arr.dtype != np.uint8 or not (arr.ndim == 2 or (arr.ndim == 3 and arr.shape[2] == 3)):
        raise MessageError(f'compressing needs a uint8 (H, W, 3) or (H, W) array, '
                           f'got {arr.dtype.name} {arr.shape}')
    if arr.size == 0:
        raise MessageError(f'cannot compress an empty image {arr.shape}')
    params = ([cv2.IMWRITE_JPEG_QUALITY, int(quality)] if fmt == 'jpeg'
              else [cv2.IMWRITE_PNG_COMPRESSION, 3])
    ok, encoded = cv2.imencode(_EXTENSIONS[fmt], arr, params)
    if not ok:
        raise MessageError(f'OpenCV could not encode a {arr.shape} image as {fmt}')
    return types.new('sensor_msgs/msg/CompressedImage', header=header, format=fmt,
                     data=types.sequence(encoded.reshape(-1), np.uint8))
