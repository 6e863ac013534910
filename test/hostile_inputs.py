"""Test-only: fisheye frames that carry no picture, as a hostile user or a broken camera sends them.

    for kind, bgr in unusable_frames(good_bgr, rng):   # each kind of issue 16, point 1
        ...
    jpeg = damaged_jpeg(good_bgr, flips=300, rng=rng)  # JPEG bytes with bits flipped in the scan data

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
GARBAGE_FLIPS = (100, 1000)     # bit flips in a JPEG's scan data that always decode to garbage


def _jpeg_scan_start(data: np.ndarray) -> int:
    """The byte after the JPEG's start-of-scan marker (FF DA) and its header."""
    hits = np.flatnonzero((data[:-1] == 0xFF) & (data[1:] == 0xDA))
    return int(hits[0]) + 2 + int(data[hits[0] + 2]) * 256 + int(data[hits[0] + 3])


def damaged_jpeg(bgr: np.ndarray, *, flips: int, rng: np.random.Generator) -> bytes:
    """The frame as a JPEG with `flips` random bits flipped in its scan data (headers intact)."""
    ok, encoded = cv2.imencode('.jpg', bgr, [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY])
    assert ok
    data = encoded.reshape(-1).copy()
    start = _jpeg_scan_start(data)
    where = rng.integers(start, data.size - 2, flips)
    data[where] ^= (np.uint8(1) << rng.integers(0, 8, flips).astype(np.uint8))
    return data.tobytes()


def decoded(jpeg: bytes) -> np.ndarray:
    """A JPEG decoded as the nodes decode it (libjpeg warnings on stderr for damaged data)."""
    bgr = cv2.imdecode(np.frombuffer(jpeg, np.uint8), cv2.IMREAD_COLOR)
    assert bgr is not None
    return bgr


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
    yield 'grey noise', cv2.cvtColor(rng.integers(0, 256, shape[:2], dtype=np.uint8), cv2.COLOR_GRAY2BGR)
    noise = rng.integers(0, 256, shape, dtype=np.uint8)
    yield 'jpeg of noise', cv2.imdecode(cv2.imencode('.jpg', noise, [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY])[1], 1)
    yield 'xor-ed bytes', bgr ^ rng.integers(0, 256, shape, dtype=np.uint8)
    flipped = bgr.copy().reshape(-1)
    where = rng.integers(0, flipped.size, flipped.size // 2)
    flipped[where] ^= (np.uint8(1) << rng.integers(0, 8, where.size).astype(np.uint8))
    yield 'half the bytes bit-flipped', flipped.reshape(shape)
    for flips in GARBAGE_FLIPS:
        yield f'jpeg with {flips} bits flipped', decoded(damaged_jpeg(bgr, flips=flips, rng=rng))


__all__ = ['GARBAGE_FLIPS', 'damaged_jpeg', 'decoded', 'unusable_frames']
