# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Test-only.

Fisheye frames that carry no picture, as a hostile user or a broken camera sends them.

    for kind, bgr in unusable_frames(good_bgr, rng):   # each kind of issue 16, point 1
        ...
    jpeg = damaged_jpeg(good_bgr, flips=300,
                        rng=rng)  # JPEG bytes with bits flipped in the scan data

Every kind here is refused by image_check on every bundled bag frame (test_image_check.py): black
and white frames, a lens cap and a blinding light with sensor noise, flat grey, i.i.d. noise
(uniform, Gaussian, grey, JPEG-compressed), a raw frame with every byte XOR-ed with noise or
half its bytes bit-flipped, and JPEGs with 100 or 1000 flipped bits (decode garbage).
"""
from __future__ import annotations

from collections.abc import Iterator

import cv2
import numpy as np

JPEG_QUALITY = 90
CHANGED_LEVELS = 30             # a pixel the damage moved more than this in a channel is changed
GARBAGE_FLIPS = (100, 1000)     # bit flips in a JPEG's scan data that always decode to garbage


def _jpeg_scan_start(data: np.ndarray) -> int:
    """Return the offset just past the JPEG's start-of-scan marker (FF DA) and its header."""
    hits = np.flatnonzero((data[:-1] == 0xFF) & (data[1:] == 0xDA))
    return int(hits[0]) + 2 + int(data[hits[0] + 2]) * 256 + int(data[hits[0] + 3])


def damaged_jpeg(bgr: np.ndarray, *, flips: int, rng: np.random.Generator) -> bytes:
    """
    Encode the frame as a JPEG with `flips` random bits flipped in its scan data.

    The headers are left intact.
    """
    ok, encoded = cv2.imencode('.jpg', bgr, [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY])
    assert ok
    data = encoded.reshape(-1).copy()
    start = _jpeg_scan_start(data)
    where = rng.integers(start, data.size - 2, flips)
    data[where] ^= (np.uint8(1) << rng.integers(0, 8, flips).astype(np.uint8))
    return data.tobytes()


def decoded(jpeg: bytes) -> np.ndarray:
    """Decode a JPEG as the nodes decode it (libjpeg warnings on stderr for damaged data)."""
    bgr = cv2.imdecode(np.frombuffer(jpeg, np.uint8), cv2.IMREAD_COLOR)
    assert bgr is not None
    return bgr


