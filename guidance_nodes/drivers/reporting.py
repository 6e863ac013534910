# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
A driver's state as log lines and diagnostic status: streaming, lost, frames that do not fit.

Duck-typed over the node's logger (info / warning / error) and its ros_support NodeHealth
(frame_in / frame_out / reject / set_status), so it stays free of rclpy.
"""
from __future__ import annotations

import threading
from typing import Any


class DriverReporter:
    """Keep the diagnostic level in step with what the capture thread sees."""

    def __init__(self, health: Any, logger: Any) -> None:
        self.health, self.logger = health, logger
        self._lock = threading.Lock()
        self._problem: str | None = None   # why the driver is not publishing, or None

    def opened(self, source: Any) -> None:
        """Log, once the source opened at start-up, what it could not set up as asked."""
        for warning in getattr(source, 'warnings', ()):
            self.logger.warning(warning)
        self.logger.info(f'streaming from {source.name}')
        self.health.set_status('ok', f'streaming from {source.name}')

    def capture_status(self, streaming: bool, message: str) -> None:
        """Serve as CaptureLoop's on_status: a lost camera is an ERROR until it is back."""
        if streaming:
            self.logger.info(message)
            self._clear()
            self.health.set_status('ok', message)
        else:
            self.logger.error(message)
            self._set(message)
            self.health.set_status('error', message)

    def mismatch(self, reason: str) -> None:
        """Count a frame that did not fit the rig: logged throttled, an ERROR while it lasts."""
        self.health.reject(reason)
        if self._set(reason):
            self.health.set_status('error', reason)

    def published(self, latency_s: float) -> None:
        self.health.frame_out(latency_s)
        if self._clear():
            self.health.set_status('ok', 'streaming')

    def _set(self, problem: str) -> bool:
        with self._lock:
            changed, self._problem = self._problem != problem, problem
            return changed

    def _clear(self) -> bool:
        with self._lock:
            changed, self._problem = self._problem is not None, None
            return changed
