# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Thin a stream that comes far faster than a camera can, by stamps alone (no rclpy).

A flood (a driver gone wrong, a hostile publisher at 5x the camera rate) would keep floor_plane
busy with frames floor_expansion cannot follow: every depth frame is processed late, and a fisheye
frame whose depth frame was lost on the way waits for it and is answered without floor. While a
stream comes faster than max_rate_hz (over the last `window_s` of its stamps), FloodThrottle
keeps at most one frame per 1/max_rate_hz slot of stamp time. Slots are fixed on the time axis,
so floor_plane and floor_expansion, seeing the same stamps (the depth and fisheye frames of
synchronised captures), keep the same frames and drop the same ones: the two halves of a
capture go on together. Below max_rate_hz nothing is thinned (a burst of frames is kept).
"""
from __future__ import annotations

import collections

NS_PER_S = 1_000_000_000


class FloodThrottle:
    """admit(stamp_ns) for each frame of one stream, in arrival order."""

    def __init__(self, max_rate_hz: float, *, window_s: float = 1.0) -> None:
        if not max_rate_hz >= 0:
            raise ValueError(f'max_rate_hz must be >= 0, got {max_rate_hz}')
        self.max_frames = max_rate_hz * window_s
        self.slot_ns = int(NS_PER_S / max_rate_hz) if max_rate_hz > 0 else 0
        self.window_ns = int(window_s * NS_PER_S)
        self.skipped = 0
        self._seen: collections.deque[int] = collections.deque()
        self._last_slot: int | None = None

    def flooding(self) -> bool:
        """Tell whether the stream came faster than max_rate_hz over the last window."""
        return self.slot_ns > 0 and len(self._seen) > self.max_frames

    def admit(self, stamp_ns: int) -> bool:
        """Tell whether to keep this frame (False: skipped, counted)."""
        if self.slot_ns == 0:
            return True
        self._seen.append(stamp_ns)
        while self._seen and (self._seen[0] <= stamp_ns - self.window_ns
                              or self._seen[0] > stamp_ns):
            self._seen.popleft()       # out of the window (or from before time went back)
        slot = stamp_ns // self.slot_ns
        if self.flooding() and slot == self._last_slot:
            self.skipped += 1
            return False
        self._last_slot = slot
        return True


__all__ = ['FloodThrottle']