def damaged_and_clean(bgr: np.ndarray, *, flips: int,
                      rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Decode the frame's JPEG with `flips` flipped bits, then the same JPEG undamaged."""
    damaged = decoded(damaged_jpeg(bgr, flips=flips, rng=rng))
    return damaged, decoded(damaged_jpeg(bgr, flips=0, rng=rng))


def changed_share(damaged: np.ndarray, clean: np.ndarray, circle: np.ndarray) -> float:
    """Return the share of the lens circle the damage moved by more than CHANGED_LEVELS."""
    moved = cv2.absdiff(damaged, clean).max(axis=2) > CHANGED_LEVELS
    return np.count_nonzero(moved & circle) / circle.sum()


def unusable_frames(bgr: np.ndarray, rng: np.random.Generator) -> Iterator[tuple[str, np.ndarray]]:
    """(kind, frame of bgr's size) for every kind of frame that carries no picture."""
    shape = bgr.shape
    yield 'black', np.zeros(shape, np.uint8)
    yield 'lens cap', rng.integers(0, 6, shape, dtype=np.uint8)
    yield 'saturated', np.full(shape, 255, np.uint8)
    yield 'blinded', rng.integers(248, 256, shape, dtype=np.uint8)
    yield 'grey', np.full(shape, 128, np.uint8)
    yield 'noise', rng.integers(0, 256, shape, dtype=np.uint8)
    yield 'gaussian noise', np.clip(128 + rng.normal(0, 40, shape), 0, 255).astype(np.uint8)
    yield 'grey noise', cv2.cvtColor(rng.integers(0, 256, shape[:2], dtype=np.uint8),
                                     cv2.COLOR_GRAY2BGR)
    noise = rng.integers(0, 256, shape, dtype=np.uint8)
    yield 'jpeg of noise', cv2.imdecode(cv2.imencode('.jpg', noise, [cv2.IMWRITE_JPEG_QUALITY,
                                                                     JPEG_QUALITY])[1], 1)
    yield 'xor-ed bytes', bgr ^ rng.integers(0, 256, shape, dtype=np.uint8)
    flipped = bgr.copy().reshape(-1)
    where = rng.integers(0, flipped.size, flipped.size // 2)
    flipped[where] ^= (np.uint8(1) << rng.integers(0, 8, where.size).astype(np.uint8))
    yield 'half the bytes bit-flipped', flipped.reshape(shape)
    for flips in GARBAGE_FLIPS:
        yield f'jpeg with {flips} bits flipped', decoded(damaged_jpeg(bgr, flips=flips, rng=rng))


__all__ = ['GARBAGE_FLIPS', 'damaged_jpeg', 'decoded', 'unusable_frames']


# -- messages: what a hostile publisher sends the graph (rclpy messages)
# -------------------------------
def _header(stamp_ns: int, frame_id: str):
    from msg_adapters import make_header
    return make_header(stamp_ns, frame_id)


def _compressed(data: bytes, stamp_ns: int, fmt: str = 'jpeg'):
    from sensor_msgs.msg import CompressedImage
    return CompressedImage(header=_header(stamp_ns, 'fisheye_optical_frame'), format=fmt,
                           data=data)


def _raw(bgr: np.ndarray, stamp_ns: int, encoding: str = 'bgr8'):
    from msg_adapters import array_to_image
    return array_to_image(bgr, encoding, _header(stamp_ns, 'fisheye_optical_frame'))


def claiming_jpeg(width: int, height: int) -> bytes:
    """Return a 700-byte JPEG whose frame header claims width x height pixels."""
    data = bytearray(cv2.imencode('.jpg', np.full((16, 16, 3), 90, np.uint8))[1].tobytes())
    sof = data.find(b'\xff\xc0')
    data[sof + 5:sof + 9] = height.to_bytes(2, 'big') + width.to_bytes(2, 'big')
    return bytes(data)


def unusable_messages(bgr: np.ndarray,
                      rng: np.random.Generator) -> Iterator[tuple[str, str, object]]:
    """
    (kind, topic, message factory stamp -> msg) of fisheye frames without a picture.

    JPEG garbage as the compressed frame it is, the others as raw bgr8 frames.
    """
    from guidance_nodes import topics
    for kind, frame in unusable_frames(bgr, rng):
        if kind.startswith('jpeg with'):
            jpeg = damaged_jpeg(bgr, flips=int(kind.split()[2]), rng=rng)
            yield (
                kind, topics.FISHEYE_COMPRESSED, lambda stamp, jpeg=jpeg: _compressed(jpeg, stamp),
            )
        else:
            yield kind, topics.FISHEYE_IMAGE, lambda stamp, frame=frame: _raw(frame, stamp)


def misfit_fisheye_messages(rig_size: tuple[int, int],
                            rng: np.random.Generator) -> Iterator[tuple[str, str, object]]:
    """
    (kind, topic, factory) of fisheye frames that are not the rig's image.

    0x0, half size, a JPEG claiming 30000x30000, bytes that are no JPEG, a PNG of another size.
    """
    from guidance_nodes import topics
    width, height = rig_size
    yield '0x0 image', topics.FISHEYE_IMAGE, lambda s: _raw(np.zeros((0, 0, 3), np.uint8), s)
    yield (
        'half-size image', topics.FISHEYE_IMAGE,
        lambda s: _raw(np.zeros((height // 2, width // 2, 3), np.uint8), s),)
    yield (
        'jpeg claiming 30000x30000', topics.FISHEYE_COMPRESSED,
        lambda s: _compressed(claiming_jpeg(30000, 30000), s),)
    junk = rng.integers(0, 256, 5000, dtype=np.uint8).tobytes()
    yield (
        'bytes that are no jpeg', topics.FISHEYE_COMPRESSED,
        lambda s: _compressed(b'\xff\xd8' + junk, s),)
    png = cv2.imencode('.png', np.zeros((64, 64, 3), np.uint8))[1].tobytes()
    yield 'png of 64x64', topics.FISHEYE_COMPRESSED, lambda s: _compressed(png, s, 'png')


def misfit_depth_messages(rig_size: tuple[int, int]) -> Iterator[tuple[str, object]]:
    """
    (kind, factory stamp -> Image) of depth frames that are not the rig's.

    0x0, a quarter size, colour.
    """
    from msg_adapters import array_to_image
    width, height = rig_size

    def depth(array, encoding):
        return lambda s: array_to_image(array, encoding, _header(s, 'camera_depth_optical_frame'))
    yield '0x0 depth', depth(np.zeros((0, 0), np.uint16), '16UC1')
    yield 'quarter-size depth', depth(np.full((height // 2, width // 2), 1500, np.uint16), '16UC1')
    yield 'colour on the depth topic', depth(np.zeros((height, width, 3), np.uint8), 'rgb8')


def misfit_camera_infos(intrinsics) -> Iterator[tuple[str, object]]:
    """(kind, factory stamp -> CameraInfo) of camera_info that does not fit the rig."""
    from msg_adapters import camera_info_from_rig

    def info(**changes):
        def make(stamp):
            msg = camera_info_from_rig(intrinsics, _header(stamp, intrinsics.frame_id))
            for name, value in changes.items():
                setattr(msg, name, value)
            return msg
        return make
    k = list(camera_info_from_rig(intrinsics, _header(1, 'x')).k)
    d = list(camera_info_from_rig(intrinsics, _header(1, 'x')).d)
    yield 'wrong size', info(width=intrinsics.width // 2, height=intrinsics.height // 2)
    yield 'negative fx', info(k=[-abs(k[0]) - 1.0] + k[1:])
    yield 'nan distortion', info(d=[float('nan')] * max(1, len(d)))
