# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
A node module stand-in for test_graph.

Prints OpenCV's worker threads and the BLAS thread setting.
"""
import os

import cv2


def main() -> int:
    print(f'opencv {cv2.getNumThreads()} openblas {os.environ.get("OPENBLAS_NUM_THREADS")}')
    return 0
