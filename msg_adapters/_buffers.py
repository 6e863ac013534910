# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Reading numeric message fields without copies, whatever container holds them."""
from __future__ import annotations

import array
from typing import Any

import numpy as np


def as_array(values: Any, dtype: Any) -> np.ndarray:
    """
    1-D read-only view of a numeric field as dtype; zero-copy whenever the layout allows.

    rclpy fills uint8[]/float32[] fields with array.array, rosbags with numpy arrays, other code
    may hand bytes or a list. The view is read-only, so that code reading a message can never
    change it by accident (copy it to write).
    """
    dtype = np.dtype(dtype)
    if isinstance(values, np.ndarray):
        out = values.reshape(-1)
        if out.dtype != dtype:
            out = (
                out.view(dtype) if out.dtype.itemsize == dtype.itemsize == 1 else out.astype(dtype)
            )
    elif isinstance(values, array.array):
        same = np.dtype(values.typecode) == dtype or values.itemsize == dtype.itemsize == 1
        out = np.frombuffer(values, dtype=dtype) if same else np.asarray(values, dtype=dtype)
    elif isinstance(values, (bytes, bytearray, memoryview)):
        out = np.frombuffer(values, dtype=dtype)
    else:
        out = np.asarray(list(values), dtype=dtype).reshape(-1)
    out = out.view()
    out.flags.writeable = False
    return out


def as_bytes(values: Any) -> np.ndarray:
    """Return a uint8[] field (Image.data, PointCloud2.data) as a read-only 1-D uint8 view."""
    return as_array(values, np.uint8)
