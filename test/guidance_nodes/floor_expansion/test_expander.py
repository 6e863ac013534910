# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
FloorExpander.

The whole of stage 2 on a rendered room and a real 185 deg fisheye; its step order.
"""
from __future__ import annotations

from dataclasses import replace
import math
from pathlib import Path
import re

import cv2
from guidance_nodes.failure import Reason
from guidance_nodes.floor_expansion.expander import FloorExpander
from guidance_nodes.floor_expansion.expander import STEPS
from guidance_nodes.floor_expansion.expansion_options import ExpansionOptions
from guidance_nodes.floor_expansion.expansion_options import SuperpixelOptions
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.options import leaves
from guidance_nodes.options import with_values
from guidance_nodes.paths import real_data
from guidance_nodes.rig import DepthIntrinsics
from guidance_nodes.rig import FisheyeIntrinsics
from guidance_nodes.rig import Rig
from guidance_nodes.scoring.labels import label_mask
from guidance_nodes.scoring.labels import load_labels
from guidance_nodes.scoring.labels import precision_recall as score_labels
from guidance_nodes.scoring.labels import self_agreement
import numpy as np
import pytest
from rendered_room import precision_recall
from rendered_room import Rect
from rendered_room import render
from rendered_room import room_scene
from rendered_room import stage1 as run_stage1

DESIGN = Path(__file__).resolve().parents[3] / 'DESIGN.md'


def test_expansion_recovers_the_floor_of_a_rendered_room(rig, room, expander):
    stage1 = run_stage1(rig, room.depth_m)
    result = expander.expand(room.bgr, stage1.plane, stage1.floor_mask,
                             obstacle_points=stage1.obstacle_points)
    precision, recall = precision_recall(result.mask, room.truth)
    assert precision >= 0.98 and recall >= 0.95, (precision, recall)
    assert result.mask.shape == (rig.fisheye.height,
                                 rig.fisheye.width) and result.mask.dtype == bool
    assert result.a1_m2 > 1.0 and result.area_ratio > 2.0
    assert result.failure is None and result.reason == ''


def test_prepared_superpixels_give_the_same_floor_as_the_image(rig, room, expander):
    stage1 = run_stage1(rig, room.depth_m)
    prepared = expander.prepare(room.bgr)
    from_image = expander.expand(room.bgr, stage1.plane, stage1.floor_mask,
                                 obstacle_points=stage1.obstacle_points)
    from_prepared = expander.expand(prepared, stage1.plane, stage1.floor_mask,
                                    obstacle_points=stage1.obstacle_points)
    assert np.array_equal(from_image.mask, from_prepared.mask) and from_prepared.mask.any()
    assert from_prepared.timings_ms['superpixels'] == prepared.prepare_ms > 0


def test_the_depth_half_and_the_image_half_give_the_floor_of_expand(rig, room, expander):
    stage1 = run_stage1(rig, room.depth_m)
    whole = expander.expand(room.bgr, stage1.plane, stage1.floor_mask,
                            obstacle_points=stage1.obstacle_points)
    evidence = expander.depth_evidence(stage1.plane, stage1.floor_mask,
                                       obstacle_points=stage1.obstacle_points)
    halves = expander.expand_from(expander.prepare(room.bgr), evidence)
    assert np.array_equal(whole.mask, halves.mask) and halves.mask.any()
    assert (
        halves.a1_m2 == whole.a1_m2 > 0 and evidence.seeds.any() and halves.timings_ms['seed'] > 0
    )
    no_plane = expander.depth_evidence(None, stage1.floor_mask)
    assert no_plane.code is Reason.NO_PLANE and 'no floor plane' in no_plane.message
    wrong_size = expander.depth_evidence(stage1.plane, stage1.floor_mask[:100])
    assert wrong_size.code is Reason.BAD_DEPTH_MASK and 'the rig says' in wrong_size.message
    # The depth half's failure passes through the image half.
    assert expander.expand_from(expander.prepare(room.bgr), no_plane).failure is no_plane


def test_prepare_refuses_an_image_of_another_size(expander):
    with pytest.raises(ValueError, match='the rig says'):
        expander.prepare(np.zeros((480, 640, 3), np.uint8))


def test_nothing_above_the_horizon_or_outside_the_image_circle(rig, room, expander):
    stage1 = run_stage1(rig, room.depth_m)
    result = expander.expand(room.bgr, stage1.plane, stage1.floor_mask)
    rays, valid = fisheye_model(rig.fisheye).pixel_rays()
    n = stage1.plane.transformed(rig.T_fisheye_depth).normal
    cos_n = np.nan_to_num(rays @ n.astype(np.float32), nan=1.0)
    assert not np.any(result.mask & ~valid)
    # The mask is upscaled from the working grid: allow a pixel's slack at the horizon's margin.
    assert not np.any(result.mask & (cos_n > -math.sin(math.radians(0.5))))


def test_bad_inputs_give_an_empty_mask_and_a_reason(rig, room, expander):
    stage1 = run_stage1(rig, room.depth_m)
    full = (rig.fisheye.height, rig.fisheye.width)
    cases = [
        (room.bgr[:480, :640], stage1.plane, stage1.floor_mask, 'the rig says 1280x960',
         Reason.BAD_IMAGE),
        (room.bgr, None, stage1.floor_mask, 'no floor plane', Reason.NO_PLANE),
        (room.bgr, stage1.plane, stage1.floor_mask[:100], 'depth floor mask is',
         Reason.BAD_DEPTH_MASK),
        (room.bgr, stage1.plane, np.zeros_like(stage1.floor_mask), 'covers no superpixel',
         Reason.NO_SEED),
    ]
    for bgr, plane, mask, why, code in cases:
        result = expander.expand(bgr, plane, mask)
        assert result.mask.shape == full and not result.mask.any()
        assert why in result.reason and result.failure.code is code


def test_superpixels_made_with_other_options_are_refused_not_misread(rig, room, expander):
    stage1 = run_stage1(rig, room.depth_m)
    evidence = expander.depth_evidence(stage1.plane, stage1.floor_mask,
                                       obstacle_points=stage1.obstacle_points)
    other = FloorExpander(rig, options=replace(ExpansionOptions(),
                                               superpixels=SuperpixelOptions(count=400)))
    result = other.expand_from(expander.prepare(room.bgr), evidence)
    assert result.failure.code is Reason.OPTIONS_CHANGED and not result.mask.any()
    # Growing options do not change the superpixels: those of the first expander serve.
    tuned = FloorExpander(rig, options=with_values(ExpansionOptions(),
                                                   {'growing.similarity_min': 0.75}))
    assert tuned.expand_from(expander.prepare(room.bgr), evidence).failure is None


def test_inputs_are_not_modified(rig, room, expander):
    stage1 = run_stage1(rig, room.depth_m)
    bgr, mask, obstacles = room.bgr.copy(), stage1.floor_mask.copy(), stage1.obstacle_points.copy()
    expander.expand(room.bgr, stage1.plane, stage1.floor_mask,
                    obstacle_points=stage1.obstacle_points)
    np.testing.assert_array_equal(bgr, room.bgr)
    np.testing.assert_array_equal(mask, stage1.floor_mask)
    np.testing.assert_array_equal(obstacles, stage1.obstacle_points)


def _context_arrays(context) -> dict[str, np.ndarray]:
    """Every array a step can read in a frame context (copies)."""
    out = {}
    for holder, prefix in ((context, ''), (context.colour, 'colour.'), (context.sides, 'sides.'),
                           (context.evidence, 'evidence.'), (context.superpixels, 'superpixels.')):
        for name, value in vars(holder).items():
            if isinstance(value, np.ndarray):
                out[prefix + name] = value.copy()
    return out


def test_no_step_modifies_its_mask_or_the_context(rig, room):
    stage1 = run_stage1(rig, room.depth_m)
    options = with_values(ExpansionOptions(), {'holes.enabled': True})
    result = FloorExpander(rig, options=options).expand(room.bgr, stage1.plane, stage1.floor_mask,
                                                        obstacle_points=stage1.obstacle_points)
    context = result.context
    before = _context_arrays(context)
    mask = context.floor[context.superpixels.labels] & context.below
    kept = mask.copy()
    for step in STEPS:
        out = step.run(mask, context)
        assert out is not mask and out.shape == mask.shape and out.dtype == bool, step.name
        assert np.array_equal(mask, kept), f'{step.name} modified its mask'
    after = _context_arrays(context)
    assert before.keys() == after.keys() and len(before) > 20
    changed = [name for name in before
               if not np.array_equal(before[name], after[name],
                                     equal_nan=before[name].dtype.kind == 'f')]
    assert not changed, changed


def _design_steps() -> list[tuple[str, str]]:
    """(name, its line) of the numbered steps in DESIGN.md's 'Floor expansion pipeline' section."""
    text = DESIGN.read_text()
    section = text.split('## Floor expansion pipeline', 1)[1].split('\n## ', 1)[0]
    return [(m.group(1), m.group(0)) for m in re.finditer(r'^\d+\. `(\w+)`.*$', section,
                                                          re.MULTILINE)]


