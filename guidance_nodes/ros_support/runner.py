# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
run_node: rclpy.init, spin until Ctrl-C / SIGTERM / external shutdown, clean up (Jazzy API).

A GuidanceError or MessageError raised while the node is being built (a bad rig file, a bad
parameter), or a command line rcl refuses (a malformed --params-file), becomes one error line
and exit code 1, without a traceback. Any error escaping a callback later is logged (and
counted on the node's `health`, when it has one: an unexpected one as Reason.INTERNAL, with its
type) and spinning goes on: one bad frame must never end a node (an OpenCV error on a 0x0 image
used to kill the overlay, issue 16).
"""
from __future__ import annotations

import os
import signal
import sys
import threading
from typing import Callable, Sequence

from guidance_nodes.errors import GuidanceError
from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from guidance_nodes.launcher.readiness import notify_ready
from guidance_nodes.ros_support.process_memory import keep_freed_image_memory
from guidance_nodes.ros_support.transport import ensure_transport_profile
from msg_adapters import MessageError
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.executors import SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

SPIN_TIMEOUT_S = 0.1   # how soon a stop request is noticed when no callback is due
STOP_GRACE_S = 5.0     # after a stop signal, the process exits at the latest this much later
EXPECTED_ERRORS = (GuidanceError, MessageError)


class _StopRequest:
    """Set by SIGINT / SIGTERM; a second SIGINT while stopping raises KeyboardInterrupt."""

    def __init__(self) -> None:
        self.event = threading.Event()
        self.signal_name = ''

    def __call__(self, signum: int, _frame: object) -> None:
        if self.event.is_set() and signum == signal.SIGINT:
            raise KeyboardInterrupt
        self.signal_name = signal.Signals(signum).name
        if not self.event.is_set():
            # A node told to stop must stop: an orphan whose rclpy teardown deadlocked (seen twice
            # in 6 loaded runs of test_cli's kill test: sleeping on a futex for minutes) exits
            # anyway.
            watchdog = threading.Timer(STOP_GRACE_S, _exit_after_grace, args=(self.signal_name,))
            watchdog.daemon = True
            watchdog.start()
        self.event.set()


def _exit_after_grace(signal_name: str) -> None:
    print(
        f'still running {STOP_GRACE_S:.0f} s after {signal_name}: exiting without the rest of the'
        ' teardown', file=sys.stderr, flush=True)
    os._exit(0)


def _install(stop: _StopRequest) -> dict[int, object]:
    previous = {}
    if threading.current_thread() is threading.main_thread():
        for signum in (signal.SIGINT, signal.SIGTERM):
            previous[signum] = signal.signal(signum, stop)
    return previous


def _restore(previous: dict[int, object]) -> None:
    for signum, handler in previous.items():
        signal.signal(signum, handler)


def _logger_name(node_class: Callable[..., Node]) -> str:
    return getattr(node_class, 'NODE_NAME', None) or getattr(node_class, '__name__', 'node')


def make_executor():
    """
    Return Jazzy's EventsExecutor (rclpy >= 7.1.4), else the SingleThreadedExecutor.

    The EventsExecutor's dispatch is C++.

    The SingleThreadedExecutor rebuilds its wait set in Python on every wake-up (~0.3 ms): with
    five 15-30 Hz inputs a node spent 4-7 % of a core just being woken. GUIDANCE_EXECUTOR=single
    picks the SingleThreadedExecutor.
    """
    if os.environ.get('GUIDANCE_EXECUTOR', 'events') != 'single':
        try:
            from rclpy.experimental import EventsExecutor
            return EventsExecutor()
        except ImportError:
            pass
    return SingleThreadedExecutor()


def _spin(node: Node, stop: _StopRequest) -> None:
    executor = make_executor()
    executor.add_node(node)
    try:
        while not stop.event.is_set() and rclpy.ok():
            try:
                executor.spin_once(timeout_sec=SPIN_TIMEOUT_S)
            except EXPECTED_ERRORS as err:
                _callback_failed(node, str(err), f'{type(err).__name__}: {err}')
            except (KeyboardInterrupt, ExternalShutdownException):
                raise
            except Exception as err:   # noqa: BLE001 - a bug on one frame: say it, take the next
                text = f'{type(err).__name__} in a callback: {err}'
                _callback_failed(node, Failure(Reason.INTERNAL, text), text)
    finally:
        executor.shutdown(timeout_sec=1.0)


def _callback_failed(node: Node, reason: str | Failure, log_text: str) -> None:
    node.get_logger().error(log_text, throttle_duration_sec=5.0)
    health = getattr(node, 'health', None)
    if health is not None and hasattr(health, 'reject'):
        health.reject(reason)


def run_node(node_class: Callable[..., Node], args: Sequence[str] | None = None) -> int:
    """
    Build node_class() and spin it.

    Returns the process exit code (0 clean, 1 start-up error).
    """
    keep_freed_image_memory()   # every node handles camera-sized buffers each frame
    try:
        ensure_transport_profile()   # before rclpy.init: Fast DDS reads it at start
        rclpy.init(args=list(args) if args is not None else None,
                   signal_handler_options=SignalHandlerOptions.NO)
    except _rclpy.RCLError as err:   # e.g. a malformed --params-file: rcl names file and line
        print(f'[ERROR] [{_logger_name(node_class)}]: cannot start: {err}', file=sys.stderr)
        return 1
    stop = _StopRequest()
    previous = _install(stop)
    node = None
    try:
        try:
            node = node_class()
        except EXPECTED_ERRORS as err:
            rclpy.logging.get_logger(_logger_name(node_class)).error(
                f'cannot start: {err}')
            return 1
        notify_ready()   # built: from now on an exit is a crash, restarted, not a start failure
        _spin(node, stop)
        if stop.signal_name:
            node.get_logger().info(f'{stop.signal_name} received, shutting down')
        return 0
    except (KeyboardInterrupt, ExternalShutdownException):
        return 0
    finally:
        _restore(previous)
        if node is not None:
            try:
                node.destroy_node()
            except Exception as err:   # never hide the real exit reason behind a teardown error
                print(f'error while destroying the node: {err}', file=sys.stderr)
        rclpy.try_shutdown()
