# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The rig file: the default rig loads; every bad value is named with its key, value and file."""
from __future__ import annotations

import copy
from pathlib import Path

from guidance_nodes.errors import RigError
from guidance_nodes.paths import default_rig_file
from guidance_nodes.paths import real_data
from guidance_nodes.rig import load_rig
from guidance_nodes.rig import rig_from_dict
from guidance_nodes.rig import rig_to_dict
from guidance_nodes.rig import save_rig
import numpy as np
import pytest
import yaml


@pytest.fixture
def rig_dict() -> dict:
    return yaml.safe_load(default_rig_file().read_text())


def test_default_rig_is_the_contract_rig():
    rig = load_rig(default_rig_file())
    assert (rig.depth.width, rig.depth.height) == (640, 480)
    h_fov = 2 * np.degrees(np.arctan(rig.depth.width / 2 / rig.depth.fx))
    v_fov = 2 * np.degrees(np.arctan(rig.depth.height / 2 / rig.depth.fy))
    assert 56 < h_fov < 60 and 43 < v_fov < 47   # Xtion Pro Live: about 58 x 45 deg
    assert (rig.fisheye.width, rig.fisheye.height, rig.fisheye.fov_deg) == (1280, 960, 182)
    assert rig.depth.frame_id == 'camera_depth_optical_frame'
    assert rig.fisheye.frame_id == 'fisheye_optical_frame'
    np.testing.assert_allclose(rig.T_fisheye_depth[:3, 3], [0.0, -0.06, 0.0])


@pytest.mark.parametrize('section, key, value, message', [
    ('fisheye', 'fx', -3, 'fisheye.fx must be a positive number, got -3'),
    ('depth', 'width', 0, 'depth.width must be a positive integer, got 0'),
    ('depth', 'cy', 'abc', "depth.cy must be a number, got 'abc'"),
    ('fisheye', 'model', 'kb8',
     "fisheye.model must be one of equidistant, ocam, ds, omni, got 'kb8'"),
    ('fisheye', 'k', [0.1, 0.2], 'fisheye.k must be a list of 4 numbers'),
    ('depth', 'max_range', 0.2, 'depth.max_range must be larger than depth.min_range'),
    ('extrinsics', 'R', [[1, 0, 0], [0, 2, 0], [0, 0, 1]], 'extrinsics.R must be a rotation'),
    ('extrinsics', 't', [0, 0], 'extrinsics.t must be finite numbers of shape (3,)'),
])
def test_bad_values_name_key_value_and_file(tmp_path, rig_dict, section, key, value, message):
    bad = copy.deepcopy(rig_dict)
    bad[section][key] = value
    path = tmp_path / 'rig.yaml'
    path.write_text(yaml.safe_dump(bad))
    with pytest.raises(RigError) as err:
        load_rig(path)
    assert message in str(err.value)
    assert str(path) in str(err.value)


def test_missing_section_and_missing_key(rig_dict):
    with pytest.raises(RigError, match='extrinsics must be a mapping'):
        rig_from_dict({k: v for k, v in rig_dict.items() if k != 'extrinsics'}, source='x.yaml')
    del rig_dict['depth']['fx']
    with pytest.raises(RigError, match=r'depth\.fx is missing \(x\.yaml\)'):
        rig_from_dict(rig_dict, source='x.yaml')


def test_unreadable_and_invalid_yaml(tmp_path):
    with pytest.raises(RigError, match='cannot read the rig file'):
        load_rig(tmp_path / 'absent.yaml')
    broken = tmp_path / 'rig.yaml'
    broken.write_text('depth: [unclosed')
    with pytest.raises(RigError, match='not valid YAML'):
        load_rig(broken)


def test_save_and_load_round_trip(tmp_path):
    rig = load_rig(default_rig_file())
    again = load_rig(save_rig(rig, tmp_path / 'rig.yaml'))
    assert rig_to_dict(again) == rig_to_dict(rig)


