# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""work_queue: a bounded worker drops the oldest waiting job and says which."""
from __future__ import annotations

import threading

from guidance_nodes.work_queue import DropOldestWorker


def test_at_most_capacity_jobs_wait_the_oldest_is_dropped():
    worker = DropOldestWorker(2, name='test')
    gate, done = threading.Event(), []
    first, _ = worker.submit('running', gate.wait, 10)
    while not first.running():
        pass
    futures, dropped = {}, []
    for key in 'abcde':
        futures[key], gone = worker.submit(key, done.append, key)
        dropped += gone
    assert dropped == ['a', 'b', 'c'] and worker.dropped == 3 and worker.waiting() == 2
    # never dropped, not counted
    kept, _ = worker.submit('swap', done.append, 'swap', droppable=False)
    assert worker.submit('f', done.append, 'f')[1] == ['d']
    gate.set()
    kept.result(timeout=10)
    futures['e'].result(timeout=10)
    worker.shutdown()
    assert all(futures[k].cancelled() for k in 'abcd') and done == ['e', 'swap', 'f']
