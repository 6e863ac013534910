"""CompressedImage: png bit-exact, jpeg close, unknown formats and corrupt data refused."""
from __future__ import annotations

import numpy as np
import pytest

from msg_adapters import MessageError, bgr_to_compressed, colour_image_to_bgr, make_header


def picture() -> np.ndarray:
    """A smooth colour picture (jpeg keeps smooth content close)."""
    v, u = np.mgrid[0:48, 0:64]
    return np.stack([u * 4, v * 5, (u + v) * 2], axis=2).astype(np.uint8)


def test_png_bit_exact(types, transport):
    bgr = np.random.default_rng(1).integers(0, 256, (30, 40, 3)).astype(np.uint8)
    msg = bgr_to_compressed(bgr, make_header(9, 'fisheye', types=types), fmt='png', types=types)
    assert msg.format == 'png'
    assert np.array_equal(colour_image_to_bgr(transport(msg, types)), bgr)


def test_jpeg_close(types, transport):
    bgr = picture()
    msg = bgr_to_compressed(bgr, make_header(9, 'fisheye', types=types), fmt='jpeg', quality=95, types=types)
    assert msg.format == 'jpeg'
    back = colour_image_to_bgr(transport(msg, types))
    assert back.shape == bgr.shape
    assert np.abs(back.astype(int) - bgr).mean() < 3.0


def test_image_transport_format_string(types):
    msg = bgr_to_compressed(picture(), make_header(0, 'f', types=types), types=types)
    msg.format = 'bgr8; jpeg compressed bgr8'
    assert colour_image_to_bgr(msg).shape == (48, 64, 3)


def test_malformed(types):
    msg = bgr_to_compressed(picture(), make_header(0, 'f', types=types), fmt='png', types=types)
    msg.format = 'webp'
    with pytest.raises(MessageError, match="unsupported compressed image format 'webp'"):
        colour_image_to_bgr(msg)
    msg.format = 'png'
    msg.data = types.sequence(np.arange(100, dtype=np.uint8), np.uint8)
    with pytest.raises(MessageError, match='cannot decode 100 bytes of compressed png'):
        colour_image_to_bgr(msg)
    msg.data = types.sequence(np.zeros(0, np.uint8), np.uint8)
    with pytest.raises(MessageError, match='no data'):
        colour_image_to_bgr(msg)
    with pytest.raises(MessageError, match='uint8'):
        bgr_to_compressed(np.zeros((4, 4, 3), np.float32), make_header(0, 'f', types=types), types=types)
