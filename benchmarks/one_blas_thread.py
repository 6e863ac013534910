# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Imported first by a benchmark (before numpy): one BLAS thread, as node_main gives every node.

A threaded BLAS on two busy cores makes small matrix products slow and their sums vary in the
last bits from run to run (a sector score moved by one between runs).
"""
import os

for _name in ('OPENBLAS_NUM_THREADS', 'OMP_NUM_THREADS', 'MKL_NUM_THREADS'):
    os.environ.setdefault(_name, '1')
