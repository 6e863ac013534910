"""Approximate-time pairing of two stamped streams: a bounded cache searched by stamp (no rclpy).

A node keeps the messages of one stream in a StampCache and, for each message of the other
stream, asks for the exact stamp first and else the nearest one within the tolerance
(INTERFACE.md: hardware-synchronised captures share a stamp; unpaired ones must still pair).
"""
from __future__ import annotations

import bisect
from dataclasses import dataclass, field
from typing import Callable, Generic, Iterator, Sequence, TypeVar

T = TypeVar('T')


class StampCache(Generic[T]):
    """Up to `capacity` items keyed by integer stamp_ns, oldest stamp evicted first.

    `dropped` counts items that left without being taken: evicted by capacity or discarded as
    older than a given stamp. Putting an item at a stamp already held replaces it (not dropped).
    A stamp more than `rewind_ns` older than the newest held means time went back (the next bag
    of a replay, a clock reset): the cache forgets everything first, as the old items would
    otherwise outlive every new one.
    """

    def __init__(self, tolerance_ns: int, capacity: int, *, rewind_ns: int = 1_000_000_000) -> None:
        if tolerance_ns < 0:
            raise ValueError(f'tolerance_ns must be >= 0, got {tolerance_ns}')
        if capacity < 1:
            raise ValueError(f'capacity must be >= 1, got {capacity}')
        self.tolerance_ns = int(tolerance_ns)
        self.capacity = int(capacity)
        self.rewind_ns = int(rewind_ns)
        self.dropped = 0
        self._stamps: list[int] = []       # sorted
        self._items: dict[int, T] = {}

    def __len__(self) -> int:
        return len(self._stamps)

    def __contains__(self, stamp_ns: object) -> bool:
        return stamp_ns in self._items

    def __iter__(self) -> Iterator[tuple[int, T]]:
        """(stamp_ns, item) in stamp order."""
        return ((s, self._items[s]) for s in list(self._stamps))

    def put(self, stamp_ns: int, item: T) -> None:
        """Store item at stamp_ns; evicts the oldest stamp when over capacity."""
        stamp_ns = int(stamp_ns)
        if self._stamps and stamp_ns < self._stamps[-1] - self.rewind_ns:
            self.dropped += len(self._stamps)
            self.clear()
        if stamp_ns not in self._items:
            bisect.insort(self._stamps, stamp_ns)
        self._items[stamp_ns] = item
        while len(self._stamps) > self.capacity:
            del self._items[self._stamps.pop(0)]
            self.dropped += 1

    def nearest(self, stamp_ns: int) -> tuple[int, T] | None:
        """(stamp, item) held at stamp_ns, else the nearest within tolerance (earlier on a tie)."""
        stamp_ns = int(stamp_ns)
        if stamp_ns in self._items:
            return stamp_ns, self._items[stamp_ns]
        i = bisect.bisect_left(self._stamps, stamp_ns)
        candidates = [s for s in self._stamps[max(i - 1, 0):i + 1]
                      if abs(s - stamp_ns) <= self.tolerance_ns]
        if not candidates:
            return None
        best = min(candidates, key=lambda s: (abs(s - stamp_ns), s))
        return best, self._items[best]

    def pop_exact(self, stamp_ns: int) -> T | None:
        """Remove and return the item at exactly stamp_ns, None when there is none."""
        stamp_ns = int(stamp_ns)
        if stamp_ns not in self._items:
            return None
        self._stamps.pop(bisect.bisect_left(self._stamps, stamp_ns))
        return self._items.pop(stamp_ns)

    def pop_nearest(self, stamp_ns: int) -> tuple[int, T] | None:
        """nearest(stamp_ns), removed from the cache."""
        found = self.nearest(stamp_ns)
        if found is not None:
            self.pop_exact(found[0])
        return found

    def discard_older(self, stamp_ns: int) -> int:
        """Drop items stamped before stamp_ns - tolerance_ns (they can no longer pair); count them."""
        cut = bisect.bisect_left(self._stamps, int(stamp_ns) - self.tolerance_ns)
        for s in self._stamps[:cut]:
            del self._items[s]
        del self._stamps[:cut]
        self.dropped += cut
        return cut

    def latest(self) -> tuple[int, T] | None:
        """(stamp, item) with the largest stamp, None when empty."""
        return (self._stamps[-1], self._items[self._stamps[-1]]) if self._stamps else None

    def clear(self) -> None:
        """Forget every item (not counted as dropped)."""
        self._stamps.clear()
        self._items.clear()


def seconds_to_ns(seconds: float) -> int:
    """A tolerance parameter in seconds (pair_tolerance_s) as integer nanoseconds."""
    return int(round(float(seconds) * 1e9))


@dataclass(frozen=True)
class Backlog(Generic[T]):
    """What a side-branch node does with its pending captures now."""

    newest: T | None                          # the newest ready one: answer it
    skipped: list[T] = field(default_factory=list)   # ready or waiting, but older than newest: drop
    waiting: list[T] = field(default_factory=list)   # not ready, newer than newest: keep


def newest_ready(pending: Sequence[T], stamp_of: Callable[[T], int], is_ready: Callable[[T], bool]) -> Backlog[T]:
    """Split pending captures (any order) so that only the newest ready one is answered.

    A node off the critical path that fell behind answers the present and drops what is older
    (a late answer is of no use and catching up keeps it behind); it never answers out of order.
    """
    ordered = sorted(pending, key=stamp_of)
    ready_at = [i for i, item in enumerate(ordered) if is_ready(item)]
    if not ready_at:
        return Backlog(None, [], ordered)
    last = ready_at[-1]
    return Backlog(ordered[last], ordered[:last], ordered[last + 1:])


class StampThrottle:
    """Admit at most max_rate_hz frames per second of stamp time (0: every frame).

    By stamps, not by arrival, so a replay decides the same way at any speed. A frame is
    admitted when it is at least 0.9 periods after the last admitted one (stamps jitter), or
    when time went back (a new bag, a restarted driver).
    """

    _SLACK = 0.9

    def __init__(self, max_rate_hz: float):
        if not max_rate_hz >= 0:
            raise ValueError(f'max_rate_hz must be >= 0, got {max_rate_hz}')
        self.period_ns = int(1e9 / max_rate_hz) if max_rate_hz > 0 else 0
        self._last_ns: int | None = None
        self.skipped = 0

    def admit(self, stamp_ns: int) -> bool:
        last = self._last_ns
        if last is None or stamp_ns < last or stamp_ns - last >= self._SLACK * self.period_ns:
            self._last_ns = stamp_ns
            return True
        self.skipped += 1
        return False


__all__ = ['Backlog', 'StampCache', 'StampThrottle', 'newest_ready', 'seconds_to_ns']
