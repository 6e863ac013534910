# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
What the refinement steps share for one frame (FrameContext), and the watershed's verdict (Sides).

Every step is `step(mask, context) -> mask`: it reads the context and the mask so far and returns
a new mask; it modifies neither. All arrays are at working resolution.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from guidance_nodes.floor_expansion.colour_model import colour_model
from guidance_nodes.floor_expansion.colour_model import ColourModel
from guidance_nodes.floor_expansion.depth_evidence import DepthEvidence
from guidance_nodes.floor_expansion.expansion_options import ExpansionOptions
from guidance_nodes.floor_expansion.superpixel_flood import Claims
from guidance_nodes.floor_expansion.superpixels import Superpixels
from guidance_nodes.floor_expansion.working_grid import below_horizon
from guidance_nodes.floor_expansion.working_grid import Box
from guidance_nodes.floor_expansion.working_grid import far_ahead
from guidance_nodes.floor_expansion.working_grid import far_ahead_box
from guidance_nodes.floor_expansion.working_grid import ray_plane_cosines
from guidance_nodes.floor_expansion.working_grid import WorkingGrid
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.rig import Rig
import numpy as np


@dataclass(frozen=True, eq=False)
class Sides:
    """The watershed's verdict where colour cannot tell floor from wall."""

    ambiguous: np.ndarray              # (h, w) pixels of superpixels as like the walls as the seed
    # (h, w) pixels the flood gives to the floor (all: nothing to decide)
    basin: np.ndarray
    # (h, w) the floor side far ahead (None: no far-ahead region)
    far_side: np.ndarray | None


@dataclass(frozen=True, eq=False)
class FrameContext:
    """One frame's evidence, as the refinement steps read it."""

    options: ExpansionOptions
    grid: WorkingGrid
    superpixels: Superpixels
    evidence: DepthEvidence            # seeds, seen obstacles, hidden floor
    plane: FloorPlane                  # fisheye frame
    cos_n: np.ndarray                  # (h, w) n . v of every ray (negative: below the horizon)
    # (h, w) below the horizon by its margin, inside the image circle
    horizon: np.ndarray
    not_floor: np.ndarray              # (h, w) seen obstacles, the floor under them, the wearer
    below: np.ndarray                  # (h, w) horizon and not not_floor: where floor may be
    allowed: np.ndarray                # (L,) superpixels mostly below: growing may enter them
    colour: ColourModel                # the seed's colours and what they say of every superpixel
    far_box: Box | None = None         # the box of the far-ahead region (when a step needs it)
    # (h, w) floor at least far_ahead.min_m ahead, in its cone
    far_ahead: np.ndarray | None = None
    floor: np.ndarray | None = None    # (L,) superpixels region growing took (set once it ran)
    # the superpixel flood's verdict (set once it ran; None: it is off)
    claims: Claims | None = None
    sides: Sides | None = None         # the watershed's verdict (set once it ran; None: it is off)


Step = Callable[[np.ndarray, FrameContext], np.ndarray]


def needs_far_ahead(options: ExpansionOptions) -> bool:
    """Whether a step that is on looks at the floor far ahead (they need the watershed)."""
    o = options
    return o.watershed.enabled and (o.border_completion.enabled or o.far_pockets.enabled
                                    or o.far_markers.enabled)


def frame_context(sp: Superpixels, evidence: DepthEvidence, rig: Rig, grid: WorkingGrid,
                  options: ExpansionOptions) -> FrameContext | None:
    """
    Gather a frame's geometry and colour model, before growing.

    None when the seed covers no superpixel below the horizon.
    """
    o = options
    plane = evidence.plane.transformed(rig.T_fisheye_depth)
    cos_n = ray_plane_cosines(grid, plane)
    horizon = below_horizon(cos_n, grid.valid, o.geometry.horizon_margin_deg)
    not_floor = evidence.seen | evidence.hidden
    # obstacles, their feet and the wearer are no floor, nor a way to it
    below = horizon & ~not_floor
    # shares of the pixels inside the circle
    allowed = sp.share(below) >= o.geometry.below_horizon_fraction
    colour = colour_model(sp, evidence.seeds, allowed, horizon, evidence.seen, grid.valid, o)
    if colour is None:
        return None
    far_box = far_ahead_box(grid, cos_n, plane, o.far_ahead) if needs_far_ahead(o) else None
    far = None
    if far_box is not None:
        far = np.zeros(cos_n.shape, bool)
        far[far_box] = far_ahead(grid, cos_n[far_box], plane, o.far_ahead, far_box)
    return FrameContext(options=o, grid=grid, superpixels=sp, evidence=evidence, plane=plane,
                        cos_n=cos_n,
                        horizon=horizon, not_floor=not_floor, below=below, allowed=allowed,
                        colour=colour,
                        far_box=far_box, far_ahead=far)


__all__ = ['FrameContext', 'Sides', 'Step', 'frame_context', 'needs_far_ahead']
