# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Read a rosbag2 folder's input topics as serialized messages, grouped into captures.

    source = BagSource(path)          # BagError with a clear message for a missing/corrupt bag
    for capture in source.captures(): # in header-stamp order
        capture.stamp_ns, capture.messages   # [BagMessage(topic, msgtype, stamp_ns, data)],
                                             # fisheye last

A capture is one fisheye frame and every depth frame (and camera info) stamped up to the fisheye
stamp plus the pairing tolerance, so a node pairing by nearest stamp finds its partner in the same
capture. Frames after the last fisheye frame make one last capture without fisheye. Messages stay
CDR bytes (no conversion); stamps are read from the serialized header (guidance_nodes.bag_reading
reads the bag). A damaged bag replays as far as it can be read: `damage` says what was wrong
(set when the bag is opened or while its messages are read).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from dataclasses import field
import heapq
from pathlib import Path

from guidance_nodes import topics
from guidance_nodes.bag_reading import bag_info
from guidance_nodes.bag_reading import BagError
from guidance_nodes.bag_reading import BagMessage
from guidance_nodes.bag_reading import messages

DEPTH_TOPICS = (topics.DEPTH_IMAGE, topics.DEPTH_INFO)
FISHEYE_IMAGE_TOPICS = (topics.FISHEYE_IMAGE, topics.FISHEYE_COMPRESSED)   # raw preferred
_ORDER = {topics.DEPTH_INFO: 0, topics.FISHEYE_INFO: 0, topics.DEPTH_IMAGE: 1}   # fisheye image: 2
_REORDER_WINDOW_NS = 500_000_000     # header stamps may lag log time this much
_REORDER_MAX = 256                   # messages held back at most while sorting by stamp


@dataclass
class Capture:
    stamp_ns: int                        # the fisheye frame's stamp (last depth stamp without one)
    messages: list[BagMessage] = field(default_factory=list)
    has_fisheye: bool = False


class BagSource:
    """A replayable bag: its input topics, its rig.yaml and its captures."""

    def __init__(self, path: Path | str):
        self.path = Path(path)
        self.damage = ''
        info = bag_info(self.path, on_damage=self._damaged)
        self.topics = info.topics
        # log time of the first/last message
        self.start_ns, self.end_ns = info.start_ns, info.end_ns
        self.message_counts = counts = info.counts
        if topics.DEPTH_IMAGE not in self.topics:
            raise BagError(f'{self.path}: no {topics.DEPTH_IMAGE} in the bag '
                           f'(topics: {", ".join(sorted(self.topics)) or "none"})')
        present = ([t for t in FISHEYE_IMAGE_TOPICS if counts.get(t, 0) > 0]
                   or [t for t in FISHEYE_IMAGE_TOPICS if t in self.topics])
        if not present:
            raise BagError(
                f'{self.path}: no fisheye image ({" or ".join(FISHEYE_IMAGE_TOPICS)}) in the bag '
                f'(topics: {", ".join(sorted(self.topics))})')
        self.fisheye_topic = present[0]
        self.input_topics = tuple(t for t in (*DEPTH_TOPICS, self.fisheye_topic,
                                              topics.FISHEYE_INFO)
                                  if t in self.topics)
        rig = self.path / 'rig.yaml' if self.path.is_dir() else self.path.parent / 'rig.yaml'
        self.rig_file: Path | None = rig if rig.is_file() else None

    def _damaged(self, why: str) -> None:
        """
        Record what bag_reading said about the damage.

        Its reading says again what opening the bag said.
        """
        cause = why.split(';')[0]
        self.damage = (
            why if not self.damage or self.damage.startswith(cause) else f'{self.damage}; {why}'
        )

    def image_sizes(self) -> dict[str, tuple[int, int]]:
        """{image topic: (width, height) of its first frame} (a compressed one by its header)."""
        from msg_adapters import compressed_format
        from msg_adapters import declared_size
        sizes: dict[str, tuple[int, int]] = {}
        for topic in (topics.DEPTH_IMAGE, self.fisheye_topic):
            for message in messages(self.path, (topic,), on_damage=lambda _why: None):
                msg = message.msg
                try:
                    sizes[topic] = (declared_size(bytes(msg.data), compressed_format(msg.format))
                                    if hasattr(msg, 'format') else (int(msg.width),
                                                                    int(msg.height)))
                except (
                    Exception
                ):  # noqa: BLE001 - a frame that cannot be sized is said by the node
                    pass
                break
        return sizes

    @property
    def fisheye_count(self) -> int:
        return self.message_counts.get(self.fisheye_topic, 0)

    def captures(self, *, pair_tolerance_s: float = 0.04, max_captures: int
                 | None = None) -> Iterator[Capture]:
        """Yield captures in stamp order; BagError if the bag turns out corrupt while reading."""
        tolerance_ns = int(round(pair_tolerance_s * 1e9))
        # has its fisheye frame, waits for depth within tolerance
        pending: Capture | None = None
        current = Capture(stamp_ns=0)
        emitted = 0
        for msg in self._sorted_messages():
            if pending is not None and (msg.stamp_ns > pending.stamp_ns + tolerance_ns
                                        or msg.topic == self.fisheye_topic):
                yield self._finish(pending)
                emitted += 1
                pending = None
                if max_captures is not None and emitted >= max_captures:
                    return
            if msg.topic == self.fisheye_topic:
                current.messages.append(msg)
                current.stamp_ns, current.has_fisheye = msg.stamp_ns, True
                pending, current = current, Capture(stamp_ns=0)
            elif pending is not None:
                # a depth frame within tolerance after the fisheye frame
                pending.messages.append(msg)
            else:
                current.messages.append(msg)
                current.stamp_ns = msg.stamp_ns
        if pending is not None:
            yield self._finish(pending)
            emitted += 1
        if current.messages and (max_captures is None or emitted < max_captures):
            yield current

    @staticmethod
    def _finish(capture: Capture) -> Capture:
        """Fisheye frame last, so every depth frame it may pair with is already out."""
        capture.messages.sort(key=lambda m: m.topic in FISHEYE_IMAGE_TOPICS)
        return capture

    def _sorted_messages(self) -> Iterator[BagMessage]:
        """
        Yield the replayed topics in header-stamp order.

        Log order, sorted within a bounded window.
        """
        heap: list[tuple[int, int, int, BagMessage]] = []
        # log time - stamp of the first message: absorbs clock bases
        offset_ns: int | None = None
        for seq, msg in enumerate(messages(self.path, self.input_topics, deserialise=False,
                                           on_damage=self._damaged)):
            offset_ns = msg.log_ns - msg.stamp_ns if offset_ns is None else offset_ns
            heapq.heappush(heap, (msg.stamp_ns, _ORDER.get(msg.topic, 2), seq, msg))
            horizon_ns = msg.log_ns - offset_ns - _REORDER_WINDOW_NS
            while heap and (heap[0][0] < horizon_ns or len(heap) > _REORDER_MAX):
                yield heapq.heappop(heap)[3]
        while heap:
            yield heapq.heappop(heap)[3]


__all__ = ['BagError', 'BagMessage', 'BagSource', 'Capture']
