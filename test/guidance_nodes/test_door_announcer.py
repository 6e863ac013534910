# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Door announcements.

Each confirmed door once, in the contract's words, after a blocked way, with the sectors'
hysteresis, without disturbing the sector commands.
"""
from __future__ import annotations

import math
import re

from guidance_nodes.door_announcer import DoorAnnouncer
from guidance_nodes.door_announcer import DoorSighting
from guidance_nodes.door_announcer import sector_of
from guidance_nodes.door_announcer import spoken_commands
from guidance_nodes.voice_command import VoiceCommander
from guidance_nodes.voice_command import VoiceOptions

S = 1_000_000_000
DOOR = re.compile(r'^Door (Left|Front-left|Front|Front-right|Right) (1|3|7)$')
OPEN = [1.0, 1.0, 10.0, 1.0, 1.0]          # Front 15 (LaserScan order: Right .. Left)
BLOCKED = [0.5, 1.0, 0.8, 2.0, 6.5]        # 'Stop, Front 1, Left 7'


def _at(track_id: int, distance_m: float, bearing_deg: float) -> DoorSighting:
    b = math.radians(bearing_deg)
    return DoorSighting(track_id, distance_m * math.cos(b), distance_m * math.sin(b))


def test_a_door_confirmed_once_is_said_once_in_the_contract_words():
    announcer = DoorAnnouncer()
    said = [announcer.update([_at(7, 2.9 - 0.1 * k, -30.0)], k * S // 15) for k in range(20)]
    assert said[0] == ['Door Front-right 3'] and DOOR.match(said[0][0])
    assert all(s == [] for s in said[1:])


def test_only_doors_within_7_m_and_in_a_sector_are_announced():
    announcer = DoorAnnouncer()
    assert announcer.update([_at(1, 9.0, 0.0), _at(2, 3.0, 120.0)], 0) == []
    assert announcer.update([_at(1, 6.5, 0.0), _at(2, 2.8, 120.0)], S) == ['Door Front 7']


def test_nearest_door_first():
    said = DoorAnnouncer().update([_at(1, 5.0, 40.0), _at(2, 0.9, -70.0)], 0)
    assert said == ['Door Right 1', 'Door Front-left 7']


def test_the_seven_metre_edge_has_the_sectors_hysteresis():
    announcer = DoorAnnouncer(options=VoiceOptions(bin_hysteresis_m=0.1))
    assert announcer.update([_at(3, 7.05, 0.0)], 0) == []
    # still '15': within the margin
    assert announcer.update([_at(3, 6.95, 0.0)], S // 15) == []
    assert announcer.update([_at(3, 7.04, 0.0)], 2 * S // 15) == []
    assert announcer.update([_at(3, 6.85, 0.0)], 3 * S // 15) == ['Door Front 7']


def test_sector_edges():
    assert sector_of(0.0) == 2 and sector_of(18.0) == 2 and sector_of(18.5) == 3
    assert sector_of(-90.0) == 0 and sector_of(90.0) == 4 and sector_of(95.0) is None


def test_a_blocked_way_is_said_before_the_door():
    commander, announcer = VoiceCommander(), DoorAnnouncer()
    assert spoken_commands(commander, announcer, BLOCKED, [], 0) == ['Stop, Front 1, Left 7']
    # 0.5 s later the command is not due again, but a door comes: the blocked way first.
    said = spoken_commands(commander, announcer, BLOCKED, [_at(4, 2.0, 60.0)], S // 2)
    assert said == ['Stop, Front 1, Left 7', 'Door Left 3']
    # The same capture that changes the command says it once, then the door.
    said = spoken_commands(commander, announcer, [0.5, 1.0, 0.7, 2.5, 1.0], [_at(5, 2.5, 30.0)], S)
    assert said == ['Stop, Front 1, Front-left 3', 'Door Front-left 3']


def test_a_door_neither_repeats_nor_resets_the_sector_command():
    commander = VoiceCommander(options=VoiceOptions(repeat_interval_s=3.0, bin_hysteresis_m=0.1))
    announcer = DoorAnnouncer()
    assert spoken_commands(commander, announcer, OPEN, [], 0) == ['Front 15']
    assert spoken_commands(commander, announcer, OPEN, [_at(6, 4.0, 10.0)],
                           S // 15) == ['Door Front 7']
    # Not blocked: no command before the door; and none after it (the command has not changed).
    # about the 15 m edge
    wobble = [[1.0, 1.0, d, 1.0, 1.0] for d in (15.05, 14.95, 15.08, 14.93)]
    said = [spoken_commands(commander, announcer, w, [_at(6, 4.0 - 0.07 * k, 10.0)], (k + 2)
                            * S // 15)
            for k, w in enumerate(wobble)]
    assert said == [[], [], [], []]
    # due again on time
    assert spoken_commands(commander, announcer, OPEN, [], 3 * S) == ['Front 15']


def test_ids_are_forgotten_after_a_while():
    announcer = DoorAnnouncer()
    assert announcer.update([_at(1, 3.0, 0.0)], 0) == ['Door Front 3']
    assert announcer.update([], 11 * S) == []
    # a restarted door node's id 1
    assert announcer.update([_at(1, 3.0, 0.0)], 12 * S) == ['Door Front 3']