def test_the_steps_run_in_the_order_design_md_gives_each_switched_by_its_group(rig):
    documented = _design_steps()
    assert [name for name, _ in documented] == [step.name for step in STEPS]
    assert [step.name for step in FloorExpander(rig).steps] == \
        ['flood', 'watershed', 'border_completion', 'not_floor', 'border_band', 'shadow_pockets',
         'far_pockets']
    known = {leaf.path for leaf in leaves(ExpansionOptions())}
    for name, line in documented:
        # Every option DESIGN.md names exists ...
        for path in re.findall(r'`(\w+\.\w+)`', line):
            assert path in known, f'DESIGN.md names {path}, which is no option'
        switch = f'{name}.enabled'
        if switch not in known:   # not_floor: always on
            continue
        # ... and a step's own group switches it, as DESIGN.md says.
        assert f'`{switch}`' in line, f'DESIGN.md does not name the switch of {name}'
        default = getattr(ExpansionOptions(), name).enabled
        flipped = FloorExpander(rig, options=with_values(ExpansionOptions(),
                                                         {switch: not default}))
        assert (name in [s.name for s in flipped.steps]) != default, name
        assert 'not_floor' in [s.name for s in flipped.steps]
    no_watershed = FloorExpander(rig, options=with_values(ExpansionOptions(),
                                                          {'watershed.enabled': False}))
    assert [s.name for s in no_watershed.steps] == ['flood', 'not_floor', 'border_band',
                                                    'shadow_pockets']


