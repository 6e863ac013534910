# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""CompressedImage: png bit-exact, jpeg close, unknown formats and corrupt data refused."""
from __future__ import annotations

from msg_adapters import array_to_image
from msg_adapters import bgr_to_compressed
from msg_adapters import colour_image_to_bgr
from msg_adapters import compressed_to_bgr
from msg_adapters import declared_size
from msg_adapters import make_header
from msg_adapters import MessageError
import numpy as np
import pytest


def picture() -> np.ndarray:
    """Return a smooth colour picture: jpeg keeps smooth content close."""
    v, u = np.mgrid[0:48, 0:64]
    return np.stack([u * 4, v * 5, (u + v) * 2], axis=2).astype(np.uint8)


def test_png_bit_exact(types, transport):
    bgr = np.random.default_rng(1).integers(0, 256, (30, 40, 3)).astype(np.uint8)
    msg = bgr_to_compressed(bgr, make_header(9, 'fisheye', types=types), fmt='png', types=types)
    assert msg.format == 'png'
    assert np.array_equal(colour_image_to_bgr(transport(msg, types)), bgr)


def test_jpeg_close(types, transport):
    bgr = picture()
    msg = bgr_to_compressed(bgr, make_header(9, 'fisheye', types=types), fmt='jpeg', quality=95,
                            types=types)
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
        bgr_to_compressed(np.zeros((4, 4, 3), np.float32), make_header(0, 'f', types=types),
                          types=types)


def test_compressed_images_decode_reduced_and_raw_ones_at_full_size():
    image = np.zeros((96, 128, 3), np.uint8)
    image[:, 64:] = (30, 140, 220)
    header = make_header(1_700_000_000_000_000_000, 'fisheye_optical_frame')
    jpeg = bgr_to_compressed(image, header, quality=95)
    assert colour_image_to_bgr(jpeg).shape == (96, 128, 3)
    half = colour_image_to_bgr(jpeg, reduction=2)
    assert half.shape == (48, 64, 3)
    # away from the edge
    assert np.abs(half.astype(int) - image[::2, ::2]).max(axis=2)[:, [10, 50]].max() < 12
    assert compressed_to_bgr(bgr_to_compressed(image, header, fmt='png'),
                             reduction=4).shape == (24, 32, 3)
    assert colour_image_to_bgr(array_to_image(image, 'bgr8', header),
                               reduction=2).shape == (96, 128, 3)
    with pytest.raises(MessageError, match='reduction'):
        compressed_to_bgr(jpeg, reduction=3)
    jpeg.data = b'\x00' * 20
    with pytest.raises(MessageError):
        colour_image_to_bgr(jpeg, reduction=2)


def _claiming(width: int, height: int) -> bytes:
    """
    Return a tiny real JPEG whose frame header claims width x height.

    As a hostile sender makes it.
    """
    data = bytearray(bgr_to_compressed(picture(), make_header(1, 'f')).data)
    sof = data.find(b'\xff\xc0')
    data[sof + 5:sof + 9] = height.to_bytes(2, 'big') + width.to_bytes(2, 'big')
    return bytes(data)


def test_the_declared_size_is_read_from_the_header_without_decoding(types):
    assert declared_size(_claiming(30000, 30000), 'jpeg') == (30000, 30000)
    for fmt in ('jpeg', 'png'):
        msg = bgr_to_compressed(picture(), make_header(1, 'f', types=types), fmt=fmt, types=types)
        assert declared_size(np.asarray(msg.data, np.uint8), fmt) == (64, 48)
    for bad, fmt in ((b'\xff\xd8\xff\xd9', 'jpeg'), (b'not a jpeg', 'jpeg'),
                     (b'\x89PNG\r\n\x1a\n', 'png')):
        with pytest.raises(MessageError, match='no|does not start'):
            declared_size(bad, fmt)


def test_an_image_of_another_size_than_expected_is_never_decoded(types, monkeypatch):
    import cv2
    decodes = []
    real_imdecode = cv2.imdecode
    monkeypatch.setattr(cv2, 'imdecode', lambda *a: decodes.append(1) or real_imdecode(*a))
    huge = types.new('sensor_msgs/msg/CompressedImage', header=make_header(1, 'f', types=types),
                     format='jpeg',
                     data=types.sequence(np.frombuffer(_claiming(30000, 30000), np.uint8),
                                         np.uint8))
    with pytest.raises(MessageError, match='30000x30000 px, the rig says 64x48: not decoded'):
        colour_image_to_bgr(huge, expected_size=(64, 48))
    assert not decodes
    empty = array_to_image(np.zeros((0, 0, 3), np.uint8), 'bgr8', make_header(1, 'f', types=types),
                           types=types)
    with pytest.raises(MessageError, match='0x0 px, the rig says 64x48'):
        colour_image_to_bgr(empty, expected_size=(64, 48))
    good = bgr_to_compressed(picture(), make_header(1, 'f', types=types), types=types)
    assert colour_image_to_bgr(good, expected_size=(64, 48), reduction=2).shape == (24, 32, 3)
