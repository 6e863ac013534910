# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Depth and fisheye frames of a bag, paired by stamp, decoded for the calibration.

Built on launcher.bag_source.BagSource (its captures: one fisheye frame with the depth frames
stamped within the pairing tolerance); a long bag is thinned to at most max_captures spread over
its length.
"""
from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from guidance_nodes import topics
from guidance_nodes.launcher.bag_source import BagSource
from guidance_nodes.launcher.bag_source import FISHEYE_IMAGE_TOPICS
import msg_adapters as ma
import numpy as np


@dataclass(frozen=True)
class Frames:
    """One capture's images: depth in metres (NaN = no return) and the fisheye picture (BGR)."""

    stamp_ns: int
    depth_m: np.ndarray
    bgr: np.ndarray


def _nearest_depth(messages, stamp_ns: int):
    depth = [m for m in messages if m.topic == topics.DEPTH_IMAGE]
    return min(depth, key=lambda m: abs(m.stamp_ns - stamp_ns)) if depth else None


def paired_frames(source: BagSource, depth_scale: float, *, max_captures: int = 40,
                  pair_tolerance_s: float = 0.04) -> Iterator[Frames]:
    """Frames of up to max_captures captures spread evenly over the bag (both cameras present)."""
    total = max(source.fisheye_count, 1)
    step = max(1, -(-total // max_captures))   # ceil: keep at most max_captures
    store = ma.ROSBAGS.typestore
    for k, capture in enumerate(source.captures(pair_tolerance_s=pair_tolerance_s)):
        if not capture.has_fisheye or k % step:
            continue
        fisheye = next(m for m in capture.messages if m.topic in FISHEYE_IMAGE_TOPICS)
        depth = _nearest_depth(capture.messages, fisheye.stamp_ns)
        if depth is None or abs(depth.stamp_ns - fisheye.stamp_ns) > pair_tolerance_s * 1e9:
            continue
        depth_m = ma.depth_to_metres(store.deserialize_cdr(depth.data, depth.msgtype), depth_scale)
        bgr = ma.colour_image_to_bgr(store.deserialize_cdr(fisheye.data, fisheye.msgtype))
        yield Frames(fisheye.stamp_ns, depth_m, bgr)


def capture_count(bag: Path | str, max_captures: int = 40) -> tuple[BagSource, int]:
    """Return the bag's source and how many captures paired_frames will go through at most."""
    source = BagSource(bag)
    total = source.fisheye_count
    step = max(1, -(-max(total, 1) // max_captures))
    return source, -(-total // step)
