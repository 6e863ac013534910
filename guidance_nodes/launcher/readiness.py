# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
A started node tells its supervisor that it is up (as sd_notify does).

It does so through an inherited pipe. The Supervisor passes each child the write end of a pipe and
its number in GUIDANCE_READY_FD; run_node calls notify_ready() once the node is built (its
parameters, rig and subscriptions are in place). From then on an exit is a crash, restarted with
backoff, never "a node that cannot start" (issue 16: a bad frame in a node's first seconds used to
stop the whole graph). No rclpy here: the supervisor imports it.
"""
from __future__ import annotations

import os

READY_FD_ENV = 'GUIDANCE_READY_FD'
READY_MESSAGE = b'ready\n'


def notify_ready() -> None:
    """Say 'ready' on the supervisor's pipe, once (nothing when not started by a Supervisor)."""
    text = os.environ.pop(READY_FD_ENV, '')   # children of the node (espeak-ng) have no such pipe
    if not text.isdigit():
        return
    fd = int(text)
    try:
        os.write(fd, READY_MESSAGE)
    except OSError:   # the supervisor is gone or the fd is something else: nothing to tell
        pass
    finally:
        try:
            os.close(fd)
        except OSError:
            pass


__all__ = ['READY_FD_ENV', 'READY_MESSAGE', 'notify_ready']
