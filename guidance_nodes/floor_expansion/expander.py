# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
FloorExpander.

Stage 2 for one rig, the pipeline from superpixels and depth evidence to the floor mask.

prepare(bgr) -> Superpixels and depth_evidence(plane, depth_mask) -> DepthEvidence are the two
halves a node computes in parallel; expand_from(superpixels, evidence) grows the floor by colour
from the seed and runs the refinement STEPS in order; expand() does all of it at once.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from dataclasses import field
import time
from typing import Callable

from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from guidance_nodes.floor_drops import DropEdge
from guidance_nodes.floor_expansion.border_band import join_border_band
from guidance_nodes.floor_expansion.border_completion import complete_far_border
from guidance_nodes.floor_expansion.claimed_floor import flood_claims
from guidance_nodes.floor_expansion.claimed_floor import join_claimed
from guidance_nodes.floor_expansion.depth_evidence import depth_evidence
from guidance_nodes.floor_expansion.depth_evidence import DepthEvidence
from guidance_nodes.floor_expansion.expansion_options import ExpansionOptions
from guidance_nodes.floor_expansion.far_pockets import fill_far_pockets
from guidance_nodes.floor_expansion.frame_context import frame_context
from guidance_nodes.floor_expansion.frame_context import FrameContext
from guidance_nodes.floor_expansion.frame_context import Step
from guidance_nodes.floor_expansion.growing import grow
from guidance_nodes.floor_expansion.holes import fill_holes
from guidance_nodes.floor_expansion.not_floor import drop_not_floor
from guidance_nodes.floor_expansion.shadow_pockets import fill_shadow_pockets
from guidance_nodes.floor_expansion.superpixels import superpixel_recipe
from guidance_nodes.floor_expansion.superpixels import SuperpixelMaker
from guidance_nodes.floor_expansion.superpixels import Superpixels
from guidance_nodes.floor_expansion.watershed import floor_sides
from guidance_nodes.floor_expansion.watershed import keep_floor_side
from guidance_nodes.floor_expansion.working_grid import upscale
from guidance_nodes.floor_expansion.working_grid import working_grid
from guidance_nodes.geometry.camera_models import depth_model
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.plane_area import area_on_plane_m2
from guidance_nodes.image_check import ImageCheck
from guidance_nodes.image_check import UnusableImage
from guidance_nodes.rig import Rig
import numpy as np


@dataclass(frozen=True)
class PipelineStep:
    """
    One refinement of the grown floor.

    Its name, whether the options switch it on, and the step.
    """

    name: str
    is_on: Callable[[ExpansionOptions], bool]
    run: Step


# The refinements after region growing, in this order (DESIGN.md, "Floor expansion pipeline").
STEPS = (
    PipelineStep('flood', lambda o: o.flood.enabled, join_claimed),
    PipelineStep('watershed', lambda o: o.watershed.enabled, keep_floor_side),
    PipelineStep('border_completion', lambda o: o.watershed.enabled
                 and o.border_completion.enabled,
                 complete_far_border),
    PipelineStep('not_floor', lambda o: True, drop_not_floor),
    PipelineStep('border_band', lambda o: o.border_band.enabled, join_border_band),
    PipelineStep('shadow_pockets', lambda o: o.shadow_pockets.enabled, fill_shadow_pockets),
    PipelineStep('far_pockets', lambda o: o.watershed.enabled and o.far_pockets.enabled,
                 fill_far_pockets),
    PipelineStep('holes', lambda o: o.holes.enabled, fill_holes),
)


@dataclass(frozen=True)
class ExpansionResult:
    """
    Stage 2's answer for one frame.

    The expanded floor mask (all zero on failure) and its figures.
    """

    mask: np.ndarray                    # (H, W) bool, fisheye pixels of expanded floor
    failure: Failure | None = None      # why the mask is empty, when it is
    a1_m2: float = 0.0                  # floor area from depth alone
    a2_m2: float = 0.0                  # floor area after expansion
    seed_superpixels: int = 0
    floor_superpixels: int = 0
    timings_ms: dict[str, float] = field(default_factory=dict)
    # working-resolution evidence (pictures)
    context: FrameContext | None = field(default=None, repr=False)

    @property
    def reason(self) -> str:
        """Return the failure's message ('' when the floor was expanded)."""
        return '' if self.failure is None else self.failure.message

    @property
    def area_ratio(self) -> float:
        """AR = A2 / A1 (0 when there is no depth floor)."""
        return self.a2_m2 / self.a1_m2 if self.a1_m2 > 0 else 0.0


