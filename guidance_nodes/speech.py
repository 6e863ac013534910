# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
espeak-ng, never blocking the caller: to the speaker, or one WAV file per utterance.

One worker thread runs one espeak-ng process at a time. To the speaker, a newer command
replaces one still waiting, in its place (an old direction is worse than none), but a door
announcement (`Door ...`, said once) neither replaces nor is replaced: the way first, then the
door, as the guidance node publishes them. Into WAV files every command is kept, in order, each in
a new file (existing files are never overwritten).
Without espeak-ng the speaker says so once (``unavailable_reason``) and ignores commands. Where
espeak-ng is missing but its predecessor espeak is there (rosdep's `espeak` key installs it), that
is used: it takes the same command line.
"""
from __future__ import annotations

import collections
from dataclasses import dataclass
from pathlib import Path
import re
import shutil
import subprocess
import threading
import time
from typing import Callable

from guidance_nodes.door_announcer import is_announcement
from guidance_nodes.options import option

_MAX_WAV_BACKLOG = 100
FALLBACK_EXECUTABLES = {'espeak-ng': 'espeak'}


@dataclass(frozen=True)
class SpeechOptions:
    """How espeak-ng is run."""

    executable: str = option('espeak-ng', 'the espeak-ng program (a name on PATH or a path)')
    voice: str = option('', 'espeak-ng voice (-v); empty: its default')
    words_per_minute: int = option(0, 'espeak-ng speed (-s); 0: its default', low=0, high=1000)
    timeout_s: float = option(20.0, 'an utterance that takes longer is killed (s)', low=0.1,
                              high=600.0)


@dataclass(frozen=True)
class Utterance:
    text: str
    wav_path: Path | None         # None: to the speaker
    returncode: int
    error: str = ''
    latency_s: float = 0.0        # from say() to the end of espeak-ng


def _newest_command_in_place(queue: collections.deque, item: tuple[str,
                                                                   float]) -> collections.deque:
    """
    Return the speaker's queue with item added.

    A command takes the place of the waiting commands (the first of them), announcements stay, and
    an announcement is added at the end.
    """
    if is_announcement(item[0]):
        return collections.deque([*queue, item])
    out, placed = collections.deque(), False
    for waiting in queue:
        if is_announcement(waiting[0]):
            out.append(waiting)
        elif not placed:
            out.append(item)
            placed = True
    if not placed:
        out.append(item)
    return out


class Speaker:
    """Queue text for espeak-ng; ``say`` returns at once. ``on_done`` is called from the worker."""

    def __init__(self, *, wav_dir: str | Path | None = None,
                 options: SpeechOptions = SpeechOptions(),
                 on_done: Callable[[Utterance], None] | None = None) -> None:
        self.options = options
        self.wav_dir = Path(wav_dir) if wav_dir else None
        self._on_done = on_done
        fallback = FALLBACK_EXECUTABLES.get(options.executable)
        self._path = shutil.which(options.executable) or (shutil.which(fallback) if fallback
                                                          else None)
        # (text, queued at)
        self._queue: collections.deque[tuple[str, float]] = collections.deque()
        self._cond = threading.Condition()
        self._busy = False
        self._closed = False
        self._counter = 0
        self._worker: threading.Thread | None = None
        self.spoken: list[Utterance] = []

    @property
    def available(self) -> bool:
        return self._path is not None

    @property
    def unavailable_reason(self) -> str:
        return (
            '' if self._path
            else f'{self.options.executable} is not installed (not on PATH); speech is off')

    def say(self, text: str) -> bool:
        """
        Queue text.

        False (and nothing queued) when espeak-ng is missing or the text is empty.
        """
        if not self.available or not text.strip() or self._closed:
            return False
        if self.wav_dir is not None:
            self.wav_dir.mkdir(parents=True, exist_ok=True)
        with self._cond:
            if self.wav_dir is None:
                self._queue = _newest_command_in_place(self._queue, (text, time.monotonic()))
            else:
                if len(self._queue) >= _MAX_WAV_BACKLOG:
                    self._queue.popleft()
                self._queue.append((text, time.monotonic()))
            self._ensure_worker()
            self._cond.notify()
        return True

    def wait_idle(self, timeout_s: float = 10.0) -> bool:
        """Block until nothing is queued or running (for tests and shutdown); False on timeout."""
        with self._cond:
            return self._cond.wait_for(lambda: not self._queue and not self._busy,
                                       timeout=timeout_s)

    def close(self) -> None:
        with self._cond:
            self._closed = True
            self._queue.clear()
            self._cond.notify_all()

    def _ensure_worker(self) -> None:
        if self._worker is None or not self._worker.is_alive():
            self._worker = threading.Thread(target=self._run, name='espeak-ng', daemon=True)
            self._worker.start()

    def _run(self) -> None:
        while True:
            with self._cond:
                self._cond.wait_for(lambda: self._queue or self._closed)
                if self._closed:
                    return
                text, queued_s = self._queue.popleft()
                self._busy = True
            result = self._speak(text, queued_s)
            with self._cond:
                self.spoken.append(result)
                self._busy = False
                self._cond.notify_all()
            if self._on_done is not None:
                self._on_done(result)

    def _speak(self, text: str, queued_s: float) -> Utterance:
        wav_path = self._next_wav_path(text) if self.wav_dir is not None else None
        cmd = [self._path]
        if self.options.voice:
            cmd += ['-v', self.options.voice]
        if self.options.words_per_minute > 0:
            cmd += ['-s', str(self.options.words_per_minute)]
        if wav_path is not None:
            cmd += ['-w', str(wav_path)]
        cmd += ['--', text]
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True,
                                  timeout=self.options.timeout_s)
        except (OSError, subprocess.TimeoutExpired) as err:
            return Utterance(text, wav_path, -1, str(err), time.monotonic() - queued_s)
        return Utterance(text, wav_path, proc.returncode, proc.stderr.strip()[-300:],
                         time.monotonic() - queued_s)

    def _next_wav_path(self, text: str) -> Path:
        """Return a new file name: NNNN_<words>.wav, skipping names that exist."""
        slug = re.sub(r'[^A-Za-z0-9]+', '_', text).strip('_')[:40] or 'utterance'
        while True:
            self._counter += 1
            path = self.wav_dir / f'{self._counter:04d}_{slug}.wav'
            if not path.exists():
                return path
