# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""guidance-sim writes complete, reproducible rosbag2 folders and never overwrites one."""
from __future__ import annotations

import math
import os
from pathlib import Path
import shutil
import subprocess
import sys

from guidance_nodes import topics
from guidance_nodes.bag_reading import messages
from guidance_nodes.paths import bags_dir
from guidance_nodes.paths import default_rig_file
from guidance_nodes.paths import real_data
from guidance_nodes.rig import load_rig
from guidance_nodes.sim import cli
from guidance_nodes.sim.cases import get_case
from guidance_nodes.sim.generate import FisheyeSample
from guidance_nodes.sim.generate import generate
from msg_adapters import colour_image_to_bgr
from msg_adapters import ROSBAGS
import numpy as np
import pytest
import yaml


def _raw_messages(bag: Path, limit_stamp_ns: int
                  | None = None) -> list[tuple[str, int, str, bytes]]:
    return sorted((m.topic, m.log_ns, m.msgtype, m.data) for m in messages(bag, deserialise=False)
                  if limit_stamp_ns is None or m.log_ns <= limit_stamp_ns)


def _assert_same_picture(fresh: object, bundled: object, what: str) -> None:
    """Assert the same rendered JPEG picture, within what JPEG makes of a rare one-level change."""
    a, b = (colour_image_to_bgr(m).astype(np.int16) for m in (fresh, bundled))
    assert a.shape == b.shape, f'{what}: {a.shape} != {b.shape}'
    differ = np.abs(a - b)
    assert differ.max() <= 4 and np.count_nonzero(differ) <= 1e-3 * differ.size, (
        f'{what} differs from the bundled bag: max {differ.max()} levels on'
        f' {np.count_nonzero(differ)} values')


def _assert_same_fields(fresh: object, bundled: object, what: str) -> None:
    """Field by field: numbers equal to float rounding, everything else exactly."""
    if isinstance(fresh, np.ndarray):
        assert fresh.shape == bundled.shape and np.allclose(fresh, bundled, rtol=1e-6,
                                                            atol=1e-9), what
    elif isinstance(fresh, float):
        assert math.isclose(fresh, bundled, rel_tol=1e-6,
                            abs_tol=1e-9), f'{what}: {fresh} != {bundled}'
    elif isinstance(fresh, (list, tuple)):
        assert len(fresh) == len(bundled), what
        for i, (a, b) in enumerate(zip(fresh, bundled)):
            _assert_same_fields(a, b, f'{what}[{i}]')
    elif hasattr(fresh, '__dataclass_fields__'):
        for name in fresh.__dataclass_fields__:
            _assert_same_fields(getattr(fresh, name), getattr(bundled, name), f'{what}.{name}')
    else:
        assert fresh == bundled, f'{what}: {fresh!r} != {bundled!r}'


def _assert_same_message(topic: str, msgtype: str, fresh: bytes, bundled: bytes,
                         what: str) -> None:
    """
    Bytes equal on the machine that made the bags.

    Elsewhere numpy's CPU-specific SIMD maths may change the last bits of a float, or move a rare
    pixel by one level (other JPEG bytes).
    """
    if fresh == bundled:
        return
    a, b = (ROSBAGS.typestore.deserialize_cdr(raw, msgtype) for raw in (fresh, bundled))
    if topic == topics.FISHEYE_COMPRESSED:
        _assert_same_picture(a, b, what)
    else:
        _assert_same_fields(a, b, what)


@pytest.mark.parametrize('case', ['door2_office_natural', 'clutter_office_unpaired'])
def test_regenerating_the_first_frame_gives_the_bundled_messages(tmp_path, case):
    bundled = bags_dir() / case
    if not (bundled / 'metadata.yaml').is_file():
        pytest.skip(f'{bundled} is not generated')
    code = cli.main(['generate', case, '--out', str(tmp_path), '--frames', '1', '--no-preview'])
    assert code == 0
    fresh = _raw_messages(tmp_path / case)
    last = max(t for _topic, t, _type, _raw in fresh)
    old = _raw_messages(bundled, last)
    assert [(a, b) for a, b, _, _ in fresh] == [(a, b) for a, b, _, _ in old]
    for (topic, stamp, msgtype, a), (_t, _s, _m, b) in zip(fresh, old):
        _assert_same_message(topic, msgtype, a, b, f'{topic} at {stamp}')
    assert (tmp_path / case / 'rig.yaml').is_file()
    assert not any(p.name.startswith('.') for p in tmp_path.iterdir())   # no work folder left


def test_an_existing_folder_is_never_overwritten(tmp_path):
    target = tmp_path / 'door2_office_natural'
    target.mkdir()
    (target / 'keep.txt').write_text('recorded by a user')
    env = dict(os.environ)
    result = subprocess.run([sys.executable, '-m', 'guidance_nodes.sim.cli', 'generate',
                             'door2_office_natural', '--out', str(tmp_path), '--frames', '1'],
                            capture_output=True, text=True, env=env, timeout=120)
    assert result.returncode == 1
    assert 'exists already' in result.stderr
    assert (target / 'keep.txt').read_text() == 'recorded by a user'
    assert sorted(p.name for p in target.iterdir()) == ['keep.txt']


def test_list_names_every_case_and_usage_errors_exit_2(capsys, tmp_path):
    assert cli.main(['list']) == 0
    out = capsys.readouterr().out
    for name in cli.CASES:
        assert name in out
    with pytest.raises(SystemExit) as err:
        cli.main(['generate', '--out', str(tmp_path)])
    assert err.value.code == 2
    with pytest.raises(SystemExit) as err:
        cli.main(['generate', 'no_such_case', '--out', str(tmp_path)])
    assert err.value.code == 2


def test_an_ocam_rig_renders_through_its_own_model(tmp_path):
    calib = real_data('ocam_corridor_komatsu') / 'calib_results_0.txt'
    if not calib.is_file():
        pytest.skip(f'no OCamCalib file at {calib} (shared real data absent)')
    shutil.copy(calib, tmp_path / calib.name)
    data = yaml.safe_load(default_rig_file().read_text())
    data['fisheye'] = {'frame_id': 'fisheye_optical_frame', 'width': 1600, 'height': 1600,
                       'fov_deg': 185, 'model': 'ocam', 'ocam_file': calib.name}
    (tmp_path / 'rig.yaml').write_text(yaml.safe_dump(data))
    rig = load_rig(tmp_path / 'rig.yaml')
    fish = [s for s in generate(get_case('door2_office_natural'), rig,
                                frames=1) if isinstance(s, FisheyeSample)][0]
    assert fish.bgr.shape == (1600, 1600, 3) and fish.floor_mask.shape == (1600, 1600)
    assert fish.bgr[0, 0].max() == 0 and fish.bgr[800, 800].mean() > 20
    assert 0.1 < (fish.floor_mask > 0).mean() < 0.6
    assert len(fish.doors) >= 1 and np.all(fish.sectors_m > 0)
