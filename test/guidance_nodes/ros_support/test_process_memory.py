# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""keep_freed_image_memory: freed image buffers are reused instead of mapped afresh (glibc)."""
from __future__ import annotations

import platform
import subprocess
import sys

from guidance_nodes.ros_support.process_memory import keep_freed_image_memory
import pytest

# A node's frame: a decoded picture, a scaled copy and a float working copy, all freed again.
# After a first frame, count the minor page faults that 30 more frames cost.
_PROBE = """
import resource, sys
import numpy as np
from guidance_nodes.ros_support.process_memory import keep_freed_image_memory
if sys.argv[1] == "keep":
    assert keep_freed_image_memory()
def frame(i):
    a = np.full((960, 1280, 3), 1, np.uint8)
    b = np.full((480 + i % 3, 640, 3), 1, np.uint8)
    c = a.astype(np.float32)
    return a.nbytes + b.nbytes + c.nbytes
pages = frame(0) // resource.getpagesize()
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for i in range(1, 31):
    frame(i)
print(pages, resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
"""


def _pages_and_faults(mode: str) -> tuple[int, int]:
    done = subprocess.run([sys.executable, '-c', _PROBE, mode], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 0, done.stderr
    pages, faults = done.stdout.split()
    return int(pages), int(faults)


@pytest.mark.skipif(platform.libc_ver()[0] != 'glibc', reason='mallopt is glibc only')
def test_frames_after_the_first_reuse_the_freed_pictures():
    pages, faults = _pages_and_faults('keep')
    # 30 frames fault in a small part of one frame's buffers (glibc alone: ~1/3)
    assert faults < pages // 20


def test_it_says_whether_it_took_effect():
    # mallopt exists in glibc only
    assert keep_freed_image_memory() is (platform.libc_ver()[0] == 'glibc')
