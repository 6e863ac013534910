# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Supervise child processes: one process group each, restart with backoff, stop with no orphans.

    sup = Supervisor([ChildSpec('guidance', argv), ...], env=os.environ.copy())
    sup.start()                  # spawns every child and a monitor thread
    sup.wait_started()           # raises StartupFailure(name, exit_code, reason) if one
                                 # cannot start
    ...                          # sup.failure / sup.restarts / sup.pids() while running
    sup.stop()                   # SIGINT, then SIGTERM, then SIGKILL to each group; within 5 s

A child is up once it says so on the pipe it inherits (launcher.readiness: run_node does once
the node is built) or once mark_up(name) is called for it. A child that exits (with any code)
within `startup_s` of its first start before it is up "cannot start": a critical one is the
`failure` (its last output line says why; the caller stops the graph), a side branch
(ChildSpec.critical False: doors, overlay, speech) is only said and left out (`unavailable`):
it must never take the critical path down with it. A child that dies after it was up, whenever
that is, is restarted after a delay that doubles from `backoff_initial_s` up to `backoff_max_s`
(reset once it ran `stable_s`); each death is logged with its exit code and its last lines.
"""

from __future__ import annotations

import collections
from dataclasses import dataclass
from dataclasses import field
import os
from pathlib import Path
import signal
import subprocess
import sys
import threading
import time
from typing import Callable, TextIO

from guidance_nodes.errors import GuidanceError
from guidance_nodes.launcher.readiness import READY_FD_ENV

_POLL_S = 0.05


@dataclass(frozen=True)
class ChildSpec:
    name: str
    argv: list[str]
    critical: bool = True      # False: a side branch, whose start failure does not stop the others


class StartupFailure(GuidanceError):
    """A child exited at start-up; `reason` is its last output line."""

    def __init__(self, name: str, exit_code: int, reason: str):
        super().__init__(f'node {name} could not start (exit code {exit_code}): {reason}')
        self.name, self.exit_code, self.reason = name, exit_code, reason


@dataclass
class _Child:
    spec: ChildSpec
    process: subprocess.Popen | None = None
    started_s: float = 0.0
    first_run: bool = True
    consecutive_failures: int = 0
    restart_at_s: float | None = None
    finished: bool = False               # could not start: never restarted
    tail: collections.deque = field(default_factory=lambda: collections.deque(maxlen=20))
    reader: threading.Thread | None = None
    ready_fd: int | None = None          # read end of the child's readiness pipe


def _stderr_log(line: str) -> None:
    print(f'[guidance-launch] {line}', file=sys.stderr, flush=True)


class Supervisor:
    """Runs each ChildSpec as its own process group and keeps it running."""

    def __init__(self, children: list[ChildSpec], *, env: dict[str, str] | None = None,
                 startup_s: float = 5.0, backoff_initial_s: float = 0.5,
                 backoff_max_s: float = 10.0,
                 stable_s: float = 30.0, stop_timeout_s: float = 5.0, echo: bool = True,
                 log_dir: Path | None = None, log: Callable[[str], None] = _stderr_log):
        self._children = {spec.name: _Child(spec) for spec in children}
        self._env = dict(os.environ if env is None else env)
        self._env.setdefault('PYTHONUNBUFFERED', '1')
        self._env.setdefault('RCUTILS_LOGGING_BUFFERED_STREAM', '0')
        # node_main: die with us, even on SIGKILL
        self._env['GUIDANCE_LAUNCHER_PID'] = str(os.getpid())
        self.startup_s, self.stable_s, self.stop_timeout_s = startup_s, stable_s, stop_timeout_s
        self.backoff_initial_s, self.backoff_max_s = backoff_initial_s, backoff_max_s
        self._echo, self._log_dir, self._log = echo, log_dir, log
        self._lock = threading.Lock()
        self._stopping = threading.Event()
        self._monitor: threading.Thread | None = None
        self.failure: StartupFailure | None = None
        self.failed = threading.Event()
        self.restarts: dict[str, int] = dict.fromkeys(self._children, 0)
        self.deaths: list[tuple[str, int]] = []   # (name, exit code) of every unexpected exit
        self.unavailable: dict[str, str] = {}     # side branches that could not start -> why

    # -- public ------------------------------------------------------------------------------
    def start(self) -> None:
        if self._log_dir is not None:
            self._log_dir.mkdir(parents=True, exist_ok=True)
        with self._lock:
            for child in self._children.values():
                self._spawn(child)
        self._monitor = threading.Thread(target=self._monitor_loop, name='supervisor', daemon=True)
        self._monitor.start()

    def wait_started(self, timeout_s: float | None = None) -> None:
        """Block for the start-up window; raise StartupFailure if a child could not start."""
        if self.failed.wait(self.startup_s if timeout_s is None else timeout_s):
            raise self.failure

    def check(self) -> None:
        """Raise StartupFailure if a child could not start (cheap; call while running)."""
        if self.failure is not None:
            raise self.failure

    def mark_up(self, names) -> None:
        """
        Mark these children as known to be up (e.g. seen in the ROS graph).

        From now on a death is a crash.
        """
        with self._lock:
            for name in names:
                self._children[name].first_run = False

    def pids(self) -> dict[str, int]:
        with self._lock:
            return {name: c.process.pid for name, c in self._children.items()
                    if c.process is not None and c.process.returncode is None}

    def tail(self, name: str) -> list[str]:
        return list(self._children[name].tail)

    def stop(self) -> None:
        """
        Stop every child within stop_timeout_s.

        SIGINT, then SIGTERM, then SIGKILL to its group.
        """
        self._stopping.set()
        if self._monitor is not None and self._monitor is not threading.current_thread():
            self._monitor.join()
        with self._lock:
            live = [c for c in self._children.values() if c.process is not None
                    and c.process.returncode is None]
            began = time.monotonic()
            deadline = began + self.stop_timeout_s
            # a node gets 40 % of the time to end on SIGINT (rclpy's clean path), 30 % more on
            # SIGTERM
            for sig, until in ((signal.SIGINT, 0.4), (signal.SIGTERM, 0.7)):
                for child in live:
                    if not _exited(child.process):
                        _signal_group(child.process, sig)
                _wait_all(live, began + until * self.stop_timeout_s)
            for child in live:
                if not _exited(child.process):
                    self._log(f'node {child.spec.name} did not end on SIGINT or SIGTERM: killed')
                # also any grandchild left in the group
                _signal_group(child.process, signal.SIGKILL)
            for child in live:
                try:
                    child.process.wait(max(0.1, deadline - time.monotonic()))
                except subprocess.TimeoutExpired:
                    pass
            for child in self._children.values():
                if child.reader is not None:
                    child.reader.join(timeout=0.5)

    def __enter__(self) -> 'Supervisor':
        self.start()
        return self

    def __exit__(self, *exc) -> None:
        self.stop()

    # -- internals ---------------------------------------------------------------------------
    def _spawn(self, child: _Child) -> None:
        child.tail.clear()
        self._close_ready(child)
        read_end, write_end = os.pipe()
        os.set_blocking(read_end, False)
        try:
            child.process = subprocess.Popen(
                child.spec.argv, env={**self._env, READY_FD_ENV: str(write_end)},
                stdin=subprocess.DEVNULL,
                # own process group
                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True,
                pass_fds=(write_end,))
        except OSError as err:
            os.close(read_end)
            self._start_failed(child,
                               StartupFailure(child.spec.name, 127,
                                              f'cannot execute {child.spec.argv[0]}: {err}'))
            return
        finally:
            os.close(write_end)
        child.ready_fd = read_end
        child.started_s = time.monotonic()
        child.restart_at_s = None
        child.reader = threading.Thread(target=self._read_output, args=(child, child.process),
                                        name=f'out-{child.spec.name}', daemon=True)
        child.reader.start()

    def _read_output(self, child: _Child, process: subprocess.Popen) -> None:
        log_file: TextIO | None = None
        if self._log_dir is not None:
            log_file = open(self._log_dir / f'{child.spec.name}.log', 'a', encoding='utf-8')
        try:
            for raw in iter(process.stdout.readline, b''):
                line = raw.decode('utf-8', 'replace').rstrip()
                child.tail.append(line)
                if log_file is not None:
                    log_file.write(line + '\n')
                    log_file.flush()
                if self._echo:
                    print(f'[{child.spec.name}] {line}', file=sys.stderr, flush=True)
        finally:
            process.stdout.close()
            if log_file is not None:
                log_file.close()

    def _monitor_loop(self) -> None:
        while not self._stopping.wait(_POLL_S):
            with self._lock:
                if self._stopping.is_set():
                    return
                for child in self._children.values():
                    self._supervise(child)

    def _poll_ready(self, child: _Child) -> None:
        """Check whether the child said it is up (or closed its pipe)."""
        if child.ready_fd is None:
            return
        try:
            said = os.read(child.ready_fd, 64)
        except BlockingIOError:
            return
        except OSError:
            said = b''
        if said:
            child.first_run = False
        self._close_ready(child)

    @staticmethod
    def _close_ready(child: _Child) -> None:
        if child.ready_fd is not None:
            os.close(child.ready_fd)
            child.ready_fd = None

    def _supervise(self, child: _Child) -> None:
        self._poll_ready(child)
        now = time.monotonic()
        if child.restart_at_s is not None:
            if now >= child.restart_at_s:
                self.restarts[child.spec.name] += 1
                self._log(
                    f'restarting node {child.spec.name} (restart {self.restarts[child.spec.name]})'
                )
                self._spawn(child)
            return
        if child.finished or child.process is None or not _exited(child.process):
            return
        _signal_group(child.process, signal.SIGKILL)   # leader gone: leave no grandchild behind
        code = child.process.wait()
        if child.reader is not None:
            child.reader.join(timeout=1.0)             # so the tail holds its last words
        ran_s = now - child.started_s
        reason = _last_words(child.tail)
        # even exit 0: a node is meant to keep running
        if child.first_run and ran_s < self.startup_s:
            child.finished = True
            self._start_failed(
                child,
                StartupFailure(
                    child.spec.name,
                    code,
                    (
                        reason if reason != '(no output)'
                        else f'exited with code {code} at start-up, saying nothing'),
                ),
            )
            return
        child.first_run = False
        child.consecutive_failures = (
            0 if ran_s >= self.stable_s else child.consecutive_failures + 1
        )
        delay_s = min(self.backoff_max_s, self.backoff_initial_s
                      * 2 ** max(0, child.consecutive_failures - 1))
        self.deaths.append((child.spec.name, code))
        last = ' | '.join(list(child.tail)[-5:]) or '(no output)'
        self._log(f'node {child.spec.name} died (exit code {code}) after {ran_s:.1f} s; '
                  f'restart in {delay_s:.1f} s; last output: {last}')
        child.restart_at_s = now + delay_s

    def _start_failed(self, child: _Child, failure: StartupFailure) -> None:
        """
        Fail the graph when a critical child cannot start.

        A side branch is left out, said once.
        """
        child.finished = True
        if child.spec.critical:
            self._set_failure(failure)
        else:
            self.unavailable[child.spec.name] = failure.reason
            self._log(f'{failure}; the graph goes on without it')

    def _set_failure(self, failure: StartupFailure) -> None:
        if self.failure is None:
            self.failure = failure
            self._log(str(failure))
            self.failed.set()


def _exited(process: subprocess.Popen) -> bool:
    """Tell whether the process ended, without reaping it (its pid stays reserved for killpg)."""
    if process.returncode is not None:
        return True
    try:
        info = os.waitid(os.P_PID, process.pid, os.WEXITED | os.WNOHANG | os.WNOWAIT)
    except ChildProcessError:
        return True
    return info is not None and info.si_pid != 0


def _signal_group(process: subprocess.Popen, sig: int) -> None:
    if process.returncode is not None:   # reaped: its group id may belong to someone else now
        return
    try:
        os.killpg(process.pid, sig)
    except (ProcessLookupError, PermissionError):
        pass


def _wait_all(children: list[_Child], deadline_s: float) -> None:
    while time.monotonic() < deadline_s and not all(_exited(c.process) for c in children):
        time.sleep(_POLL_S)


def _last_words(tail: collections.deque) -> str:
    lines = [line for line in tail if line.strip()]
    return lines[-1].strip() if lines else '(no output)'
