# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The simulated calibration case: rendered with one rig, its rig.yaml off it by 5 deg and 5 cm."""
from __future__ import annotations

import math

from guidance_nodes.paths import bags_dir
from guidance_nodes.paths import default_rig_file
from guidance_nodes.rig import load_rig
from guidance_nodes.sim import cli
from guidance_nodes.sim.bag_writer import rendered_extrinsics
from guidance_nodes.sim.cases import CASES
from guidance_nodes.sim.cases import ExtrinsicsOffset
import numpy as np
import pytest

CALIBRATION = [c for c in CASES.values() if c.extrinsics_offset is not None]


def test_there_is_a_calibration_case_5_deg_and_5_cm_off():
    assert [c.name for c in CALIBRATION if 'calibration' in c.name]
    offset = CALIBRATION[0].extrinsics_offset
    assert np.linalg.norm(offset.rotation_deg) == pytest.approx(5.0)
    assert np.linalg.norm(offset.translation_m) == pytest.approx(0.05)


def test_an_offset_turns_and_shifts_the_extrinsics():
    offset = ExtrinsicsOffset(rotation_deg=(0.0, 0.0, 90.0), translation_m=(0.0, 0.0, 0.1))
    R, t = offset.apply(np.eye(3), np.array([0.0, -0.06, 0.0]))
    np.testing.assert_allclose(R, [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-12)
    np.testing.assert_allclose(t, [0.0, -0.06, 0.1])
    assert math.isclose(np.linalg.det(R), 1.0)


@pytest.mark.parametrize('case', CALIBRATION, ids=lambda c: c.name)
def test_regenerating_gives_the_bundled_rig_file_and_the_rendered_extrinsics(tmp_path, case):
    assert cli.main(['generate', case.name, '--out', str(tmp_path), '--frames', '1',
                     '--no-preview']) == 0
    fresh = tmp_path / case.name
    default = load_rig(default_rig_file())
    R, t = rendered_extrinsics(fresh)
    np.testing.assert_allclose(R, default.R)
    np.testing.assert_allclose(t, default.t)
    written = load_rig(fresh / 'rig.yaml')
    R_file, t_file = case.extrinsics_offset.apply(R, t)
    np.testing.assert_allclose(written.R, R_file, atol=1e-12)
    np.testing.assert_allclose(written.t, t_file, atol=1e-12)
    bundled = bags_dir() / case.name / 'rig.yaml'
    if bundled.is_file():
        assert (fresh / 'rig.yaml').read_text() == bundled.read_text()
