# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""guidance-calibrate end to end on the bundled calibration bag, and the never-overwrite rule."""
from __future__ import annotations

import os
from pathlib import Path
import subprocess
import sys

from guidance_nodes import paths
from guidance_nodes.calibration import cli
from guidance_nodes.calibration.rotations import rotation_angle_deg
from guidance_nodes.errors import RigError
from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from guidance_nodes.rig import load_rig
from guidance_nodes.rig import save_rig
from guidance_nodes.sim.bag_writer import rendered_extrinsics
import numpy as np
import pytest
import yaml

BAGS = sorted(p for p in paths.bags_dir().glob('*calibration*') if (p / 'metadata.yaml').is_file())
needs_bag = pytest.mark.skipif(not BAGS, reason='no calibration bag in bags/')
REPO = Path(__file__).resolve().parents[3]


def _files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()}


@needs_bag
def test_the_command_recovers_the_rendered_extrinsics_and_measures_the_mount(tmp_path):
    bag = BAGS[0]
    before = _files(bag)
    out = tmp_path / 'rig.yaml'
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(REPO),
                                                       os.environ.get('PYTHONPATH', '')]))
    run = subprocess.run([sys.executable, '-m', 'guidance_nodes.calibration.cli', str(bag),
                          '--out', str(out)],
                         capture_output=True, text=True, timeout=180, env=env)
    assert run.returncode == 0, run.stderr
    assert '10/10 captures' in run.stderr                        # the progress bar
    for words in ('residuals', 'uncertainty', 'change against the start: rotation 5.0',
                  'mount: height'):
        assert words in run.stdout, run.stdout
    new, start = load_rig(out), load_rig(bag / 'rig.yaml')
    R_true, t_true = rendered_extrinsics(bag)
    # the bag's rig is 5 deg,
    assert rotation_angle_deg(start.R, R_true) == pytest.approx(5.0, abs=0.01)
    assert np.linalg.norm(start.t - t_true) == pytest.approx(0.05, abs=1e-4)        # 5 cm off
    assert rotation_angle_deg(new.R, R_true) < 0.5 and np.linalg.norm(new.t - t_true) < 0.01
    assert new.mount is not None
    assert new.mount.height_m == pytest.approx(
        1.3, abs=0.03
    ) and new.mount.pitch_deg == pytest.approx(45, abs=3)
    assert new.depth == start.depth and new.fisheye == start.fisheye
    assert _files(bag) == before                                  # the input is untouched


@needs_bag
def test_an_existing_file_or_an_input_is_never_written_over(tmp_path, capsys):
    bag = BAGS[0]
    existing = tmp_path / 'mine.yaml'
    existing.write_text('precious: true\n')
    assert cli.main([str(bag), '--out', str(existing)]) == 1
    assert existing.read_text() == 'precious: true\n'
    assert 'exists already' in capsys.readouterr().err
    rig_file = bag / 'rig.yaml'
    kept = rig_file.read_bytes()
    assert cli.main([str(bag), '--out', str(rig_file)]) == 1              # the bag's own rig
    assert cli.main([str(bag), '--from', str(existing), '--out', str(existing)]) == 1
    assert 'an input of this calibration' in capsys.readouterr().err
    assert rig_file.read_bytes() == kept
    assert cli.main([str(bag), '--out', str(tmp_path / 'no' / 'such' / 'rig.yaml')]) == 1
    assert 'does not exist' in capsys.readouterr().err


@needs_bag
def test_a_refused_calibration_writes_nothing(tmp_path, monkeypatch, capsys):
    def refuse(*_args, **_kwargs):
        return Failure(Reason.DEGENERATE_LINES, 'all 7 lines are parallel')
    monkeypatch.setattr(cli, 'calibrate_extrinsics', refuse)
    out = tmp_path / 'rig.yaml'
    assert cli.main([str(BAGS[0]), '--out', str(out), '--max-captures', '1']) == 1
    assert not out.exists()
    assert 'all 7 lines are parallel; nothing written' in capsys.readouterr().err


def test_a_missing_bag_is_a_clear_error(tmp_path, capsys):
    assert cli.main([str(tmp_path / 'nothing'), '--out', str(tmp_path / 'rig.yaml')]) == 1
    assert 'no such bag' in capsys.readouterr().err


def test_saving_exclusively_refuses_another_ocam_file_of_the_same_name(tmp_path):
    calib = paths.shared_data_dir() / 'ocam_corridor_komatsu' / 'calib_results_0.txt'
    if not calib.is_file():
        pytest.skip(f'no {calib}')
    source = tmp_path / 'src'
    source.mkdir()
    (source / 'calib_results_0.txt').write_bytes(calib.read_bytes())
    data = yaml.safe_load(paths.default_rig_file().read_text())
    data['fisheye'] = {'width': 1600, 'height': 1600, 'fov_deg': 185, 'model': 'ocam',
                       'ocam_file': 'calib_results_0.txt'}
    (source / 'rig.yaml').write_text(yaml.safe_dump(data))
    rig = load_rig(source / 'rig.yaml')
    target = tmp_path / 'dst'
    target.mkdir()
    (target / 'calib_results_0.txt').write_text('another camera\n')
    with pytest.raises(RigError, match='another calibration'):
        save_rig(rig, target / 'rig.yaml', exclusive=True)
    assert not (target / 'rig.yaml').exists()
    assert (target / 'calib_results_0.txt').read_text() == 'another camera\n'
    # the same file: used as it is
    (target / 'calib_results_0.txt').write_bytes(calib.read_bytes())
    save_rig(rig, target / 'rig.yaml', exclusive=True)
    assert load_rig(target / 'rig.yaml').fisheye.model == 'ocam'
    with pytest.raises(RigError, match='exists already'):
        save_rig(rig, target / 'rig.yaml', exclusive=True)
