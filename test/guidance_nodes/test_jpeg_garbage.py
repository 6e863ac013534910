# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
jpeg_garbage and its use in image_check.

Good frames pass, JPEGs with flipped bits are refused.
"""
from __future__ import annotations

from pathlib import Path
import sys

import cv2
from guidance_nodes import paths, topics
from guidance_nodes.bag_reading import messages
from guidance_nodes.failure import Reason
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.image_check import ImageCheck, ImageCheckOptions
from guidance_nodes.jpeg_garbage import block_edge_steps, edge_valid
from guidance_nodes.jpeg_garbage import rim_sampler, rim_shift
from guidance_nodes.jpeg_garbage import surround_drift, surround_sampler
from guidance_nodes.rig import load_rig
from msg_adapters import colour_image_to_bgr
import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from hostile_inputs import changed_share, damaged_and_clean  # noqa: E402, I100  (below sys.path)

BAGS = sorted(p for p in paths.bags_dir().iterdir() if (p / 'metadata.yaml').is_file())
MAX_SHARE = ImageCheckOptions().max_block_edge_share
MAX_DRIFT = ImageCheckOptions().max_surround_drift_levels
MAX_RIM_SHIFT = ImageCheckOptions().max_rim_shift_px
QUALITIES = (50, 60, 70, 80, 90, 95)
REDUCED = (cv2.IMREAD_REDUCED_COLOR_2, cv2.IMREAD_REDUCED_COLOR_4)


def _frames(bag: Path) -> tuple[np.ndarray, list[np.ndarray]]:
    circle = fisheye_model(load_rig(bag / 'rig.yaml').fisheye).pixel_rays()[1]
    frames = [np.array(colour_image_to_bgr(m.msg))
              for m in messages(bag, (topics.FISHEYE_COMPRESSED, topics.FISHEYE_IMAGE))]
    return circle, frames


def _recoded(bgr: np.ndarray, quality: int, flag: int = cv2.IMREAD_COLOR) -> np.ndarray:
    data = cv2.imencode('.jpg', bgr, [cv2.IMWRITE_JPEG_QUALITY, quality])[1]
    return cv2.imdecode(data, flag)


def _checking_outside(circle: np.ndarray) -> ImageCheck:
    """Return a check of a rig whose lens keeps the outside of its circle dark from the start."""
    return ImageCheck(circle, ImageCheckOptions(outside_dark_frames=0))


@pytest.mark.parametrize('bag', BAGS, ids=[b.name for b in BAGS])
def test_no_bag_frame_is_garbage_at_any_quality_or_size(bag):
    circle, frames = _frames(bag)
    check, edges = ImageCheck(circle), edge_valid(circle)
    for i, bgr in enumerate(frames):
        variants = [bgr] + [_recoded(bgr, q) for q in (QUALITIES if i % 3 == 0 else (50, 95))]
        for frame in variants:
            assert block_edge_steps(frame, edges).share <= 0.8 * MAX_SHARE, (bag.name, i)
            assert check.check(frame) is None, (bag.name, i, check.figures(frame))
        if i % 3 == 0:   # decoded at 1/2 and 1/4 size, as the doors and the overlay decode
            for flag in REDUCED:
                small = _recoded(bgr, 90, flag)
                assert ImageCheck().check(small) is None, (bag.name, i, flag)


def test_no_real_frame_is_garbage_at_any_quality_or_size():
    suffixes = ('.jpg', '.png', '.ppm')
    pictures = [p for folder in paths.real_data_sets() for p in sorted(folder.iterdir())
                if p.suffix.lower() in suffixes and 'depth' not in p.name.lower()
                and folder.name != 'deplex_tum_fr3']
    assert len(pictures) >= (6 if paths.shared_data_dir().is_dir() else 2), pictures
    for path in pictures:
        bgr = cv2.imread(str(path), cv2.IMREAD_COLOR)
        variants = [bgr] + [_recoded(bgr, q) for q in QUALITIES]
        variants += [_recoded(bgr, 90, flag) for flag in REDUCED]
        for k, frame in enumerate(variants):
            check = ImageCheck()   # their lenses' circles are not known: the whole frame
            assert check.check(frame) is None, (path.name, k, check.figures(frame))


def test_jpegs_with_10_flipped_bits_are_refused():
    """
    Refuse 10-flip JPEGs of every bag (a frame in 3, one seed each): 107 of 108 measured.

    Counted: those whose damage changes more than 1 % of the lens circle (a flip that changes
    less, one block's texture or a small DC offset, leaves a picture). Image_check refused 274 of
    the 326 before the block-row edge steps. Of all 824 (every frame): 823 refused (817 before the
    surround drift and the rim shift); the one left is a colour cast over the whole circle (damage
    in the first block row, outside the circle).
    """
    tried = refused = 0
    for bag in BAGS:
        circle, frames = _frames(bag)
        check = _checking_outside(circle)
        for i, bgr in enumerate(frames[::3]):
            for seed in range(1):   # 3 seeds: 323 of 326 refused (38 s of the suite, not 13)
                rng = np.random.default_rng(1000 * seed + 3 * i)
                damaged, clean = damaged_and_clean(bgr, flips=10, rng=rng)
                if changed_share(damaged, clean, circle) <= 0.01:
                    continue
                failure = check.check(damaged)
                tried += 1
                if failure is not None:
                    assert failure.code is Reason.UNUSABLE_IMAGE
                    assert 'decode garbage' in failure.message or 'noise' in failure.message
                    refused += 1
    assert tried >= 100
    assert refused >= 0.99 * tried, f'{refused} of {tried} refused'


def _dc_shift(bgr: np.ndarray, circle: np.ndarray, row: int, column: int,
              offset: int) -> np.ndarray:
    """
    Offset the circle's pixels from (row, column) on in scan order.

    As a damaged DC difference does (beyond the circle left dark: the outside check stays quiet).
    """
    shift = np.zeros(bgr.shape[:2], np.int16)
    shift[row:row + 16, column:] = offset
    shift[row + 16:] = offset
    shifted = bgr.astype(np.int16) + (shift * circle)[..., None]
    return np.clip(shifted, 0, 255).astype(np.uint8)


def test_a_level_change_on_the_block_grid_is_garbage_off_it_a_picture():
    bag = BAGS[0]
    circle, frames = _frames(bag)
    bgr = _recoded(frames[0], 90)
    check = _checking_outside(circle)
    on_grid = _dc_shift(bgr, circle, 512, 640, 40)
    failure = check.check(on_grid)
    assert failure is not None and 'decode garbage from row 512 down' in failure.message, failure
    # the same change starting 3 rows lower: a picture's edge can fall there, the decoder's cannot
    off_grid = _dc_shift(bgr, circle, 515, 640, 40)
    assert block_edge_steps(off_grid, edge_valid(circle)).share < 0.5 * MAX_SHARE


def test_no_edges_measured_on_a_tiny_or_dark_frame():
    assert block_edge_steps(np.zeros((8, 8, 3), np.uint8)).row == -1
    assert block_edge_steps(np.zeros((64, 64, 3), np.uint8)).share == 0.0


def test_a_drift_of_the_dark_surround_is_garbage_that_the_edges_miss():
    """calibration_room's frame 3, 10 flips (seed 2): a green cast from row 480 on, 7.7 % moved."""
    bag = paths.bags_dir() / 'calibration_room'
    circle, frames = _frames(bag)
    rng = np.random.default_rng(1000 * 2 + 3)
    damaged, clean = damaged_and_clean(frames[3], flips=10, rng=rng)
    assert block_edge_steps(damaged, edge_valid(circle)).share <= MAX_SHARE  # the edges miss it
    sampler = surround_sampler(circle)
    drift = surround_drift(damaged, sampler)
    assert drift.levels > 2 * MAX_DRIFT and 440 <= drift.row <= 520, drift
    failure = ImageCheck(circle).check(damaged)
    assert failure is not None and 'beyond the lens circle steps' in failure.message, failure
    assert surround_drift(clean, sampler).levels <= 0 and ImageCheck(circle).check(clean) is None


def _surround_offset(bgr: np.ndarray, circle: np.ndarray, row: int, offset: int, *,
                     sides: str) -> np.ndarray:
    """Add offset to green beyond the circle from row down, on 'left', 'right' or both sides."""
    out = bgr.astype(np.int16)
    beyond = ~circle
    half = np.arange(bgr.shape[1]) < bgr.shape[1] // 2
    where = beyond & (half if sides == 'left' else ~half if sides == 'right' else True)
    where[:row] = False
    out[..., 1] += offset * where
    return np.clip(out, 0, 255).astype(np.uint8)


def test_the_surround_stepping_on_both_sides_is_garbage_on_one_side_glare():
    circle, frames = _frames(BAGS[0])
    sampler, bgr = surround_sampler(circle), frames[0]
    both = surround_drift(_surround_offset(bgr, circle, 480, 12, sides='both'), sampler)
    assert both.levels > MAX_DRIFT and 460 <= both.row <= 500, both
    assert ImageCheck(circle).check(_surround_offset(bgr, circle, 480, 12, sides='both'))
    for side in ('left', 'right'):   # a lens's glare lights one side
        one = _surround_offset(bgr, circle, 480, 12, sides=side)
        assert surround_drift(one, sampler).levels <= 0, side
        assert ImageCheck(circle).check(one) is None, side


def test_a_text_overlay_and_a_gradient_in_the_surround_are_no_drift():
    circle, frames = _frames(BAGS[0])
    bgr = frames[0].copy()
    bgr[20:36, 10:170] = 255                      # a burnt-in time stamp, top left
    ramp = np.linspace(0, 15, bgr.shape[0]).astype(np.uint8)[:, None, None]
    bgr = np.where(circle[..., None], bgr, cv2.add(bgr, np.broadcast_to(ramp, bgr.shape).copy()))
    assert surround_drift(bgr, surround_sampler(circle)).levels <= MAX_DRIFT / 2


def test_a_picture_moved_sideways_by_blocks_is_garbage_that_the_other_checks_miss():
    """clutter_office's frame 5, 10 flips (seed 0): 16 px to the left from row 80 down."""
    bag = paths.bags_dir() / 'clutter_office_unpaired'
    circle, frames = _frames(bag)
    rng = np.random.default_rng(5)
    damaged, clean = damaged_and_clean(frames[5], flips=10, rng=rng)
    assert block_edge_steps(damaged, edge_valid(circle)).share <= MAX_SHARE
    assert surround_drift(damaged, surround_sampler(circle)).levels <= MAX_DRIFT
    shift = rim_shift(damaged, rim_sampler(circle))
    assert shift.px >= 16 and 60 <= shift.row <= 120, shift
    failure = ImageCheck(circle).check(damaged)
    assert failure is not None and 'sideways against the lens rim' in failure.message, failure
    assert rim_shift(clean, rim_sampler(circle)).px <= 1
    assert ImageCheck(circle).check(clean) is None


def test_only_the_whole_picture_moving_is_a_rim_shift():
    circle, frames = _frames(BAGS[0])
    sampler, bgr = rim_sampler(circle), frames[0]
    moved = bgr.copy()
    moved[600:] = np.roll(bgr[600:], -16, axis=1)       # the rows from 600 down, 2 blocks left
    shift = rim_shift(moved, sampler)
    assert shift.px == 16 and 590 <= shift.row <= 610, shift
    dark_rims = bgr.copy()            # dark things at both rims from row 600 down: no shift
    dark_rims[600:, :int(np.flatnonzero(circle[700])[0]) + 40] = 0
    dark_rims[600:, int(np.flatnonzero(circle[700])[-1]) - 40:] = 0
    assert rim_shift(dark_rims, sampler).px <= MAX_RIM_SHIFT
    assert rim_shift(bgr, sampler).px <= 1
    for px in (8, 12, -10):   # a rig whose circle centre is off: the same offset on every row
        assert rim_shift(np.roll(bgr, px, axis=1), sampler).px <= 1, px
