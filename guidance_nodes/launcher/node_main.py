# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Run one node module's main().

Usage: `python -m guidance_nodes.launcher.node_main [--nice N] MODULE [--ros-args ...]`.

The launcher starts every node through this, so a node module works whether or not it has an
`if __name__ == '__main__'` block, from the venv and from a colcon install alike. The exit status
is main()'s return value; a module that cannot be imported or has no main() exits 1 saying why.
Started by the launcher (GUIDANCE_LAUNCHER_PID set), the node gets SIGTERM when the launcher dies,
even by SIGKILL, so no node is ever left running without its supervisor (Linux prctl).
"""
from __future__ import annotations

import ctypes
import importlib
import os
import signal
import sys
import threading
import time

LAUNCHER_PID_ENV = 'GUIDANCE_LAUNCHER_PID'
# One BLAS and one OpenCV thread per node: the graph's parallelism is its processes; OpenBLAS's
# threaded small-matrix products slow down many-fold when the other nodes keep the cores busy,
# and OpenCV's worker threads took a core from floor_plane while floor_expansion ran SEEDS
# (lockstep 9.1 -> 9.4-10.4 captures/s, floor_expansion 44 -> 37 % of a core).
SINGLE_THREAD_ENV = ('OPENBLAS_NUM_THREADS', 'OMP_NUM_THREADS', 'MKL_NUM_THREADS',
                     'OPENCV_FOR_THREADS_NUM')
_PR_SET_PDEATHSIG = 1
ORPHAN_POLL_S = 0.5    # how often a node looks whether its launcher is still its parent
ORPHAN_GRACE_S = 6.0   # an orphan's clean SIGTERM shutdown gets this long, then it exits


def die_with_launcher() -> None:
    """SIGTERM to us when the launcher that started us dies; at once if it is already gone."""
    launcher = os.environ.get(LAUNCHER_PID_ENV)
    if not launcher or not sys.platform.startswith('linux'):
        return
    try:
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0)
    except (OSError, AttributeError):
        return
    if os.getppid() != int(launcher):   # it died before prctl took effect
        os.kill(os.getpid(), signal.SIGTERM)
    # The SIGTERM is handled in Python, by the main thread: one stuck in C (an rclpy teardown
    # sleeping on a futex) never runs the handler, and a clean-clone CI run kept such an orphan
    # past the kill test's 8 s. A thread of its own notices the launcher gone and ends the process.
    threading.Thread(target=_exit_when_orphaned, args=(int(launcher),), daemon=True,
                     name='orphan_watch').start()


def _exit_when_orphaned(launcher_pid: int) -> None:
    """Wait until the launcher is no longer the parent, give the SIGTERM its grace, then exit."""
    while os.getppid() == launcher_pid:
        time.sleep(ORPHAN_POLL_S)
    time.sleep(ORPHAN_GRACE_S)
    print(f'launcher {launcher_pid} gone {ORPHAN_GRACE_S:.0f} s ago: exiting', file=sys.stderr,
          flush=True)
    os._exit(0)


USAGE = 'usage: python -m guidance_nodes.launcher.node_main [--nice N] MODULE [--ros-args ...]'


def lower_priority(argv: list[str]) -> None:
    """
    Take `--nice N` off the front of argv[1:] and lower this process's priority by N.

    Before any thread starts: Linux keeps a niceness per thread, and new threads (rclpy's,
    Fast DDS's) inherit the one of the thread that creates them.
    """
    if len(argv) > 2 and argv[1] == '--nice':
        niceness = int(argv[2])
        del argv[1:3]
        os.nice(niceness)


def main() -> int:
    try:
        lower_priority(sys.argv)
    except ValueError:
        print(USAGE, file=sys.stderr)
        return 2
    if len(sys.argv) < 2:
        print(USAGE, file=sys.stderr)
        return 2
    module_name = sys.argv.pop(1)   # the node sees only its own arguments
    die_with_launcher()
    for name in SINGLE_THREAD_ENV:   # before the node module imports numpy
        os.environ.setdefault(name, '1')
    try:
        module = importlib.import_module(module_name)
    except ImportError as err:
        print(f'cannot import node module {module_name}: {err}', file=sys.stderr)
        return 1
    entry = getattr(module, 'main', None)
    if not callable(entry):
        print(f'node module {module_name} has no main()', file=sys.stderr)
        return 1
    code = entry()
    return code if isinstance(code, int) else 0


if __name__ == '__main__':
    sys.exit(main())
