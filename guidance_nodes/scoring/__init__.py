# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Scores against a bag's ground truth.

Floor (P, R, A1, A2, AR), doors, sectors and grid; case.py scores a case.
"""
