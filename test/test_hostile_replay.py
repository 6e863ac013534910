# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
`guidance-launch replay` of a damaged bag with a rig that does not fit it (issue 16).

Run as a user runs it. The bag is indoor1_natural with its mcap file cut off (a copy cut short:
no summary, no footer) and a rig.yaml whose depth camera is 320x240 while the bag's depth images
are 640x480. The whole processing graph replays it in lockstep: the readable captures are replayed
with a warning, and the summary counts what the nodes rejected, by node, topic and reason, instead
of "10 answered, 0 dropped".
"""
from __future__ import annotations

from pathlib import Path
import shutil
import subprocess
import sys

from guidance_nodes import paths
from guidance_nodes.launcher.bag_source import BagSource

sys.path.insert(0, str(Path(__file__).resolve().parent / 'guidance_nodes' / 'launcher'))
from launcher_fixtures import child_env, launcher_cmd  # noqa: E402
import yaml  # noqa: E402  (sorted after the sibling helper module, below sys.path.insert)

BAG = paths.bags_dir() / 'indoor1_natural'


def _damaged_copy(tmp_path: Path) -> Path:
    bag = tmp_path / 'cut_short'
    shutil.copytree(BAG, bag)
    mcap = next(bag.glob('*.mcap'))
    mcap.write_bytes(mcap.read_bytes()[:mcap.stat().st_size * 7 // 10])
    rig = yaml.safe_load((bag / 'rig.yaml').read_text())
    rig['depth'].update(width=320, height=240, cx=159.5, cy=119.5, fx=285.15, fy=285.15)
    (bag / 'rig.yaml').write_text(yaml.safe_dump(rig))
    return bag


def test_a_damaged_bag_with_a_misfit_rig_replays_what_is_readable_and_says_what_was_rejected(
    tmp_path,
):
    bag = _damaged_copy(tmp_path)
    readable = [c for c in BagSource(bag).captures() if c.has_fisheye]
    assert 3 <= len(readable) < 10
    result = subprocess.run(launcher_cmd('replay', str(bag), '--lockstep', '--param',
                                         'speech.enabled:=false'),
                            capture_output=True, text=True, timeout=600, env=child_env())
    err = result.stderr
    assert result.returncode == 0 and 'Traceback' not in err, err[-3000:]
    assert f'WARNING: {bag} is damaged; replaying what can be read' in err
    assert (
        f'WARNING: {bag}: its /depth/image_raw frames are 640x480, the rig {bag / "rig.yaml"} says'
        ' 320x240' in err)
    assert f'{len(readable)} captures in, {len(readable)} answered, 0 dropped' in err, err[-3000:]
    assert 'DAMAGED BAG:' in err and 'the file ends inside a record' in err
    depth_frames = sum(m.topic == '/depth/image_raw' for c in readable for m in c.messages)
    assert f'floor_plane /depth/image_raw: bad_depth x {depth_frames} ' \
           '(last: depth image is 640x480, the rig says 320x240)' in err, err[-3000:]
    assert 'floor_plane /depth/camera_info: bad_camera_info x' in err
    assert 'camera_info does not fit the rig file: 640x480 px, the rig says 320x240' in err
