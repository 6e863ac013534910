# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The replay's progress bar and summary."""
from __future__ import annotations

import io

from guidance_nodes.launcher.progress import ProgressBar
from guidance_nodes.launcher.progress import ReplayStats
from guidance_nodes.launcher.progress import summary_text


class _Tty(io.StringIO):

    def isatty(self) -> bool:
        return True


def test_the_summary_says_what_came_in_what_was_answered_and_what_was_dropped():
    stats = ReplayStats(bag='walk', captures_in=4, answered=3, dropped=1,
                        dropped_stamps_ns=[1_500_000_000],
                        latencies_s=[0.1, 0.2, 0.3], wall_s=2.0,
                        recorded={'/guidance/sectors': 3, '/doors/poses': 0},
                        restarts={'guidance': 1, 'overlay': 0})
    text = summary_text(stats)
    assert 'walk: 4 captures in, 3 answered, 1 dropped, 1.5 captures/s' in text
    assert 'mean 200 ms, median 200 ms' in text
    assert 'DROPPED 1 captures' in text and '1.500' in text
    assert (
        'nothing on /doors/poses' in text and 'node restarts: guidance 1' in text
        and 'overlay' not in text)


def test_the_bar_redraws_in_place_on_a_terminal_and_prints_plain_lines_otherwise():
    tty, pipe = _Tty(), io.StringIO()
    bars = [ProgressBar(10, label='walk', stream=tty), ProgressBar(10, label='walk', stream=pipe)]
    for done in range(1, 11):
        for bar in bars:
            bar._last_draw_s = 0.0          # as if time had passed between captures
            bar.update(ReplayStats(bag='walk', captures_in=done, answered=done, wall_s=1.0))
    for bar in bars:
        bar.finish()
    assert (
        tty.getvalue().count('\r') == 10
        and '[##############################] 10/10' in tty.getvalue())
    lines = pipe.getvalue().splitlines()
    assert (
        len(lines) == 10 and lines[-1] == 'walk: 10/10 captures, answered 10, dropped 0'
        and '\r' not in pipe.getvalue())
