# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Sector distances -> the spoken command ('Front 7', 'Stop, Front 1, Left 3'), with hysteresis.

The command names the freest sector in the contract's words, preferring Front when it is
within one bin of the best (walking straight on is what a person expects). When Front is
blocked within 1 m the command starts with 'Stop, Front 1' and then names the best way. When no
sector has any floor seen (every distance 0: no floor evidence at all, e.g. no floor in depth or a
fisheye frame that carries no usable image), guidance does not know where to go and says so,
NO_FLOOR_COMMAND, never a free direction.
Two kinds of hysteresis keep it calm between frames:
- a sector's bin moves only when its distance is past the bin edge by more than
  ``bin_hysteresis_m`` (a distance wobbling around 3.0 m does not flip '3'/'7' every frame);
- among sectors of equal bin the one already spoken stays.
A command is published when its text changes (at once, no delay) or when ``repeat_interval_s``
has passed since it was last published. Time is the capture stamp, never the wall clock.
Door announcements (door_announcer.py) go out between these commands without changing them: a
way blocked within 1 m is said before a door (``say_again``), and the sector command is neither
repeated nor reset because a door was said.
"""
from __future__ import annotations

from dataclasses import dataclass

from guidance_nodes.options import option
from guidance_nodes.sectors import BIN_EDGES_M
from guidance_nodes.sectors import BIN_WORDS
from guidance_nodes.sectors import distance_bins
from guidance_nodes.sectors import FRONT_INDEX
from guidance_nodes.sectors import SECTOR_NAMES
import numpy as np

BLOCKED_BIN = 0                              # '1': within 1 m
# No floor seen in any sector. It starts as the wall-ahead command does (the wearer stops at the
# same first words) and says why; its 'Front 1' is true (nothing is known free ahead) and keeps
# the contract's '<direction> <bin>' form that a command carries.
NO_FLOOR_COMMAND = 'Stop, Front 1, no floor seen'
# Order of preference among sectors of equal bin: straight on first, then the gentler turns.
_PREFERENCE = (FRONT_INDEX, 3, 1, 4, 0)      # Front, Front-left, Front-right, Left, Right


@dataclass(frozen=True)
class VoiceOptions:
    """When a command changes and when it is said again."""

    bin_hysteresis_m: float = option(
        0.1, 'a distance must pass a bin edge by this much to change the spoken bin (m)', low=0.0,
        high=5.0)
    repeat_interval_s: float = option(
        3.0, 'the same command is said again after this long (s of capture time)', low=0.0,
        high=3600.0)
    front_preference_bins: int = option(
        1, 'Front is spoken when within this many bins of the best sector', low=0, high=10
    )
    door_distance_m: float = option(
        7.0, 'a confirmed door is announced once, when first within this (m; its '
        "distance bin with bin_hysteresis_m, as the sectors')", low=0.0, high=20.0)


def hysteresis_bin(distance_m: float, previous_bin: int | None, hysteresis_m: float) -> int:
    """Return the bin of distance_m, staying in previous_bin while within hysteresis_m of it."""
    new_bin = int(distance_bins(np.array([distance_m]))[0])
    if previous_bin is None or new_bin == previous_bin:
        return new_bin
    lower = BIN_EDGES_M[previous_bin - 1] if previous_bin > 0 else -np.inf
    upper = BIN_EDGES_M[previous_bin] if previous_bin < len(BIN_EDGES_M) else np.inf
    if lower - hysteresis_m < distance_m <= upper + hysteresis_m:
        return previous_bin
    return new_bin


def choose_sector(bins: np.ndarray, *, current: int | None, front_preference_bins: int) -> int:
    """
    Return the index of the sector to speak.

    Front if unblocked and near the best, else the best (sticky).
    """
    best = int(bins.max())
    front_blocked = int(bins[FRONT_INDEX]) == BLOCKED_BIN
    if best == BLOCKED_BIN:                 # blocked all round: 'Stop, Front 1' says it all
        return FRONT_INDEX
    if not front_blocked and int(bins[FRONT_INDEX]) >= best - front_preference_bins:
        return FRONT_INDEX
    if current is not None and current != FRONT_INDEX and int(bins[current]) == best:
        return current
    return next(i for i in _PREFERENCE if i != FRONT_INDEX and int(bins[i]) == best)


def command_text(bins: np.ndarray, sector: int) -> str:
    """Return the words: '<Sector> <bin>', prefixed by 'Stop, Front 1, ' when Front is blocked."""
    way = f'{SECTOR_NAMES[sector]} {BIN_WORDS[int(bins[sector])]}'
    if int(bins[FRONT_INDEX]) == BLOCKED_BIN:
        blocked = f'Stop, Front {BIN_WORDS[BLOCKED_BIN]}'
        return blocked if sector == FRONT_INDEX else f'{blocked}, {way}'
    return way


class VoiceCommander:
    """
    Stateful: feed it each frame's five sector distances.

    It says what to publish, if anything.
    """

    def __init__(self, *, options: VoiceOptions = VoiceOptions()) -> None:
        self.options = options
        self._bins: list[int] | None = None
        self._sector: int | None = None
        self._text: str | None = None
        self._last_said_ns: int | None = None

    @property
    def current(self) -> str | None:
        """Return the command as of the last update (published or not)."""
        return self._text

    def update(self, distances_m: np.ndarray, stamp_ns: int) -> str | None:
        """Return the command to publish for this frame, or None when nothing new is due."""
        d = np.asarray(distances_m, dtype=float)
        if d.shape != (len(SECTOR_NAMES),) or not np.all(np.isfinite(d)):
            raise ValueError(f'expected 5 finite sector distances, got {d.tolist()}')
        previous = self._bins or [None] * len(d)
        bins = np.array([hysteresis_bin(x, p, self.options.bin_hysteresis_m) for x,
                         p in zip(d, previous)])
        self._bins = bins.tolist()
        self._sector = choose_sector(bins, current=self._sector,
                                     front_preference_bins=self.options.front_preference_bins)
        text = command_text(bins, self._sector) if d.any() else NO_FLOOR_COMMAND
        changed = text != self._text
        self._text = text
        if changed or self._due(stamp_ns):
            self._last_said_ns = stamp_ns
            return text
        return None

    @property
    def blocked(self) -> bool:
        """Tell whether the current command says a way is blocked within 1 m ('Stop, Front 1')."""
        return self._bins is not None and self._bins[FRONT_INDEX] == BLOCKED_BIN

    def say_again(self, stamp_ns: int) -> str | None:
        """
        Return the current command, said again now (before a door announcement).

        None before the first.
        """
        if self._text is not None:
            self._last_said_ns = stamp_ns
        return self._text

    def _due(self, stamp_ns: int) -> bool:
        # first, or replay restarted
        if self._last_said_ns is None or stamp_ns < self._last_said_ns:
            return True
        return stamp_ns - self._last_said_ns >= self.options.repeat_interval_s * 1e9
