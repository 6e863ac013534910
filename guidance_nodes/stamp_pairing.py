# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Approximate-time pairing of stamped streams.

The per-capture rules of every pairing node (no rclpy).

A StampCache holds the messages of one stream, searched by stamp: exact first, else the nearest
within the tolerance (INTERFACE.md: hardware-synchronised captures share a stamp; unpaired ones
must still pair). CapturePairing holds a node's pending captures and one StampCache per input,
and says which captures to answer now, with which inputs: every capture is answered once (or,
in a side branch, skipped behind a newer one), after input_wait_s at the latest.
"""
from __future__ import annotations

import bisect
from dataclasses import dataclass
from dataclasses import field
import time
from typing import Any, Callable, Generic, Iterable, Iterator, Mapping, Sequence, TypeVar

T = TypeVar('T')
C = TypeVar('C')


class StampCache(Generic[T]):
    """
    Up to `capacity` items keyed by integer stamp_ns, oldest stamp evicted first.

    `dropped` counts items that left without being taken: evicted by capacity or discarded as
    older than a given stamp. Putting an item at a stamp already held replaces it (not dropped).
    A stamp more than `rewind_ns` older than the newest held means time went back (the next bag
    of a replay, a clock reset): the cache forgets everything first, as the old items would
    otherwise outlive every new one.
    """

    def __init__(self, tolerance_ns: int, capacity: int, *,
                 rewind_ns: int = 1_000_000_000) -> None:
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
        """
        Drop items stamped before stamp_ns - tolerance_ns and count them.

        They can no longer pair.
        """
        cut = bisect.bisect_left(self._stamps, int(stamp_ns) - self.tolerance_ns)
        for s in self._stamps[:cut]:
            del self._items[s]
        del self._stamps[:cut]
        self.dropped += cut
        return cut

    def latest(self) -> tuple[int, T] | None:
        """(stamp, item) with the largest stamp, None when empty."""
        return (self._stamps[-1], self._items[self._stamps[-1]]) if self._stamps else None

    def period_ns(self, intervals: int = 4) -> int | None:
        """
        Return the stream's frame period.

        The shortest of the last few intervals between held stamps (a dropped frame lengthens one,
        never shortens it); None with fewer than two stamps.
        """
        recent = self._stamps[-intervals - 1:]
        return min(b - a for a, b in zip(recent, recent[1:])) if len(recent) > 1 else None

    def clear(self) -> None:
        """Forget every item (not counted as dropped)."""
        self._stamps.clear()
        self._items.clear()


def seconds_to_ns(seconds: float) -> int:
    """Convert a tolerance parameter in seconds (pair_tolerance_s) to integer nanoseconds."""
    return int(round(float(seconds) * 1e9))


@dataclass(frozen=True)
class Backlog(Generic[T]):
    """What a side-branch node does with its pending captures now."""

    newest: T | None                          # the newest ready one: answer it
    # ready or waiting, but older than newest: drop
    skipped: list[T] = field(default_factory=list)
    waiting: list[T] = field(default_factory=list)   # not ready, newer than newest: keep


def newest_ready(pending: Sequence[T], stamp_of: Callable[[T], int],
                 is_ready: Callable[[T], bool]) -> Backlog[T]:
    """
    Split pending captures (any order) so that only the newest ready one is answered.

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
    """
    Admit at most max_rate_hz frames per second of stamp time (0: every frame).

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


Match = tuple[int, Any]   # (stamp_ns, item) of an input paired with a capture
Needs = Callable[[Any, Mapping[str, 'Match | None']], Iterable[str]]


@dataclass(frozen=True)
class Input:
    """One input stream the captures pair with, and how a capture waits for it."""

    name: str
    capacity: int                 # messages kept (StampCache capacity)
    # an inexact match counts once a later stamp shows no closer one will come
    settle: bool = False
    # paired at exactly the stamp of this (earlier) input's match, not the capture's
    via: str | None = None
    # how long a capture waits for it (None: the pairing's input_wait_s)
    wait_s: float | None = None
    # a capture still without it when its wait is over is dropped, not answered
    required: bool = False


@dataclass(frozen=True)
class Pending(Generic[C]):
    """A capture waiting for its inputs."""

    stamp_ns: int
    capture: C
    arrived_s: float              # on the pairing's clock


@dataclass(frozen=True)
class Answer(Generic[C]):
    """A capture to answer now and the inputs it pairs with."""

    stamp_ns: int
    capture: C
    arrived_s: float
    matches: Mapping[str, Match | None]
    waited_out: bool = False        # answered because its wait was over, not because all came
    missing: tuple[str, ...] = ()   # inputs it waited for in vain (answered without them)

    def get(self, name: str) -> Any:
        """Return the item of input `name` paired with this capture, None when there is none."""
        found = self.matches[name]
        return None if found is None else found[1]


@dataclass(frozen=True)
class Poll(Generic[C]):
    """What a node does now: each capture leaves the pending ones in exactly one of these lists."""

    answers: list[Answer[C]] = field(default_factory=list)     # answer these, in stamp order
    # side branch: older than the newest ready
    skipped: list[Pending[C]] = field(default_factory=list)
    throttled: list[Answer[C]] = field(default_factory=list)   # over max_rate_hz: not answered
    dropped: list[Pending[C]] = field(default_factory=list)    # a required input never came


_DROPPED = 'dropped'
_NEXT_FRAME_SLACK = 0.9   # a stream's next frame may come up to 10 % of a period early (jitter)


class CapturePairing(Generic[C]):
    """
    A node's pending captures and input caches: which captures to answer now, with what.

    A capture waits for the inputs that `needs(capture, matches)` names (default: all) until each
    is matched or its wait is over; then it is answered with what there is (Answer.waited_out, and
    Answer.missing says what did not come), or dropped when a required input did not come. The
    critical path answers every ready capture; a side branch (newest_only) answers only the newest
    ready one and skips the older ones: a late answer is of no use and catching up would keep it
    behind. At most max_rate_hz answers per second of stamp time are admitted (StampThrottle).
    After the wait a
    settling input's unsettled match is taken. At most max_pending captures wait (None: no bound):
    beyond that the oldest is dropped (`dropped_overflow`; a flood must not pile up captures).
    `clock` gives monotonic seconds (a fake one in tests).
    """

    def __init__(self, inputs: Sequence[Input], *, tolerance_ns: int, input_wait_s: float,
                 needs: Needs | None = None, newest_only: bool = False, max_rate_hz: float = 0.0,
                 max_pending: int | None = None, clock: Callable[[],
                                                                 float] = time.monotonic) -> None:
        names = [inp.name for inp in inputs]
        if len(set(names)) != len(names):
            raise ValueError(f'input names must differ, got {names}')
        for i, inp in enumerate(inputs):
            if inp.via is not None and inp.via not in names[:i]:
                raise ValueError(
                    f'input {inp.name} pairs via {inp.via!r}, which must be declared before it'
                )
        if not input_wait_s >= 0:
            raise ValueError(f'input_wait_s must be >= 0, got {input_wait_s}')
        self.inputs = tuple(inputs)
        self.caches = {inp.name: StampCache(tolerance_ns, inp.capacity) for inp in inputs}
        self.input_wait_s = float(input_wait_s)
        self.newest_only = newest_only
        self.max_pending = max_pending
        self.throttle = StampThrottle(max_rate_hz)
        self._by_name = {inp.name: inp for inp in inputs}
        self._needs: Needs = needs or (lambda _capture, _matches: names)
        self._clock = clock
        self._pending: list[Pending[C]] = []
        self._counts = dict.fromkeys(('answered', 'answered_after_wait', 'skipped_behind',
                                      'dropped_without_input', 'dropped_overflow'), 0)

    def __len__(self) -> int:
        """Count the captures pending."""
        return len(self._pending)

    def put(self, name: str, stamp_ns: int, item: Any) -> None:
        """Hold an input message of stream `name` (decoded as the node needs it)."""
        self.caches[name].put(stamp_ns, item)

    def add(self, stamp_ns: int, capture: C) -> list[Pending[C]]:
        """
        Add a capture to answer.

        It arrives now (pending in stamp order, equal stamps in arrival order). Returns the pending
        captures dropped to keep at most max_pending (the oldest by arrival).
        """
        bisect.insort(self._pending, Pending(int(stamp_ns), capture, self._clock()),
                      key=lambda p: p.stamp_ns)
        overflow: list[Pending[C]] = []
        while self.max_pending is not None and len(self._pending) > self.max_pending:
            oldest = min(range(len(self._pending)), key=lambda i: self._pending[i].arrived_s)
            overflow.append(self._pending.pop(oldest))
        self._counts['dropped_overflow'] += len(overflow)
        return overflow

    def discard(self, stamp_ns: int, capture: C) -> bool:
        """Forget a pending capture (its node dropped it); False when it is not pending."""
        for i, pending in enumerate(self._pending):
            if pending.stamp_ns == stamp_ns and pending.capture is capture:
                del self._pending[i]
                return True
        return False

    def poll(self) -> Poll[C]:
        """Take out of the pending captures those to answer, skip or drop now."""
        now = self._clock()
        decided = [(p, self._decide(p, now)) for p in self._pending]
        dropped = [p for p, d in decided if d is _DROPPED]
        live = [(p, d) for p, d in decided if d is not _DROPPED]
        skipped: list[Pending[C]] = []
        if self.newest_only:
            backlog = newest_ready(live, stamp_of=lambda pd: pd[0].stamp_ns,
                                   is_ready=lambda pd: pd[1] is not None)
            ready = [] if backlog.newest is None else [backlog.newest[1]]
            skipped = [p for p, _ in backlog.skipped]
            self._pending = [p for p, _ in backlog.waiting]
        else:
            ready = [d for _, d in live if d is not None]
            self._pending = [p for p, d in live if d is None]
        answers: list[Answer[C]] = []
        throttled: list[Answer[C]] = []
        for answer in ready:
            (answers if self.throttle.admit(answer.stamp_ns) else throttled).append(answer)
        self._counts['answered'] += len(answers)
        self._counts['answered_after_wait'] += sum(a.waited_out for a in answers)
        self._counts['skipped_behind'] += len(skipped)
        self._counts['dropped_without_input'] += len(dropped)
        return Poll(answers, skipped, throttled, dropped)

    def counts(self) -> dict[str, int]:
        """
        For /diagnostics.

        Captures answered (of them after a wait), skipped behind a newer one, dropped for want of a
        required input or over max_pending, skipped by max_rate_hz, and pending now.
        """
        return {**self._counts, 'skipped_by_max_rate': self.throttle.skipped,
                'pending': len(self._pending)}

    def matches(self, stamp_ns: int, *, settled_only: bool = True) -> dict[str, Match | None]:
        """
        Each input's match for a capture stamp.

        Exact, else the nearest within tolerance; a settling input's only once settled (unless
        settled_only is False); a `via` input's at exactly the stamp of its key input's match (the
        outputs of one depth frame share its stamp: the nearest would be the previous frame's while
        this frame's is still on its way).
        """
        found: dict[str, Match | None] = {}
        for inp in self.inputs:
            cache = self.caches[inp.name]
            if inp.via is not None:
                key = found[inp.via]
                found[inp.name] = (
                    None if key is None or key[0] not in cache else cache.nearest(key[0])
                )
                continue
            match = cache.nearest(stamp_ns)
            if (
                    match is not None and inp.settle and settled_only
                    and not self._settled(inp.name, stamp_ns, match[0])):
                match = None
            found[inp.name] = match
        return found

    def _settled(self, name: str, stamp_ns: int, match_ns: int) -> bool:
        """
        No closer match can come (a stream's messages arrive in stamp order).

        It is exact; or the stream already holds a stamp at or after the capture's; or its next
        frame, due a period after its newest, would be further from the capture than the match. The
        last rule makes an earlier match as good as a later one: without it a depth frame 20-35 ms
        before its fisheye frame waited for a later one that might never come (issue 16, point 6).
        """
        cache = self.caches[name]
        latest = cache.latest()[0]
        if match_ns == stamp_ns or latest >= stamp_ns:
            return True
        period = cache.period_ns()
        return (
            period is not None
            and latest + _NEXT_FRAME_SLACK * period - stamp_ns > stamp_ns - match_ns)

    def _decide(self, pending: Pending[C], now: float) -> Answer[C] | str | None:
        """Its Answer when it is to be answered now, None while it waits, _DROPPED."""
        matches = self.matches(pending.stamp_ns)
        late = [name for name in self._needs(pending.capture, matches) if matches[name] is None]
        if not late:
            return Answer(pending.stamp_ns, pending.capture, pending.arrived_s, matches)
        overdue = {name for name in late if now - pending.arrived_s >= self._wait_s(name)}
        if any(self._by_name[name].required for name in overdue):
            return _DROPPED
        if len(overdue) < len(late):
            return None
        matches = self.matches(pending.stamp_ns, settled_only=False)
        missing = tuple(name for name in late if matches[name] is None)
        return Answer(pending.stamp_ns, pending.capture, pending.arrived_s, matches, True, missing)

    def _wait_s(self, name: str) -> float:
        wait_s = self._by_name[name].wait_s
        return self.input_wait_s if wait_s is None else wait_s


__all__ = ['Answer', 'Backlog', 'CapturePairing', 'Input', 'Match', 'Pending', 'Poll',
           'StampCache',
           'StampThrottle', 'newest_ready', 'seconds_to_ns']
