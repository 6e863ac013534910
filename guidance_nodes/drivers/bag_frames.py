# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
A FrameSource that replays one camera of a rosbag2 folder in place of the hardware.

With it, `guidance-launch live` runs end to end on a machine without cameras: the drivers read
a recorded walk instead of a device (parameter replay_bag) and everything downstream is live.

Timing: the bag loops forever on a schedule tied to the host clock, so that two drivers
replaying the same bag in two processes agree. Loop k starts at host time k * period_ns (a
multiple of the loop period, counted from the Unix epoch); a frame with bag stamp s is due at
k * period_ns + (s - first_ns) and is stamped with that due time. Frames that shared a stamp in
the bag (a hardware-synchronised capture) therefore share it again, across processes.
"""
from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
import time

from guidance_nodes import topics
from guidance_nodes.bag_reading import bag_info
from guidance_nodes.bag_reading import BagError
from guidance_nodes.bag_reading import deserialise_cdr
from guidance_nodes.bag_reading import messages
from guidance_nodes.drivers.frame_check import MILLIMETRE_M
from guidance_nodes.drivers.source import SourceUnavailable
import numpy as np
import yaml

CAMERA_TOPICS = {'depth': (topics.DEPTH_IMAGE,),
                 'fisheye': (topics.FISHEYE_IMAGE, topics.FISHEYE_COMPRESSED)}   # raw preferred
_DEFAULT_GAP_NS = 100_000_000
_MAX_SLEEP_S = 0.05   # sleep in slices so a stop request is never far away


class BagFrameSource:
    """Frames of camera 'depth' (uint16 mm) or 'fisheye' (BGR uint8) from a bag, looped."""

    def __init__(self, bag: str | Path, *, camera: str) -> None:
        if camera not in CAMERA_TOPICS:
            raise ValueError(f'camera must be depth or fisheye, got {camera!r}')
        self.bag, self.camera = Path(bag), camera
        self.name = f'replay of {self.bag} ({camera})'
        self.warnings: list[str] = []
        self.topic = ''
        self.first_ns = 0
        self.period_ns = 0
        self._depth_scale = MILLIMETRE_M
        self._frames: Iterator[tuple[int, str, bytes]] | None = None
        self._opened = False

    # -- FrameSource -------------------------------------------------------------------------
    def open(self) -> None:  # noqa: A003  (the FrameSource interface's method)
        if not (self.bag / 'metadata.yaml').is_file():
            raise SourceUnavailable(
                f'no bag {self.bag} to replay (not a rosbag2 folder with metadata.yaml)'
            )
        try:
            self._scan()
        except BagError as err:
            raise SourceUnavailable(f'cannot read the bag {self.bag}: {err}') from None
        self._opened = True
        self._frames = None   # opened lazily in the reading thread (sqlite3 is per thread)

    def read(self) -> tuple[int, np.ndarray]:
        if not self._opened:
            raise SourceUnavailable(f'{self.name} is not open')
        if self._frames is None:
            self._frames = self._schedule()
        try:
            due_ns, msgtype, data = next(self._frames)
        except StopIteration:
            raise SourceUnavailable(f'{self.name}: the bag has no frames left') from None
        except Exception as err:   # noqa: BLE001 - a bag that breaks while being read
            self._frames = None
            raise SourceUnavailable(
                f'{self.name}: reading failed: {type(err).__name__}: {err}'
            ) from None
        _sleep_until(due_ns)
        return due_ns, self._decode(msgtype, data)

    def close(self) -> None:
        frames, self._frames = self._frames, None
        if frames is not None:
            frames.close()

    # -- internals ---------------------------------------------------------------------------
    def _scan(self) -> None:
        """Pick the topic, and fix the loop schedule from the image stamps of both cameras."""
        counts = bag_info(self.bag).counts
        present = [t for t in CAMERA_TOPICS[self.camera] if counts.get(t, 0) > 0]
        if not present:
            raise SourceUnavailable(
                f'the bag {self.bag} has no {" or ".join(CAMERA_TOPICS[self.camera])} '
                'frames to replay')
        self.topic = present[0]
        image_topics = {topics.DEPTH_IMAGE, topics.FISHEYE_IMAGE, topics.FISHEYE_COMPRESSED}
        stamps: dict[str, list[int]] = {t: [] for t in image_topics}
        for message in messages(self.bag, image_topics, deserialise=False):
            stamps[message.topic].append(message.stamp_ns)
        every = np.unique(np.concatenate([np.asarray(v, np.int64) for v in stamps.values() if v]))
        # the busiest camera sets the gap after the last frame
        leading = max(stamps.values(), key=len)
        gaps = np.diff(np.unique(np.asarray(leading, np.int64)))
        gap_ns = int(np.median(gaps)) if gaps.size else _DEFAULT_GAP_NS
        self.first_ns = int(every[0])
        self.period_ns = int(every[-1] - every[0]) + max(gap_ns, 1)
        self._depth_scale = _bag_depth_scale(self.bag)

    def _schedule(self) -> Iterator[tuple[int, str, bytes]]:
        """(due host time, msgtype, CDR bytes) forever, starting with the loop now running."""
        now_ns = time.time_ns()
        loop = now_ns // self.period_ns
        skip_before_ns = now_ns - loop * self.period_ns   # this loop's frames already past
        while True:
            for message in messages(self.bag, (self.topic,), deserialise=False):
                offset_ns = message.stamp_ns - self.first_ns
                if offset_ns < skip_before_ns:
                    continue
                yield loop * self.period_ns + offset_ns, message.msgtype, message.data
            loop, skip_before_ns = loop + 1, 0

    def _decode(self, msgtype: str, data: bytes) -> np.ndarray:
        from msg_adapters import colour_image_to_bgr
        from msg_adapters import depth_to_metres
        from msg_adapters import image_to_array
        msg = deserialise_cdr(data, msgtype)
        if self.camera == 'fisheye':
            return np.array(colour_image_to_bgr(msg))
        if msg.encoding in ('16UC1', 'mono16') and abs(self._depth_scale - MILLIMETRE_M) < 1e-12:
            return np.array(image_to_array(msg), dtype=np.uint16)   # already millimetres: exact
        depth_m = depth_to_metres(msg, self._depth_scale)
        valid = np.isfinite(depth_m)
        mm = np.rint(np.where(valid, depth_m, 0.0) / MILLIMETRE_M)
        return np.where(valid, np.clip(mm, 1, np.iinfo(np.uint16).max), 0).astype(np.uint16)


def _bag_depth_scale(bag: Path) -> float:
    """depth.depth_scale of the bag's own rig.yaml (the contract's default without one)."""
    try:
        data = yaml.safe_load((bag / 'rig.yaml').read_text())
        return float(data['depth'].get('depth_scale', MILLIMETRE_M))
    except (OSError, TypeError, KeyError, AttributeError, ValueError, yaml.YAMLError):
        return MILLIMETRE_M


def _sleep_until(due_ns: int) -> None:
    while True:
        left_s = (due_ns - time.time_ns()) * 1e-9
        if left_s <= 0:
            return
        time.sleep(min(left_s, _MAX_SLEEP_S))