def test_ocam_rig_resolves_and_copies_its_calibration(tmp_path, rig_dict):
    calib = real_data('ocam_corridor_komatsu') / 'calib_results_0.txt'
    if not calib.is_file():
        pytest.skip(f'real OCamCalib file not present: {calib}')
    rig_dict['fisheye'] = {'frame_id': 'fisheye_optical_frame', 'width': 1600, 'height': 1600,
                           'fov_deg': 185, 'model': 'ocam', 'ocam_file': str(calib)}
    rig = rig_from_dict(rig_dict, source='mem', base_dir=Path('/'))
    saved = save_rig(rig, tmp_path / 'rig.yaml')
    assert (tmp_path / calib.name).read_bytes() == calib.read_bytes()
    assert load_rig(saved).fisheye.ocam_file == (tmp_path / calib.name).resolve()
    rig_dict['fisheye']['ocam_file'] = 'missing.txt'
    with pytest.raises(RigError, match='fisheye.ocam_file must name an existing file'):
        rig_from_dict(rig_dict, source='mem', base_dir=tmp_path)


def test_the_mount_section_is_optional_validated_and_saved(tmp_path, rig_dict):
    rig = load_rig(default_rig_file())
    assert (rig.mount.height_m, rig.mount.pitch_deg, rig.mount.roll_deg) == (1.3, 45.0, 0.0)
    without = copy.deepcopy(rig_dict)
    del without['mount']
    assert rig_from_dict(without).mount is None
    low = copy.deepcopy(rig_dict)
    low['mount'] = {'height_m': 0.7, 'pitch_deg': 30}
    mount = rig_from_dict(low).mount
    assert (mount.height_m, mount.pitch_deg, mount.roll_deg) == (0.7, 30.0, 0.0)
    back = load_rig(save_rig(rig_from_dict(low), tmp_path / 'rig.yaml'))
    assert back.mount == mount
    for bad, message in (({'height_m': 5.0, 'pitch_deg': 45}, 'mount.height_m'),
                         ({'height_m': 1.3, 'pitch_deg': 120}, 'mount.pitch_deg'),
                         ({'pitch_deg': 45}, 'mount.height_m is missing'), ('high', 'mount')):
        broken = copy.deepcopy(rig_dict)
        broken['mount'] = bad
        with pytest.raises(RigError, match=message):
            rig_from_dict(broken)


@pytest.mark.parametrize('extra, message', [
    ({'model': 'ds', 'xi': -0.1, 'alpha': 1.2},
     'fisheye.alpha must be in [0, 1) (double sphere), got 1.2'),
    ({'model': 'ds', 'xi': 1.5, 'alpha': 0.5},
     'fisheye.xi must be between -1 and 1 (double sphere), got 1.5'),
    ({'model': 'ds', 'alpha': 0.5}, 'fisheye.xi is missing'),
    ({'model': 'omni', 'xi': -0.2}, 'fisheye.xi must be 0 or more (unified model), got -0.2'),
    ({'model': 'omni', 'xi': 0.9, 'radtan': [0.1]},
     'fisheye.radtan must be a list of 4 numbers (k1, k2, p1, p2)'),
])
def test_double_sphere_and_omni_values_are_checked(rig_dict, extra, message):
    rig_dict['fisheye'].update(extra)
    with pytest.raises(RigError) as err:
        rig_from_dict(rig_dict, source='x.yaml')
    assert message in str(err.value)


@pytest.mark.parametrize('extra', [{'model': 'ds', 'xi': -0.02, 'alpha': 0.56},
                                   {'model': 'omni', 'xi': 0.8,
                                    'radtan': [-0.3, 0.1, 0.0005, 0.0006]},
                                   {'model': 'omni', 'xi': 1.2}])
def test_double_sphere_and_omni_rigs_save_and_load(tmp_path, rig_dict, extra):
    del rig_dict['fisheye']['k']
    rig_dict['fisheye'].update(extra)
    rig = rig_from_dict(rig_dict, source='x.yaml')
    saved = yaml.safe_load(save_rig(rig, tmp_path / 'rig.yaml').read_text())
    assert 'k' not in saved['fisheye'] and saved['fisheye']['model'] == extra['model']
    again = load_rig(tmp_path / 'rig.yaml')
    assert again.fisheye == rig.fisheye
    assert again.fisheye.radtan == tuple(extra.get('radtan', [0.0] * 4))
