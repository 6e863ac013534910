# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Image <-> numpy: every encoding bit-exact, padded rows, big-endian, malformed messages."""
from __future__ import annotations

import sys

from msg_adapters import array_to_image
from msg_adapters import colour_image_to_bgr
from msg_adapters import depth_to_metres
from msg_adapters import image_to_array
from msg_adapters import make_header
from msg_adapters import MessageError
from msg_adapters import stamp_to_ns
import numpy as np
import pytest

RNG = np.random.default_rng(7)


def sample(encoding: str, height: int = 7, width: int = 5) -> np.ndarray:
    if encoding in ('16UC1', 'mono16'):
        return RNG.integers(0, 65536, (height, width)).astype(np.uint16)
    if encoding == '32FC1':
        arr = RNG.normal(2.0, 1.0, (height, width)).astype(np.float32)
        arr[0, 0] = np.nan
        return arr
    channels = {'bgr8': 3, 'rgb8': 3, 'bgra8': 4, 'rgba8': 4}.get(encoding, 1)
    shape = (height, width) if channels == 1 else (height, width, channels)
    return RNG.integers(0, 256, shape).astype(np.uint8)


def padded_image(types, arr: np.ndarray, encoding: str, pad: int, *, big: bool = False):
    """
    Return an Image whose rows carry `pad` junk bytes (as some drivers send).

    Optionally big-endian.
    """
    header = make_header(5, 'cam', types=types)
    height, width = arr.shape[:2]
    src = arr.astype(arr.dtype.newbyteorder('>')) if big else arr
    row = src.reshape(height, -1).view(np.uint8)
    junk = np.full((height, pad), 0xAB, np.uint8)
    data = np.concatenate([row, junk], axis=1).reshape(-1)
    return types.new('sensor_msgs/msg/Image', header=header, height=height, width=width,
                     encoding=encoding, is_bigendian=int(big), step=row.shape[1] + pad,
                     data=types.sequence(data, np.uint8))


@pytest.mark.parametrize('encoding', ['mono8', 'bgr8', 'rgb8', 'bgra8', '16UC1', 'mono16',
                                      '32FC1'])
def test_roundtrip_bit_exact(types, transport, encoding):
    arr = sample(encoding)
    msg = array_to_image(arr, encoding, make_header(123_000_000_456, 'cam', types=types),
                         types=types)
    assert msg.step == arr.shape[1] * arr.dtype.itemsize * (arr.shape[2] if arr.ndim == 3 else 1)
    back = image_to_array(transport(msg, types))
    assert back.dtype == arr.dtype and back.shape == arr.shape
    assert arr.tobytes() == back.tobytes()     # bit-exact, NaN payloads included
    assert stamp_to_ns(msg.header.stamp) == 123_000_000_456


@pytest.mark.parametrize('encoding', ['mono8', 'bgr8', '16UC1', '32FC1'])
@pytest.mark.parametrize('pad', [1, 3, 64])
def test_padded_step(types, transport, encoding, pad):
    arr = sample(encoding, 6, 9)
    back = image_to_array(transport(padded_image(types, arr, encoding, pad), types))
    assert arr.tobytes() == np.ascontiguousarray(back).tobytes()


@pytest.mark.parametrize('encoding', ['16UC1', '32FC1'])
def test_big_endian(types, transport, encoding):
    arr = sample(encoding, 4, 6)
    msg = padded_image(types, arr, encoding, 2, big=True)
    back = image_to_array(transport(msg, types))
    assert back.dtype.isnative and arr.tobytes() == back.tobytes()


def test_writes_big_endian_arrays_as_such(types):
    arr = sample('16UC1').astype('>u2')
    msg = array_to_image(arr, '16UC1', make_header(0, 'd', types=types), types=types)
    assert msg.is_bigendian == 1
    assert np.array_equal(image_to_array(msg), arr)
    assert image_to_array(msg).dtype.isnative


def test_reading_is_a_readonly_view(types):
    arr = sample('bgr8', 10, 12)
    msg = array_to_image(arr, 'bgr8', make_header(0, 'c', types=types), types=types)
    view = image_to_array(msg)
    assert not view.flags.writeable
    with pytest.raises(ValueError):
        view[0, 0, 0] = 1
    assert np.shares_memory(view, np.frombuffer(msg.data, np.uint8))


def test_writing_does_not_alias_for_rclpy():
    from msg_adapters import RCLPY
    arr = sample('mono8')
    msg = array_to_image(arr, 'mono8', make_header(0, 'c'), types=RCLPY)
    arr[:] = 0
    assert image_to_array(msg).any()


