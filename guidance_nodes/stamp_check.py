# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Header stamps a node must not take.

Zero, negative, duplicated, out of order, far ahead (no rclpy).

Every output carries its input's stamp and captures pair by stamp, so a frame stamped 0, one
stamped before the last frame of its stream or a year ahead would pair with nothing or with the
wrong frame, and a stamp far in the past would make the pairing caches forget what they hold
(time went back). `StampCheck.check` says why a stamp is refused (a Failure; the node answers
nothing for it and counts it on /diagnostics), None when it is fine. One StampCheck per stream.

A stream that goes back in time and then keeps going forward from there (a driver restarted
with another clock, a new recording) is taken again after `restart_frames` such frames in a row.
"""
from __future__ import annotations

from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason

NS_PER_S = 1_000_000_000
DAY_S = 86_400.0


def _seconds(ns: int) -> str:
    return f'{ns / NS_PER_S:.3f} s'


class StampCheck:
    """The stamps of one input stream (/fisheye/image_raw, ...) as a node receives them."""

    def __init__(self, *, max_ahead_s: float = DAY_S, restart_frames: int = 5) -> None:
        self.max_ahead_ns = int(max_ahead_s * NS_PER_S)
        self.restart_frames = int(restart_frames)
        self.last_ns: int | None = None        # the newest stamp taken
        self._behind: list[int] = []           # consecutive stamps refused as older, in order

    def check(self, stamp_ns: int, now_ns: int | None = None) -> Failure | None:
        """
        None when the frame stamped stamp_ns may be taken (then it is the stream's newest).

        now_ns is the node's clock (None or 0: unknown, e.g. sim time before /clock).
        """
        stamp_ns = int(stamp_ns)
        if stamp_ns == 0:
            return Failure(Reason.STAMP_ZERO, 'frame stamped 0 (no time): not used')
        if stamp_ns < 0:
            return Failure(Reason.STAMP_NEGATIVE, f'frame stamped {_seconds(stamp_ns)} '
                           f'(before 1970): not used')
        if now_ns and stamp_ns > now_ns + self.max_ahead_ns:
            ahead_days = (stamp_ns - now_ns) / NS_PER_S / DAY_S
            return Failure(Reason.STAMP_AHEAD, f'frame stamped {ahead_days:.1f} days ahead of the '
                           f'clock ({_seconds(stamp_ns)}): not used')
        last = self.last_ns
        if last is not None and stamp_ns == last:
            return Failure(Reason.STAMP_DUPLICATE, f'frame stamped {_seconds(stamp_ns)} again '
                           f'(a duplicate of the previous frame): not used')
        if last is not None and stamp_ns < last and not self._restarted(stamp_ns):
            return Failure(Reason.STAMP_OUT_OF_ORDER, f'frame stamped {_seconds(stamp_ns)}, '
                           f'{(last - stamp_ns) / 1e6:.0f} ms before the previous one: not used')
        self.last_ns = stamp_ns
        self._behind.clear()
        return None

    def _restarted(self, stamp_ns: int) -> bool:
        """Tell whether the stream went on from an earlier time for restart_frames in a row."""
        if self._behind and stamp_ns <= self._behind[-1]:
            self._behind.clear()
        self._behind.append(stamp_ns)
        return len(self._behind) >= self.restart_frames


__all__ = ['StampCheck']
