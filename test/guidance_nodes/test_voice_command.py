# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Spoken commands: the freest sector, Front preferred, blocked first, hysteresis and repeats."""
from __future__ import annotations

import re

from guidance_nodes.voice_command import NO_FLOOR_COMMAND
from guidance_nodes.voice_command import VoiceCommander
from guidance_nodes.voice_command import VoiceOptions
import pytest

# check_contract.py's pattern for /guidance/command.
CONTRACT = re.compile(r'\b(Left|Front-left|Front|Front-right|Right) (1|3|7|15|max)\b')
S = 1_000_000_000   # one second in ns


def sectors(right=1.0, front_right=1.0, front=1.0, front_left=1.0, left=1.0) -> list[float]:
    """Distances in LaserScan order [Right, Front-right, Front, Front-left, Left]."""
    return [right, front_right, front, front_left, left]


def test_speaks_the_freest_sector_in_the_contract_words():
    v = VoiceCommander()
    said = v.update(sectors(right=2.0, front_right=2.0, front=2.5, front_left=6.0, left=20.0), 0)
    assert said == 'Left max'
    assert CONTRACT.search(said)


def test_front_wins_when_within_one_bin_of_the_best():
    v = VoiceCommander()
    assert v.update(sectors(front=10.0, left=20.0), 0) == 'Front 15'     # 15 vs max: one bin
    v = VoiceCommander()
    assert v.update(sectors(front=5.0, left=20.0, right=1.0, front_left=2.0, front_right=2.0),
                    0) == 'Left max'


def test_blocked_ahead_says_stop_first_then_the_best_way():
    v = VoiceCommander()
    said = v.update(sectors(front=0.8, front_left=2.0, left=6.5, front_right=1.0, right=0.5), 0)
    assert said == 'Stop, Front 1, Left 7'
    assert CONTRACT.search(said)
    # Front blocked is never 'preferred', even when the best is only one bin better.
    said = VoiceCommander().update(sectors(front=0.9, front_left=2.5, left=1.0, front_right=1.0,
                                           right=1.0), 0)
    assert said == 'Stop, Front 1, Front-left 3'


def test_blocked_all_round_is_just_stop():
    said = VoiceCommander().update(sectors(*[0.6] * 5), 0)
    assert said == 'Stop, Front 1'
    assert CONTRACT.search(said)


def test_no_floor_seen_anywhere_says_so_never_a_free_direction():
    v = VoiceCommander()
    said = v.update(sectors(0.0, 0.0, 0.0, 0.0, 0.0), 0)        # no floor evidence at all
    assert said == NO_FLOOR_COMMAND == 'Stop, Front 1, no floor seen'
    assert CONTRACT.search(said) and said.startswith('Stop, Front 1')
    # not repeated before due
    assert v.update(sectors(0.0, 0.0, 0.0, 0.0, 0.0), S // 10) is None
    assert v.update(sectors(0.0, 0.0, 0.0, 0.0, 0.0), 4 * S) == NO_FLOOR_COMMAND   # but when due
    # Floor seen, if only 0.2 m of it: that is a wall ahead, not 'no floor'.
    assert VoiceCommander().update(sectors(0.0, 0.0, 0.2, 0.0, 0.0), 0) == 'Stop, Front 1'
    # As soon as floor is seen again, the way is named again.
    assert v.update(sectors(front=6.0), 5 * S) == 'Front 7'


def test_changes_as_soon_as_the_distance_changes_bin():
    v = VoiceCommander()
    assert v.update(sectors(front=5.0), 0) == 'Front 7'
    assert v.update(sectors(front=8.0), S // 30) == 'Front 15'      # the very next frame
    assert v.update(sectors(front=0.5), 2 * S // 30).startswith('Stop, Front 1')


def test_hysteresis_keeps_a_wobbling_distance_from_flapping():
    v = VoiceCommander(options=VoiceOptions(bin_hysteresis_m=0.1, repeat_interval_s=100.0))
    assert v.update(sectors(front=2.95, left=1.0, right=1.0, front_left=1.0, front_right=1.0),
                    0) == 'Front 3'
    said = [v.update(sectors(front=d, left=1.0, right=1.0, front_left=1.0, front_right=1.0), i
                     * S // 30)
            for i, d in enumerate([3.05, 2.97, 3.08, 2.99, 3.02], start=1)]
    assert said == [None] * 5
    assert v.update(sectors(front=3.2, left=1.0, right=1.0, front_left=1.0, front_right=1.0),
                    S) == 'Front 7'


def test_equal_sectors_do_not_flap_the_spoken_one_stays():
    v = VoiceCommander(options=VoiceOptions(repeat_interval_s=100.0))
    assert v.update(sectors(front=2.0, right=20.0, left=12.0), 0) == 'Right max'
    # Left ties: Right stays
    assert v.update(sectors(front=2.0, right=20.0, left=20.0), S // 30) is None
    assert v.update(sectors(front=2.0, right=14.0, left=20.0), 2 * S // 30) == 'Left max'


def test_repeats_an_unchanged_command_only_when_due():
    v = VoiceCommander(options=VoiceOptions(repeat_interval_s=3.0))
    assert v.update(sectors(front=5.0), 0) == 'Front 7'
    assert [v.update(sectors(front=5.0), t) for t in (S, 2 * S, int(2.9
                                                                    * S))] == [None, None, None]
    assert v.update(sectors(front=5.0), 3 * S) == 'Front 7'
    assert v.update(sectors(front=5.0), 4 * S) is None
    assert v.current == 'Front 7'


def test_time_going_backwards_a_replay_restart_speaks_again():
    v = VoiceCommander()
    assert v.update(sectors(front=5.0), 10 * S) == 'Front 7'
    assert v.update(sectors(front=5.0), 1 * S) == 'Front 7'


def test_rejects_malformed_sector_distances():
    v = VoiceCommander()
    with pytest.raises(ValueError):
        v.update([1.0, 2.0], 0)
    with pytest.raises(ValueError):
        v.update(sectors(front=float('nan')), 0)
