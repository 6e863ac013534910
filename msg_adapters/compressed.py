"""sensor_msgs/CompressedImage (jpeg, png) <-> BGR arrays, and one reader for colour images."""
from __future__ import annotations

from typing import Any

import cv2
import numpy as np

from msg_adapters._buffers import as_bytes
from msg_adapters.errors import MessageError
from msg_adapters.factories import RCLPY, MessageTypes
from msg_adapters.image import image_to_bgr

FORMATS = ('jpeg', 'png')
_EXTENSIONS = {'jpeg': '.jpg', 'png': '.png'}


def compressed_format(fmt: str) -> str:
    """'jpeg' or 'png' of a CompressedImage.format ('jpeg', 'png', 'bgr8; jpeg compressed bgr8')."""
    text = str(fmt).lower()
    for name, aliases in (('jpeg', ('jpeg', 'jpg')), ('png', ('png',))):
        if any(alias in text for alias in aliases):
            return name
    raise MessageError(f'unsupported compressed image format {fmt!r} (supported: jpeg, png)')


# libjpeg scales while it decodes (its IDCT drops the high frequencies): a JPEG decoded at 1/2
# takes 60 % of the time of a full decode and needs no resize (OpenCV resizes other formats).
DECODE_FLAGS = {1: cv2.IMREAD_COLOR, 2: cv2.IMREAD_REDUCED_COLOR_2, 4: cv2.IMREAD_REDUCED_COLOR_4,
                8: cv2.IMREAD_REDUCED_COLOR_8}


def compressed_to_bgr(msg: Any, *, reduction: int = 1) -> np.ndarray:
    """uint8 (H, W, 3) BGR of a jpeg or png CompressedImage, decoded at 1/reduction (1, 2, 4, 8) size."""
    fmt = compressed_format(msg.format)
    if reduction not in DECODE_FLAGS:
        raise MessageError(f'reduction must be one of {", ".join(map(str, DECODE_FLAGS))}, got {reduction}')
    data = as_bytes(msg.data)
    if data.size == 0:
        raise MessageError(f'compressed {fmt} image has no data')
    bgr = cv2.imdecode(data, DECODE_FLAGS[reduction])
    if bgr is None:
        raise MessageError(f'cannot decode {data.size} bytes of compressed {fmt} data')
    return bgr


def colour_image_to_bgr(msg: Any, *, reduction: int = 1) -> np.ndarray:
    """uint8 (H, W, 3) BGR of an Image (bgr8, rgb8, mono8; full size) or a CompressedImage (jpeg,
    png; decoded at 1/reduction size, see compressed_to_bgr)."""
    if hasattr(msg, 'format') and not hasattr(msg, 'encoding'):
        return compressed_to_bgr(msg, reduction=reduction)
    return image_to_bgr(msg)


def bgr_to_compressed(bgr: np.ndarray, header: Any, *, fmt: str = 'jpeg', quality: int = 90,
                      types: MessageTypes = RCLPY) -> Any:
    """CompressedImage (format 'jpeg' or 'png') of a uint8 (H, W, 3) BGR or (H, W) mono array."""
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
