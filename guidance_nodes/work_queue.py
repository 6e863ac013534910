# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
A worker thread whose queue is bounded.

When it is full, the oldest job not yet started is dropped.

A ThreadPoolExecutor queues without bound: fed faster than it works (a flood at 5x the camera
rate), every frame waits, latency grows by the second and each waiting image holds its megabytes
(issue 16, point 4). Here at most `capacity` jobs wait; a new one beyond that cancels the oldest
waiting job, which is counted (`dropped`) and returned to the caller by its key, so the caller can
forget what it kept for it. Jobs start in the order they were submitted; a job submitted with
droppable=False (a new algorithm object to swap in) is never dropped and does not count.
"""
from __future__ import annotations

import collections
from concurrent.futures import Future
from concurrent.futures import ThreadPoolExecutor
import threading
from typing import Any, Callable, Generic, Hashable, TypeVar

K = TypeVar('K', bound=Hashable)


class DropOldestWorker(Generic[K]):
    """One worker thread; at most `capacity` submitted jobs wait for it."""

    def __init__(self, capacity: int, *, name: str) -> None:
        if capacity < 1:
            raise ValueError(f'capacity must be >= 1, got {capacity}')
        self.capacity = int(capacity)
        self.dropped = 0
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix=name)
        # droppable jobs only
        self._waiting: collections.deque[tuple[K, Future]] = collections.deque()
        self._lock = threading.Lock()

    def submit(self, key: K, fn: Callable[..., Any], *args: Any,
               droppable: bool = True) -> tuple[Future, list[K]]:
        """Queue fn(*args); returns its Future and the keys of the jobs dropped to make room."""
        dropped: list[K] = []
        with self._lock:
            self._forget_started()
            while droppable and len(self._waiting) >= self.capacity:
                old_key, old = self._waiting.popleft()
                if old.cancel():           # False: it started meanwhile, nothing to drop
                    dropped.append(old_key)
            self.dropped += len(dropped)
            future = self._pool.submit(fn, *args)
            if droppable:
                self._waiting.append((key, future))
        return future, dropped

    def waiting(self) -> int:
        """Jobs submitted and not started yet."""
        with self._lock:
            self._forget_started()
            return len(self._waiting)

    def _forget_started(self) -> None:
        # One worker takes jobs in order: the started ones are at the front.
        while self._waiting and (self._waiting[0][1].running() or self._waiting[0][1].done()):
            self._waiting.popleft()

    def shutdown(self, *, wait: bool = True) -> None:
        """Cancel what waits, finish the running job (when wait), stop the thread."""
        self._pool.shutdown(wait=wait, cancel_futures=True)


__all__ = ['DropOldestWorker']
