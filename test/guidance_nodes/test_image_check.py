# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
image_check.

Frames without a picture are refused with the reason; real and simulated pictures never are.
"""
from __future__ import annotations

from pathlib import Path
import sys

import cv2
from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.bag_reading import messages
from guidance_nodes.failure import Reason
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.image_check import ImageCheck
from guidance_nodes.image_check import ImageCheckOptions
from guidance_nodes.rig import load_rig
from msg_adapters import colour_image_to_bgr
import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from hostile_inputs import (  # noqa: E402, I100  (a sibling helper, after its sys.path line)
    damaged_jpeg,
    decoded,
    unusable_frames,
)

BAGS = sorted(p for p in paths.bags_dir().iterdir() if (p / 'metadata.yaml').is_file())
IMAGE_SUFFIXES = ('.jpg', '.png', '.ppm')


def _bag_frames(bag: Path) -> list[np.ndarray]:
    return [np.array(colour_image_to_bgr(m.msg)) for m in messages(bag,
                                                                   (topics.FISHEYE_COMPRESSED,
                                                                    topics.FISHEYE_IMAGE))]


def _circle(bag: Path) -> np.ndarray:
    return fisheye_model(load_rig(bag / 'rig.yaml').fisheye).pixel_rays()[1]


def _real_pictures() -> list[Path]:
    """Every colour frame of the real sets (depth images and the TUM depth PNG left out)."""
    found = [p for folder in paths.real_data_sets() for p in sorted(folder.iterdir())
             if p.suffix.lower() in IMAGE_SUFFIXES and 'depth' not in p.name.lower()
             and folder.name != 'deplex_tum_fr3']
    return found


def _dimmed(bgr: np.ndarray, gain: float, noise: float, seed: int = 0) -> np.ndarray:
    """Return a frame as a dim room gives it: a fraction of the light and sensor noise on top."""
    rng = np.random.default_rng(seed)
    return np.clip(bgr * gain + rng.normal(0, noise, bgr.shape), 0, 255).astype(np.uint8)


def _warmed(circle: np.ndarray, picture: np.ndarray) -> ImageCheck:
    """Return a check that has seen this rig's pictures (the outside of the lens circle dark)."""
    check = ImageCheck(circle)
    for _ in range(ImageCheckOptions().outside_dark_frames):
        assert check.check(picture) is None
    return check


@pytest.mark.parametrize('bag', BAGS, ids=[b.name for b in BAGS])
def test_every_bundled_frame_is_a_picture_dimmed_too(bag):
    check = ImageCheck(_circle(bag))
    for i, bgr in enumerate(_bag_frames(bag)):
        for frame in (bgr, _dimmed(bgr, 0.25, 3.0, seed=i)):
            assert check.check(frame) is None, (bag.name, i, check.figures(frame))
    assert check.dark_outside_frames >= ImageCheckOptions().outside_dark_frames


def test_every_real_frame_is_a_picture_dimmed_and_recompressed_too():
    pictures = _real_pictures()
    # The repository's own real frames (2) in a clone that stands alone; with the shared sets, all
    # 6+.
    assert len(pictures) >= (6 if paths.shared_data_dir().is_dir() else 2), pictures
    for path in pictures:
        bgr = cv2.imread(str(path), cv2.IMREAD_COLOR)
        check = ImageCheck()   # their lenses' circles are not known: the whole frame
        jpeg50 = decoded(cv2.imencode('.jpg', bgr, [cv2.IMWRITE_JPEG_QUALITY, 50])[1].tobytes())
        for name, frame in (('as is', bgr), ('dim', _dimmed(bgr, 0.12, 2.0)),
                            ('very dim', _dimmed(bgr, 0.06, 3.0)),
                            ('jpeg q50', jpeg50)):
            assert check.check(frame) is None, (path.name, name, check.figures(frame))


@pytest.mark.parametrize('bag', BAGS[::3], ids=[b.name for b in BAGS[::3]])
def test_each_kind_of_frame_without_a_picture_is_refused_with_why(bag):
    circle, frames = _circle(bag), _bag_frames(bag)
    check = _warmed(circle, frames[0])
    rng = np.random.default_rng(16)
    for frame_index, bgr in enumerate(frames[::3]):
        for kind, frame in unusable_frames(bgr, rng):
            failure = check.check(frame)
            assert failure is not None and failure.code is Reason.UNUSABLE_IMAGE, (
                bag.name, frame_index, kind, check.figures(frame),)
            assert failure.message.startswith('fisheye image carries no picture: ')
    assert check.check(frames[-1]) is None   # refusals change nothing: the next picture is taken


def test_the_reasons_name_what_is_wrong():
    bag = BAGS[0]
    bgr = _bag_frames(bag)[0]
    check = _warmed(_circle(bag), bgr)
    rng = np.random.default_rng(3)
    assert 'flat' in check.check(np.full_like(bgr, 128)).message
    assert 'noise' in check.check(rng.integers(0, 256, bgr.shape, dtype=np.uint8)).message
    assert 'decode garbage' in check.check(decoded(damaged_jpeg(bgr, flips=1000, rng=rng))).message
    half = np.zeros_like(bgr)
    half[: bgr.shape[0] // 2] = 255          # black and saturated, nothing else
    assert 'black or saturated' in check.check(half).message


def test_a_lens_that_lights_the_whole_sensor_is_no_garbage():
    """
    Outside the rig's circle is checked only after frames showed it dark.

    A lens seeing further lights the whole sensor.
    """
    bag = BAGS[0]
    circle, bgr = _circle(bag), _bag_frames(bag)[0]
    lit = bgr.copy()
    lit[~circle] = (90, 110, 120)             # as if the lens reached beyond fov_deg
    check = ImageCheck(circle)
    for _ in range(5):
        assert check.check(lit) is None
    assert check.dark_outside_frames == 0
    warmed = _warmed(circle, bgr)
    assert 'outside the lens circle' in warmed.check(lit).message
    assert ImageCheck(circle, ImageCheckOptions(enabled=False)).check(np.zeros_like(bgr)) is None
