# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Border completion: refused superpixels on the floor's border far ahead give floor pixels."""
from __future__ import annotations

from guidance_nodes.floor_expansion.expander import FloorExpander
from guidance_nodes.floor_expansion.expansion_options import ExpansionOptions
from guidance_nodes.options import with_values
from rendered_room import precision_recall
from rendered_room import stage1 as run_stage1


def test_border_completion_keeps_to_the_far_floor_ahead(rig, room):
    """Completing refused border superpixels far ahead adds no false floor to the rendered room."""
    stage1 = run_stage1(rig, room.depth_m)
    masks = {}
    for on in (False, True):
        expander = FloorExpander(rig, options=with_values(ExpansionOptions(),
                                                          {'border_completion.enabled': on}))
        masks[on] = expander.expand(room.bgr, stage1.plane, stage1.floor_mask,
                                    obstacle_points=stage1.obstacle_points).mask
    precision, recall = precision_recall(masks[True], room.truth)
    assert precision >= 0.98 and recall >= precision_recall(masks[False], room.truth)[1] - 0.01, (
        precision, recall,)
