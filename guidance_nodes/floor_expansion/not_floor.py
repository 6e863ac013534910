"""Step: what the depth camera says is no floor (seen obstacles, the floor under them, the wearer) is cut."""
from __future__ import annotations

import numpy as np

from guidance_nodes.floor_expansion.frame_context import FrameContext


def drop_not_floor(mask: np.ndarray, context: FrameContext) -> np.ndarray:
    """Step: the mask without seen obstacles, the floor under them and the wearer's body."""
    return mask & ~context.not_floor


__all__ = ['drop_not_floor']