class FloorExpander:
    """Stage 2 for one rig: fisheye image + plane + depth floor mask -> expanded floor mask."""

    def __init__(self, rig: Rig, *, options: ExpansionOptions = ExpansionOptions()) -> None:
        self.rig = rig
        self.options = options
        self.model = fisheye_model(rig.fisheye)
        self.depth = depth_model(rig.depth)
        self.grid = working_grid(self.model, options.geometry.work_scale)
        self.steps = tuple(step for step in STEPS if step.is_on(options))
        self._maker = SuperpixelMaker(self.grid, options)
        self._full_valid = self.model.pixel_rays()[1]
        self._image_check = ImageCheck(self._full_valid, options.image_check)

    def prepare(self, bgr: np.ndarray) -> Superpixels:
        """
        Compute the image half of expand().

        Superpixels and their colour histograms (UnusableImage, a ValueError with its Failure: not
        this rig's fisheye image, or no picture). A node runs it as the frame arrives, while the
        depth floor is computed.
        """
        failure = self._image_failure(bgr)
        if failure:
            raise UnusableImage(failure)
        return self._maker.make(bgr)

    def depth_evidence(self, plane: FloorPlane | None, depth_mask: np.ndarray | None, *,
                       obstacle_points: np.ndarray | None = None,
                       drops: DropEdge | None = None) -> DepthEvidence | Failure:
        """
        Compute the depth half of expand(), or tell why it is no use.

        It holds the plane, mask, obstacle points in the depth frame and the drop edge. A node
        computes it while the superpixels are made.
        """
        return depth_evidence(plane, depth_mask, obstacle_points, rig=self.rig, depth=self.depth,
                              model=self.model,
                              grid=self.grid, options=self.options, drops=drops)

    def expand(self, image: np.ndarray | Superpixels, plane: FloorPlane | None,
               depth_mask: np.ndarray | None,
               *, obstacle_points: np.ndarray | None = None, drops: DropEdge
               | None = None) -> ExpansionResult:
        """
        image.

        The fisheye BGR image or prepare()'s superpixels of it; plane and obstacle_points in the
        depth frame; depth_mask the depth floor mask; drops where the floor drops away (nothing
        past it grows).
        """
        failure = None if isinstance(image, Superpixels) else self._image_failure(image)
        if failure:
            return self._no_floor(failure)
        evidence = self.depth_evidence(plane, depth_mask, obstacle_points=obstacle_points,
                                       drops=drops)
        if isinstance(evidence, Failure):
            return self._no_floor(evidence)
        return self.expand_from(image if isinstance(image, Superpixels)
                                else self._maker.make(image), evidence)

    def expand_from(self, sp: Superpixels, evidence: DepthEvidence | Failure) -> ExpansionResult:
        """Expand the floor from prepare()'s superpixels and depth_evidence() (or its failure)."""
        if isinstance(evidence, Failure):
            return self._no_floor(evidence)
        if sp.recipe != superpixel_recipe(self.options) or evidence.seeds.shape != self.grid.shape:
            return self._no_floor(Failure(Reason.OPTIONS_CHANGED,
                                          'superpixels or depth evidence made with '
                                          'other options (changed meanwhile)'))
        timings = {'seed': evidence.seed_ms, 'superpixels': sp.prepare_ms}
        t1 = time.perf_counter()
        context = frame_context(sp, evidence, self.rig, self.grid, self.options)
        if context is None:
            return self._no_floor(
                Failure(Reason.NO_SEED, 'the depth floor covers no superpixel below the horizon'),
                a1_m2=evidence.a1_m2, timings_ms=timings)
        t2 = time.perf_counter()
        floor, mask = grow(sp, context.colour, context.allowed, context.below,
                           self.options.growing)
        context = dataclasses.replace(context, floor=floor)
        if self.options.flood.enabled:
            # Both sides flood the superpixel graph: the floor follows its gradual change to the
            # rim.
            context = dataclasses.replace(context, claims=flood_claims(context))
        if self.options.watershed.enabled:
            # The edge's verdict where colour is ambiguous: the steps after keep to its floor side.
            context = dataclasses.replace(context, sides=floor_sides(mask, context))
        for step in self.steps:
            mask = step.run(mask, context)
        t3 = time.perf_counter()
        a2 = area_on_plane_m2(context.cos_n[mask], self.grid.omega[mask], context.plane.offset,
                              max_range_m=self.options.areas.max_distance_m)
        full = upscale(mask, self.options.geometry.work_scale, self._full_valid)
        t4 = time.perf_counter()
        timings.update(histograms=(t2 - t1) * 1e3, grow=(t3 - t2) * 1e3, area_upscale=(t4 - t3)
                       * 1e3)
        return ExpansionResult(mask=full, a1_m2=evidence.a1_m2, a2_m2=a2,
                               seed_superpixels=int(context.colour.start.sum()),
                               floor_superpixels=int(floor.sum()), timings_ms=timings,
                               context=context)

    def _image_failure(self, bgr: np.ndarray) -> Failure | None:
        """Why bgr cannot be this rig's fisheye image (None when it can)."""
        full = (self.model.height, self.model.width)
        if bgr.shape[:2] != full or bgr.ndim != 3 or bgr.shape[2] != 3:
            return Failure(
                Reason.BAD_IMAGE,
                f'fisheye image is {bgr.shape}, the rig says {full[1]}x{full[0]} colour')
        return self._image_check.check(bgr)   # a frame with no picture expands nothing (issue 16)

    def _no_floor(self, failure: Failure, **figures) -> ExpansionResult:
        """Return an all-zero mask and why."""
        return ExpansionResult(mask=np.zeros((self.model.height, self.model.width), bool),
                               failure=failure, **figures)


__all__ = ['ExpansionResult', 'FloorExpander', 'PipelineStep', 'STEPS']
