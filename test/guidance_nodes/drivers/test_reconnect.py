# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""ReconnectPolicy: doubling delays between two bounds, reset on success."""
from guidance_nodes.drivers.reconnect import ReconnectPolicy
import pytest


def test_delays_double_up_to_the_maximum_and_reset():
    policy = ReconnectPolicy(initial_delay_s=0.5, max_delay_s=5.0)
    assert [policy.next_delay_s() for _ in range(7)] == [0.5, 1.0, 2.0, 4.0, 5.0, 5.0, 5.0]
    assert policy.attempts == 7
    policy.reset()
    assert policy.attempts == 0 and policy.next_delay_s() == 0.5


@pytest.mark.parametrize('kwargs', [{'initial_delay_s': 0.0},
                                    {'initial_delay_s': 2.0, 'max_delay_s': 1.0},
                                    {'factor': 0.5}])
def test_unbounded_settings_are_refused(kwargs):
    with pytest.raises(ValueError):
        ReconnectPolicy(**kwargs)
