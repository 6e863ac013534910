# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The watershed step: where colour cannot tell floor from wall, the edge decides."""
from __future__ import annotations

from guidance_nodes.floor_expansion.expander import FloorExpander
from guidance_nodes.floor_expansion.expansion_options import ExpansionOptions
from guidance_nodes.options import with_values
import numpy as np
from rendered_room import precision_recall
from rendered_room import Rect
from rendered_room import render
from rendered_room import room_scene
from rendered_room import stage1 as run_stage1


def test_a_sunlit_patch_on_a_grey_floor_between_grey_walls_stays_floor(rig):
    # Grey floor, grey walls (colour cannot tell them apart, the watershed decides) and a bright
    # sunlit patch on the near floor beside the wearer, whose strong edges the watershed meets.
    scene = room_scene()
    scene[0] = Rect(2, 0.0, (-50, -1.5, 0), (6, 1.5, 0), (150, 150, 150), floor=True)
    scene[1] = Rect(1, 1.5, (-50, 1.5, 0), (6, 1.5, 3), (165, 165, 165))
    scene[2] = Rect(1, -1.5, (-50, -1.5, 0), (6, -1.5, 3), (165, 165, 165))
    scene.insert(1, Rect(2, 0.001, (0.1, 0.2, 0.001), (0.9, 1.5, 0.001), (240, 240, 240),
                         floor=True))
    lit = render(rig, scene)
    stage1 = run_stage1(rig, lit.depth_m)
    patch = lit.truth & (lit.bgr.min(axis=2) > 215)
    assert np.count_nonzero(patch) > 5000
    plain = with_values(ExpansionOptions(), {'watershed.near_m': 0.0, 'holes.enabled': False,
                                             'border_band.enabled': False})
    for options in (ExpansionOptions(), plain):
        result = FloorExpander(rig, options=options).expand(lit.bgr, stage1.plane,
                                                            stage1.floor_mask,
                                                            obstacle_points=stage1.obstacle_points)
        precision, recall = precision_recall(result.mask, lit.truth)
        assert precision >= 0.97 and recall >= 0.95, (options, precision, recall)
        assert np.count_nonzero(result.mask & patch) >= 0.9 * np.count_nonzero(patch)
        # Grey on grey: the watershed decided somewhere.
        assert result.context.sides is not None and result.context.sides.ambiguous.any()
