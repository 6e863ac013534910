# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
A capture thread: reads a FrameSource, hands frames on, and reconnects a lost camera.

The thread owns the source from start() to stop(). A failed read (SourceUnavailable, or any
error the driver library raises) is reported once through on_status(False, reason); the
source is then closed and opened again after the delays of a ReconnectPolicy, each failed
attempt reported with its reason and the next delay, until it opens (on_status(True, ...))
or stop() is called. A blocking read therefore never stalls the ROS executor, and a camera
that comes back is used again without restarting anything.
"""
from __future__ import annotations

import threading
from typing import Callable

from guidance_nodes.drivers.reconnect import ReconnectPolicy
from guidance_nodes.drivers.source import FrameSource
from guidance_nodes.drivers.source import SourceUnavailable
import numpy as np

FrameCallback = Callable[[int, np.ndarray], None]
StatusCallback = Callable[[bool, str], None]   # (streaming, message)


def _reason(err: BaseException) -> str:
    if isinstance(err, SourceUnavailable):
        return str(err)
    return f'{type(err).__name__}: {err}'   # a driver library's own error: keep its type


class CaptureLoop:
    """Run source.read() in a daemon thread; the source must already be open."""

    def __init__(self, source: FrameSource, *, on_frame: FrameCallback, on_status: StatusCallback,
                 policy: ReconnectPolicy | None = None, name: str = 'capture') -> None:
        self.source = source
        self.on_frame, self.on_status = on_frame, on_status
        self.policy = policy or ReconnectPolicy()
        self.frames = 0          # frames handed to on_frame
        self.losses = 0          # times the source was lost
        self.streaming = True
        self.error: BaseException | None = None   # why the loop ended early, if it did
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)

    def start(self) -> None:
        self._thread.start()

    def stop(self, timeout_s: float = 3.0) -> None:
        """End the loop and close the source (reads time out, so this returns promptly)."""
        self._stop.set()
        if self._thread.is_alive() and self._thread is not threading.current_thread():
            self._thread.join(timeout_s)
        self._close_source()

    @property
    def running(self) -> bool:
        return self._thread.is_alive()

    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                stamp_ns, array = self.source.read()
            except Exception as err:   # noqa: BLE001 - any read failure is a lost camera
                if self._stop.is_set():
                    return
                self._reconnect(_reason(err))
                continue
            if self._stop.is_set():
                return
            try:
                self.on_frame(stamp_ns, array)
            except Exception as err:   # noqa: BLE001 - report, then end: the consumer is broken
                self.error = err
                if not self._stop.is_set():
                    self.on_status(False,
                                   f'capture stopped: handling a frame failed: {_reason(err)}')
                return
            self.frames += 1

    def _reconnect(self, reason: str) -> None:
        self.losses += 1
        self.streaming = False
        self._close_source()
        while not self._stop.is_set():
            delay_s = self.policy.next_delay_s()
            self.on_status(False, f'{self.source.name} lost: {reason}; '
                                  f'retrying in {delay_s:.1f} s (attempt {self.policy.attempts})')
            if self._stop.wait(delay_s):
                return
            try:
                self.source.open()
            except Exception as err:   # noqa: BLE001 - still gone: report why, wait longer
                reason = _reason(err)
                self._close_source()
                continue
            attempts = self.policy.attempts
            self.policy.reset()
            self.streaming = True
            self.on_status(True,
                           f'{self.source.name} is back (after {attempts} attempt(s)); streaming')
            return

    def _close_source(self) -> None:
        try:
            self.source.close()
        except Exception:   # noqa: BLE001 - closing a device that is gone may fail; nothing to do
            pass