def test_a_two_coloured_floor_keeps_both_colours(rig):
    # Left half of the floor carpet-red, right half beige; the depth camera sees both halves.
    scene = room_scene()
    scene[0] = Rect(2, 0.0, (-50, -1.5, 0), (6, 0.0, 0), (120, 160, 190), floor=True)
    scene.insert(1, Rect(2, 0.0, (-50, 0.0, 0), (6, 1.5, 0), (70, 60, 170), floor=True))
    room2 = render(rig, scene)
    stage1 = run_stage1(rig, room2.depth_m)
    result = FloorExpander(rig).expand(room2.bgr, stage1.plane, stage1.floor_mask,
                                       obstacle_points=stage1.obstacle_points)
    precision, recall = precision_recall(result.mask, room2.truth)
    assert precision >= 0.97 and recall >= 0.93, (precision, recall)


# ----------------------------------------------------------------------------- a real fisheye

KOMATSU = real_data('ocam_corridor_komatsu')
# The stated plane: the camera looks horizontally (the corridor's vanishing point lies 0.3 deg
# above the image centre) 0.6 m above the floor: through the calibrated model, the end door's foot
# is 14.3 deg below and its top 32.3 deg above the horizon, so h / H = 0.287 (the grey door's
# edges: 0.274, 0.276), 0.55-0.60 m for doors 2.0-2.1 m tall (0.77 m would need doors 2.7-2.8 m
# tall). The height scales A1 and A2 only; the expanded mask is the same at 0.6 and 0.77 m.
KOMATSU_HEIGHT_M = 0.6
KOMATSU_LABELS = (
    Path(__file__).resolve().parents[2] / 'data' / 'floor_labels' / 'ocam_corridor_komatsu.yaml'
)
# Measured on the hand-labelled floor (inside the model's 185 deg circle): P 0.9738, R 0.8732 (main
# before the superpixel flood: P 0.9828, R 0.6634). The labels' own uncertainty, 6 px: the mask
# eroded by it keeps R 0.98 of itself, dilated P 0.98. The floors are the measured values less a
# margin of 0.003 (about 2300 of the 0.77 M labelled pixels: SLIC's and the watershed's ties, not a
# change).
KOMATSU_P_MEASURED, KOMATSU_R_MEASURED, KOMATSU_MARGIN = 0.9738, 0.8732, 0.003
KOMATSU_P_MIN, KOMATSU_R_MIN = (
    KOMATSU_P_MEASURED - KOMATSU_MARGIN, KOMATSU_R_MEASURED - KOMATSU_MARGIN,)
# Hand-picked pixels (u, v) of the 1600x1600 image.
KOMATSU_FLOOR = [(800, 1100), (600, 1250), (1000, 1250), (760, 960), (1150, 1150), (400, 1150),
                 (1300, 1000)]
KOMATSU_NOT_FLOOR = [(780, 700), (1050, 720), (460, 700), (200, 800), (800, 300), (1420, 700)]


