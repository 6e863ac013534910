# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Confirmed doors -> 'Door <sector> <bin>', each door once (pure, no rclpy).

For example 'Door Front-right 3'.

The door_detection node publishes only confirmed doors, each marker with its track's id, which
stays the same while the door is tracked and is never reused. A door is announced once, the
first time it is seen within VoiceOptions.door_distance_m (7 m: the bins '1', '3', '7') in one
of the five sectors; its bin moves with the same hysteresis as the sectors' (a door wobbling at
7.0 m is not announced at 6.98 m and then taken back). Nearest doors are said first.
`spoken_commands` puts a capture's sector command and its door announcements in order: a way
blocked within 1 m is said before any door.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Sequence

from guidance_nodes.sectors import BIN_WORDS
from guidance_nodes.sectors import distance_bin
from guidance_nodes.sectors import SECTOR_BOUNDS_DEG
from guidance_nodes.sectors import SECTOR_NAMES
from guidance_nodes.voice_command import hysteresis_bin
from guidance_nodes.voice_command import VoiceCommander
from guidance_nodes.voice_command import VoiceOptions
import numpy as np

# an id not seen for this long is forgotten (a restarted door node counts afresh)
FORGET_S = 10.0
ANNOUNCEMENT_PREFIX = 'Door '


def is_announcement(text: str) -> bool:
    """Tell whether text is a door announcement, not a sector command."""
    return text.startswith(ANNOUNCEMENT_PREFIX)


@dataclass(frozen=True)
class DoorSighting:
    """A confirmed door of one capture: its track id and centre in user_footprint."""

    track_id: int
    x_m: float
    y_m: float

    @property
    def distance_m(self) -> float:
        return math.hypot(self.x_m, self.y_m)

    @property
    def bearing_deg(self) -> float:
        return math.degrees(math.atan2(self.y_m, self.x_m))


def sector_of(bearing_deg: float) -> int | None:
    """
    Return the index into SECTOR_NAMES of the sector holding the bearing.

    Edges go to the first; None behind.
    """
    for i, (low, high) in enumerate(SECTOR_BOUNDS_DEG):
        if low <= bearing_deg <= high:
            return i
    return None


class DoorAnnouncer:
    """Stateful: feed it each capture's confirmed doors; it says which to announce now."""

    def __init__(self, *, options: VoiceOptions = VoiceOptions()) -> None:
        self.options = options
        self._reset()

    def _reset(self) -> None:
        self._bins: dict[int, int] = {}          # track id -> its distance bin (with hysteresis)
        self._seen_ns: dict[int, int] = {}       # track id -> stamp it was last seen
        self._announced: set[int] = set()
        self._last_stamp_ns: int | None = None

    def update(self, doors: Sequence[DoorSighting], stamp_ns: int) -> list[str]:
        """Return the announcements due for these doors (nearest first), each id announced once."""
        if self._last_stamp_ns is not None and stamp_ns < self._last_stamp_ns - int(
            FORGET_S * 1e9
        ):
            self._reset()                        # time went far back: a new replay
        self._last_stamp_ns = stamp_ns
        limit_bin = distance_bin(self.options.door_distance_m)
        due = []
        for door in sorted(doors, key=lambda d: d.distance_m):
            self._seen_ns[door.track_id] = stamp_ns
            b = hysteresis_bin(door.distance_m, self._bins.get(door.track_id),
                               self.options.bin_hysteresis_m)
            self._bins[door.track_id] = b
            sector = sector_of(door.bearing_deg)
            if (
                    door.track_id in self._announced or sector is None
                    or door.distance_m > self.options.door_distance_m or b > limit_bin):
                continue
            self._announced.add(door.track_id)
            due.append(f'{ANNOUNCEMENT_PREFIX}{SECTOR_NAMES[sector]} {BIN_WORDS[b]}')
        self._forget(stamp_ns)
        return due

    def _forget(self, stamp_ns: int) -> None:
        old = [i for i, seen in self._seen_ns.items() if stamp_ns - seen > FORGET_S * 1e9]
        for i in old:
            del self._seen_ns[i]
            self._bins.pop(i, None)
            self._announced.discard(i)


def spoken_commands(commander: VoiceCommander, announcer: DoorAnnouncer, distances_m: np.ndarray,
                    doors: Sequence[DoorSighting], stamp_ns: int) -> list[str]:
    """
    Return what to publish for one capture, in order.

    The sector command when due, then the doors; a way blocked within 1 m is said first even when
    its command is not due again yet.
    """
    command = commander.update(distances_m, stamp_ns)
    announcements = announcer.update(doors, stamp_ns)
    if announcements and command is None and commander.blocked:
        command = commander.say_again(stamp_ns)
    return ([command] if command is not None else []) + announcements
