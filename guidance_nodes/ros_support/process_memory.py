# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Allocator settings for node processes that handle camera-sized images every frame."""
from __future__ import annotations

import ctypes
import ctypes.util

_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3   # glibc mallopt parameters


def keep_freed_image_memory(*, mmap_threshold_bytes: int = 32 << 20,
                            trim_threshold_bytes: int = 256 << 20) -> bool:
    """
    Let glibc keep freed image buffers for the next frame.

    Instead of returning them to the system: by default every buffer over a few hundred kB is a
    fresh mmap, so a full-size picture (3.7 MB per copy) then has its pages faulted in again each
    frame, which costs more than drawing it. False where mallopt is not available (not glibc).
    """
    name = ctypes.util.find_library('c')
    try:
        libc = ctypes.CDLL(name) if name else None
        return bool(libc and libc.mallopt(_M_MMAP_THRESHOLD, mmap_threshold_bytes)
                    and libc.mallopt(_M_TRIM_THRESHOLD, trim_threshold_bytes))
    except (OSError, AttributeError):
        return False