def _komatsu_rig() -> Rig:
    """
    Return the real fisheye's rig, with a virtual depth camera beside it as the seed's source.

    The virtual depth camera is pitched 50 deg down.
    """
    depth = DepthIntrinsics('camera_depth_optical_frame', 640, 480, 570.3, 570.3, 319.5, 239.5,
                            0.001, 0.5, 4.0)
    fisheye = FisheyeIntrinsics('fisheye_optical_frame', 1600, 1600, 185.0, 'ocam',
                                ocam_file=KOMATSU / 'calib_results_0.txt')
    a = math.radians(50.0)
    R = np.array([[1, 0, 0], [0, math.cos(a), math.sin(a)], [0, -math.sin(a), math.cos(a)]])
    return Rig(depth=depth, fisheye=fisheye, R=R, t=np.zeros(3))


@pytest.mark.skipif(not KOMATSU.is_dir(), reason=f'real data folder {KOMATSU} is absent')
def test_real_fisheye_corridor_expands_over_the_floor_and_stops_at_doors(tmp_path):
    rig = _komatsu_rig()
    bgr = cv2.imread(str(KOMATSU / 'img0.jpg'))
    plane_fisheye = FloorPlane(normal=np.array([0.0, -1.0, 0.0]), offset=KOMATSU_HEIGHT_M)
    plane_depth = plane_fisheye.transformed(invert_transform(rig.T_fisheye_depth))
    seed = np.ones((480, 640), bool)   # the virtual depth camera sees only floor, 0.2-1.2 m ahead
    result = FloorExpander(rig).expand(bgr, plane_depth, seed)
    _komatsu_evidence(bgr, result, tmp_path)
    assert not result.reason
    floor_hits = [bool(result.mask[v, u]) for u, v in KOMATSU_FLOOR]
    wrong = [(u, v) for u, v in KOMATSU_NOT_FLOOR if result.mask[v, u]]
    assert sum(floor_hits) >= len(KOMATSU_FLOOR) - 1, floor_hits
    assert not wrong, f'doors or walls taken for floor at {wrong}'
    assert result.area_ratio > 5


@pytest.mark.skipif(not KOMATSU.is_dir(), reason=f'real data folder {KOMATSU} is absent')
def test_real_fisheye_corridor_scores_against_its_hand_made_floor_labels(tmp_path):
    rig = _komatsu_rig()
    bgr = cv2.imread(str(KOMATSU / 'img0.jpg'))
    labels = load_labels(KOMATSU_LABELS)
    truth = label_mask(labels, bgr.shape[:2])
    # the expansion sees the 185 deg circle only
    inside = fisheye_model(rig.fisheye).pixel_rays()[1]
    r_eroded, p_dilated = self_agreement(truth, labels.uncertainty_px, inside)
    # the labels' uncertainty allows this much
    assert r_eroded >= 0.97 and p_dilated >= 0.97
    for height_m in (KOMATSU_HEIGHT_M, 0.77):
        plane_fisheye = FloorPlane(normal=np.array([0.0, -1.0, 0.0]), offset=height_m)
        plane_depth = plane_fisheye.transformed(invert_transform(rig.T_fisheye_depth))
        result = FloorExpander(rig).expand(bgr, plane_depth, np.ones((480, 640), bool))
        precision, recall = score_labels(result.mask, truth, inside)
        assert precision >= KOMATSU_P_MIN and recall >= KOMATSU_R_MIN, (
            height_m, precision, recall,)


def _komatsu_evidence(bgr: np.ndarray, result, folder: Path) -> None:
    """
    Draw the picture to look at.

    The floor in green, the hand-picked floor (green) and not-floor (red) pixels.
    """
    image = bgr.copy()
    image[result.mask] = (0.55 * image[result.mask] + (0, 110, 0)).astype(np.uint8)
    for (u, v), colour in [(p, (0, 255,
                                0)) for p in KOMATSU_FLOOR] + [(p,
                                                                (0, 0,
                                                                 255)) for p in KOMATSU_NOT_FLOOR]:
        cv2.circle(image, (u, v), 12, colour, 4)
    cv2.putText(image,
                f'A1 {result.a1_m2:.1f} m2  A2 {result.a2_m2:.1f} m2  AR {result.area_ratio:.1f}',
                (40, 60), cv2.FONT_HERSHEY_SIMPLEX, 1.6, (0, 0, 255), 3)
    cv2.imwrite(str(folder / 'expansion_komatsu.png'), cv2.resize(image, (800, 800),
                                                                  interpolation=cv2.INTER_AREA))
