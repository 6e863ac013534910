# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""CaptureLoop without ROS: frames in order, a lost camera reported and retried, a prompt stop."""
from __future__ import annotations

import threading
import time

from driver_fixtures import depth_frames
from driver_fixtures import ScriptedSource
from guidance_nodes.drivers.capture import CaptureLoop
from guidance_nodes.drivers.reconnect import ReconnectPolicy


def _collect(source, *, policy=None, on_frame=None):
    frames, statuses, lock = [], [], threading.Lock()

    def frame(stamp_ns, array):
        with lock:
            frames.append((stamp_ns, array))
        if on_frame:
            on_frame(stamp_ns, array)
    loop = CaptureLoop(source, on_frame=frame, on_status=lambda ok,
                       msg: statuses.append((ok, msg)),
                       policy=policy or ReconnectPolicy(initial_delay_s=0.1, max_delay_s=0.2))
    return loop, frames, statuses


def _wait(predicate, timeout_s=10.0):
    deadline = time.monotonic() + timeout_s
    while not predicate():
        assert time.monotonic() < deadline, 'timed out'
        time.sleep(0.01)


def test_frames_outage_and_recovery():
    before, after = depth_frames(3, seed=1, width=8,
                                 height=6), depth_frames(2, seed=2, width=8, height=6)
    source = ScriptedSource(before, after, outage_s=0.5, fps=100)
    source.open()
    loop, frames, statuses = _collect(source)
    loop.start()
    source.go()
    _wait(lambda: len(frames) == 5)
    loop.stop(timeout_s=0.1)   # the source waits for end(): stop must not hang on it
    source.end()
    # handed on as read
    assert len(frames) == 5 and all(a is b for (_, a), b in zip(frames, before + after))
    assert [s for s, _ in frames] == [s for s, _ in source.emitted]
    lost = [m for ok, m in statuses if not ok]
    assert (
        'scripted camera lost: USB cable pulled (scripted); retrying in 0.1 s (attempt 1)' == lost[
            0
        ]
    )
    assert all('still unplugged' in m for m in lost[1:])
    assert 2 <= len(lost) <= 0.5 / 0.1 + 1   # bounded retry rate (0.1 s doubling to 0.2 s)
    assert statuses[len(lost)] == (
        True, f'scripted camera is back (after {len(lost)} attempt(s)); streaming',)
    assert loop.losses == 1 and loop.frames == 5 and source.opens == 2
    assert source.closes >= len(lost)   # every failed attempt released the device


class _Crashing:
    """A driver library raising its own error type (not SourceUnavailable) on every read."""

    name = 'crashing camera'

    def __init__(self):
        self.opens = 0

    def open(self):  # noqa: A003  (the Source protocol's method name)
        self.opens += 1

    def read(self):
        time.sleep(0.01)
        raise OSError('VIDIOC_DQBUF: No such device')

    def close(self):
        pass


def test_any_read_error_counts_as_a_lost_camera():
    source = _Crashing()
    loop, _frames, statuses = _collect(source, policy=ReconnectPolicy(initial_delay_s=0.1,
                                                                      max_delay_s=0.1))
    loop.start()
    _wait(lambda: source.opens >= 3)
    loop.stop()
    assert not loop.running
    assert statuses[0] == (False, 'crashing camera lost: OSError: VIDIOC_DQBUF: No such device; '
                                  'retrying in 0.1 s (attempt 1)')
    assert loop.losses >= 2


def test_a_broken_consumer_ends_the_loop_and_says_why():
    source = ScriptedSource(depth_frames(3, seed=3, width=4, height=4), [], outage_s=0.1, fps=200)
    source.open()

    def explode(_stamp, _array):
        raise ValueError('publisher gone')
    loop, _frames, statuses = _collect(source, on_frame=explode)
    loop.start()
    source.go()
    _wait(lambda: not loop.running)
    source.end()
    assert isinstance(loop.error, ValueError)
    assert statuses == [(False,
                         'capture stopped: handling a frame failed: ValueError: publisher gone')]
