# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Step.

What the depth camera says is no floor (seen obstacles, the floor under them, the wearer) is cut.
"""
from __future__ import annotations

from guidance_nodes.floor_expansion.frame_context import FrameContext
import numpy as np


def drop_not_floor(mask: np.ndarray, context: FrameContext) -> np.ndarray:
    """Step: the mask without seen obstacles, the floor under them and the wearer's body."""
    return mask & ~context.not_floor


__all__ = ['drop_not_floor']
