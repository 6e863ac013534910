# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Replay progress on the terminal (stderr) and the summary at the end of a replay."""
from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field
import sys
import time
from typing import TextIO

import numpy as np

RESEND_AFTER_S = 2.0   # lockstep: a capture still unanswered after this is published once more
LAST_CHARS = 160       # of a rejection's last message in the summary


@dataclass
class ReplayStats:
    """What one bag's replay did: captures in, answered by /guidance/sectors, dropped, timing."""

    bag: str
    captures_in: int = 0
    answered: int = 0
    dropped: int = 0
    dropped_stamps_ns: list[int] = field(default_factory=list)
    # lockstep captures published a second time
    resent: int = 0
    latencies_s: list[float] = field(default_factory=list)   # capture published -> its sectors
    wall_s: float = 0.0
    recorded: dict[str, int] | None = None                   # {topic: messages} when --record
    interrupted: bool = False
    restarts: dict[str, int] = field(default_factory=dict)   # node restarts so far
    # stamp -> perf_counter when first published
    sent_s: dict[int, float] = field(default_factory=dict)
    # wall clock, to match files written meanwhile
    started_unix_s: float = 0.0
    ended_unix_s: float = 0.0
    # (node, topic, code) -> (inputs rejected, the last reason), from /diagnostics
    rejected: dict[tuple[str, str, str], tuple[int, str]] = field(default_factory=dict)
    # the bag is damaged: where reading stopped and why
    damage: str = ''

    @property
    def captures_per_s(self) -> float:
        return self.answered / self.wall_s if self.wall_s > 0 else 0.0

    def latency_ms(self, statistic: str) -> float:
        """'mean', 'median' or 'p95' of capture -> sectors latency in ms (NaN without answers)."""
        if not self.latencies_s:
            return float('nan')
        values = np.asarray(self.latencies_s) * 1e3
        return float({'mean': np.mean,
                      'median': np.median}.get(statistic, lambda v: np.percentile(v, 95))(values))


def summary_text(stats: ReplayStats) -> str:
    lines = [
        f'{stats.bag}: {stats.captures_in} captures in, {stats.answered} answered, '
        f'{stats.dropped} dropped, {stats.captures_per_s:.1f} captures/s over {stats.wall_s:.1f} s'
    ]
    if stats.latencies_s:
        lines.append(
            f'  capture -> /guidance/sectors latency: mean {stats.latency_ms("mean"):.0f} ms, '
            f'median {stats.latency_ms("median"):.0f} ms, p95 {stats.latency_ms("p95"):.0f} ms')
    if stats.resent:
        lines.append(
            f'  {stats.resent} captures unanswered after {RESEND_AFTER_S:.0f} s were published'
            ' once more')
    if stats.dropped:
        shown = ', '.join(f'{s / 1e9:.3f}' for s in stats.dropped_stamps_ns[:10])
        more = ' ...' if stats.dropped > 10 else ''
        lines.append(
            f'  DROPPED {stats.dropped} captures (no /guidance/sectors in time), stamps [s]:'
            f' {shown}{more}')
    if stats.recorded is not None:
        total = sum(stats.recorded.values())
        silent = [t for t, n in stats.recorded.items() if n == 0]
        lines.append(f'  recorded {total} messages on {len(stats.recorded) - len(silent)} topics'
                     + (f'; nothing on {", ".join(silent)}' if silent else ''))
    if stats.rejected:
        total = sum(count for count, _text in stats.rejected.values())
        lines.append(f'  REJECTED {total} inputs (by node, topic and reason):')
        for (node, topic, code), (count, text) in sorted(stats.rejected.items()):
            where = f'{node} {topic}' if topic != '-' else node
            last = ' '.join(text.split())[:LAST_CHARS]
            lines.append(f'    {where}: {code} x {count} (last: {last})')
    if stats.damage:
        lines.append(f'  DAMAGED BAG: {stats.damage}')
    restarted = {name: n for name, n in stats.restarts.items() if n}
    if restarted:
        lines.append('  node restarts: ' + ', '.join(f'{name} {n}' for name,
                                                     n in restarted.items()))
    if stats.interrupted:
        lines.append('  interrupted before the end of the bag')
    return '\n'.join(lines)


class ProgressBar:
    """A one-line bar redrawn in place on a terminal; plain lines every 10 % otherwise."""

    def __init__(self, total: int, *, label: str, stream: TextIO = sys.stderr, width: int = 30):
        self.total, self.label, self.stream, self.width = max(total, 1), label, stream, width
        self._tty = hasattr(stream, 'isatty') and stream.isatty()
        self._last_draw_s = 0.0
        self._last_decile = -1

    def update(self, stats: ReplayStats) -> None:
        done = stats.captures_in
        if self._tty:
            now = time.monotonic()
            if now - self._last_draw_s < 0.1 and done < self.total:
                return
            self._last_draw_s = now
            filled = int(self.width * min(done, self.total) / self.total)
            bar = '#' * filled + '-' * (self.width - filled)
            self.stream.write(
                f'\r{self.label} [{bar}] {done}/{self.total} answered {stats.answered} '
                f'dropped {stats.dropped} {stats.captures_per_s:.1f}/s ')
            self.stream.flush()
        else:
            decile = 10 * min(done, self.total) // self.total
            if decile != self._last_decile:
                self._last_decile = decile
                print(f'{self.label}: {done}/{self.total} captures, answered {stats.answered}, '
                      f'dropped {stats.dropped}', file=self.stream, flush=True)

    def finish(self) -> None:
        if self._tty:
            self.stream.write('\n')
            self.stream.flush()