def test_non_contiguous_input(types):
    big = sample('bgr8', 20, 30)
    part = big[::2, 5:25]
    back = image_to_array(array_to_image(part, 'bgr8', make_header(0, 'c', types=types),
                                         types=types))
    assert np.array_equal(back, part)


def test_depth_to_metres(types):
    raw = np.array([[0, 1000], [2500, 65535]], np.uint16)
    msg = array_to_image(raw, '16UC1', make_header(0, 'd', types=types), types=types)
    depth_m = depth_to_metres(msg, 0.001)
    assert depth_m.dtype == np.float32 and np.isnan(depth_m[0, 0])
    np.testing.assert_allclose(depth_m[0, 1:], [1.0])
    np.testing.assert_allclose(depth_m[1], [2.5, 65.535], rtol=1e-6)
    metres = np.array([[np.nan, np.inf], [-1.0, 1.25]], np.float32)
    out = depth_to_metres(array_to_image(metres, '32FC1', make_header(0, 'd', types=types),
                                         types=types), 0.001)
    assert np.isnan(out[0]).all() and np.isnan(out[1, 0]) and out[1, 1] == np.float32(1.25)
    with pytest.raises(MessageError, match='bgr8'):
        depth_to_metres(array_to_image(sample('bgr8'), 'bgr8', make_header(0, 'd', types=types),
                                       types=types), 0.001)


@pytest.mark.parametrize('encoding', ['bgr8', 'rgb8', 'mono8'])
def test_colour_image_to_bgr(types, encoding):
    arr = sample(encoding)
    bgr = colour_image_to_bgr(array_to_image(arr, encoding, make_header(0, 'c', types=types),
                                             types=types))
    assert bgr.shape == (7, 5, 3) and bgr.dtype == np.uint8
    expected = {'bgr8': arr, 'rgb8': arr[..., ::-1],
                'mono8': np.repeat(arr[..., None], 3, axis=2)}[encoding]
    assert np.array_equal(bgr, expected)


def _image(types, **overrides):
    fields = {'header': make_header(0, 'c', types=types), 'height': 4, 'width': 5,
              'encoding': 'bgr8', 'is_bigendian': 0, 'step': 15,
              'data': types.sequence(np.zeros(60, np.uint8), np.uint8)}
    fields.update(overrides)
    return types.new('sensor_msgs/msg/Image', **fields)


@pytest.mark.parametrize('overrides, pattern', [
    ({'data': np.zeros(59, np.uint8)},
     r'data has 59 bytes, expected step x height = 15 x 4 = 60'),
    ({'step': 14, 'data': np.zeros(56, np.uint8)}, r'step 14 is smaller than a row .* = 15'),
    ({'encoding': 'yuv422'}, r"unsupported image encoding 'yuv422'"),
    ({'height': 5}, r'expected step x height = 15 x 5 = 75'),
])
def test_malformed(types, overrides, pattern):
    if 'data' in overrides:
        overrides['data'] = types.sequence(overrides['data'], np.uint8)
    with pytest.raises(MessageError, match=pattern):
        image_to_array(_image(types, **overrides))


def test_wrong_array_for_encoding(types):
    header = make_header(0, 'c', types=types)
    with pytest.raises(MessageError,
                       match=r'16UC1 needs a uint16 array of shape \(H, W\), got float32'):
        array_to_image(np.zeros((4, 4), np.float32), '16UC1', header, types=types)
    with pytest.raises(MessageError, match=r'bgr8 needs a uint8 array of shape \(H, W, 3\)'):
        array_to_image(np.zeros((4, 4), np.uint8), 'bgr8', header, types=types)
    with pytest.raises(MessageError, match='unsupported image encoding'):
        array_to_image(np.zeros((4, 4), np.uint8), 'jpeg', header, types=types)


def test_empty_image(types):
    msg = array_to_image(np.zeros((0, 0), np.uint16), '16UC1', make_header(0, 'c', types=types),
                         types=types)
    assert image_to_array(msg).shape == (0, 0)
    assert msg.is_bigendian == int(sys.byteorder == 'big')        # native uint16 samples


def test_rclpy_messages_keep_default_setters():
    from msg_adapters import ranges_to_scan
    from msg_adapters import RCLPY
    scan = ranges_to_scan(np.zeros(3), 0.0, 0.1, 20.0, make_header(0, 'f'), types=RCLPY)
    scan.range_max = np.float32(15.0)      # accepted, as on any rclpy message
    assert scan.range_max == 15.0
