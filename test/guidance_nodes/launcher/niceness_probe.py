# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""A node module stand-in for test_graph: prints its niceness and that of a thread it starts."""
import os
import threading


def main() -> int:
    seen = []
    thread = threading.Thread(
        target=lambda: seen.append(os.getpriority(os.PRIO_PROCESS, threading.get_native_id()))
    )
    thread.start()
    thread.join()
    print(f'main {os.nice(0)} thread {seen[0]}')
    return 0
