# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""How often to try a lost camera again: exponential backoff between two bounds."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass
class ReconnectPolicy:
    """
    Delay before each reconnection attempt: initial_delay_s, doubling up to max_delay_s.

    The retry rate is therefore bounded above by 1 / initial_delay_s (a camera that is gone
    does not flood the USB bus or the log) and below by 1 / max_delay_s (a camera that comes
    back is picked up within max_delay_s).
    """

    initial_delay_s: float = 0.5
    max_delay_s: float = 5.0
    factor: float = 2.0
    attempts: int = 0   # failed attempts since the last success

    def __post_init__(self) -> None:
        if not 0 < self.initial_delay_s <= self.max_delay_s:
            raise ValueError(f'need 0 < initial_delay_s <= max_delay_s, got '
                             f'{self.initial_delay_s} and {self.max_delay_s}')
        if self.factor < 1:
            raise ValueError(f'factor must be >= 1, got {self.factor}')

    def next_delay_s(self) -> float:
        """Return the wait before the next attempt; counts the attempt."""
        delay_s = min(self.max_delay_s, self.initial_delay_s * self.factor ** self.attempts)
        self.attempts += 1
        return delay_s

    def reset(self) -> None:
        """Mark the source back: the next loss starts again from initial_delay_s."""
        self.attempts = 0
