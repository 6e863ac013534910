# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Test-only launcher: supervises three awkward children until SIGTERM/SIGINT, then stops them.

Children: a plain sleeper, one that ignores SIGINT and SIGTERM (only SIGKILL ends it), and one
that forks a grandchild into its process group. Prints {name: pid} as JSON once all run.
"""
from __future__ import annotations

import json
import signal
import sys
import threading
import time

from guidance_nodes.launcher.supervisor import ChildSpec
from guidance_nodes.launcher.supervisor import Supervisor
from launcher_fixtures import descendants

PY = sys.executable
CHILDREN = [
    ChildSpec('sleeper', [PY, '-c', 'import time; time.sleep(120)']),
    ChildSpec(
        'stubborn',
        [
            PY,
            '-c',
            (
                'import signal, time\n' 'signal.signal(signal.SIGINT, signal.SIG_IGN)\n'
                'signal.signal(signal.SIGTERM, signal.SIG_IGN)\n'
                'print("ignoring signals", flush=True)\n' 'time.sleep(120)'),
        ],
    ),
    ChildSpec(
        'forker',
        [
            PY,
            '-c',
            (
                'import subprocess, sys, time\n'
                'subprocess.Popen([sys.executable, "-c", "import time; time.sleep(120)"])\n'
                'time.sleep(120)'),
        ],
    ),
]


def ignores_int_and_term(pid: int) -> bool:
    """
    Tell whether process pid ignores SIGINT and SIGTERM.

    Linux: the SigIgn mask in /proc/<pid>/status.
    """
    try:
        with open(f'/proc/{pid}/status') as status:
            ignored = next(int(line.split()[1], 16) for line in status
                           if line.startswith('SigIgn:'))
    except (OSError, StopIteration, ValueError):
        return False
    wanted = (1 << (signal.SIGINT - 1)) | (1 << (signal.SIGTERM - 1))
    return ignored & wanted == wanted


def main() -> int:
    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    signal.signal(signal.SIGINT, lambda *_: stop.set())
    sup = Supervisor(CHILDREN, startup_s=0.5, echo=False)
    sup.start()
    try:
        # Until every child runs, the forker's grandchild exists and the stubborn one ignores the
        # signals (a loaded machine may take a second to start Python: a signal before that would
        # end it).
        deadline = time.monotonic() + 30.0
        while (len(sup.pids()) < len(CHILDREN) or not descendants(sup.pids().get('forker', 0))
               or not ignores_int_and_term(sup.pids().get('stubborn',
                                                          0))) and time.monotonic() < deadline:
            time.sleep(0.02)
        print(json.dumps(sup.pids()), flush=True)
        while not stop.wait(0.1):
            sup.check()
    finally:
        sup.stop()
    return 0


if __name__ == '__main__':
    sys.exit(main())
