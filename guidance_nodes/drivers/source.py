# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The interface every camera source implements, and the errors a source raises.

A source is opened once, read in a loop by one capture thread, and closed; after a failed
read the capture loop closes it and opens it again (see capture.CaptureLoop):

    source.open()                      # DriverMissing / SourceUnavailable when it cannot
    stamp_ns, array = source.read()    # SourceUnavailable when the camera stopped delivering
    source.close()                     # always safe, also after a failure or twice
"""
from __future__ import annotations

import time
from typing import Protocol, runtime_checkable

from guidance_nodes.errors import GuidanceError
import numpy as np


class DriverError(GuidanceError):
    """Base of the drivers' errors; the message is one line naming what is wrong and the fix."""


class DriverMissing(DriverError):
    """A library or SDK the source needs is not installed; retrying does not help."""


class SourceUnavailable(DriverError):
    """The device is absent, unplugged or stopped delivering frames; retrying may help."""


@runtime_checkable
class FrameSource(Protocol):
    """A camera (or a recording) that yields host-stamped frames."""

    name: str   # what the source is, for messages: 'OpenNI2 device', '/dev/video0', ...

    def open(self) -> None:  # noqa: A003  (the FrameSource interface's method)
        """Connect to the device and start streaming."""

    def read(self) -> tuple[int, np.ndarray]:
        """Block until the next frame: (host-clock stamp in ns at capture, array)."""

    def close(self) -> None:
        """Stop streaming and release the device."""


def host_stamp_ns() -> int:
    """Return the host clock (CLOCK_REALTIME, as ROS system time) in integer nanoseconds."""
    return time.time_ns()
