# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The demo's pieces.

A fresh output folder, pictures a person can read, the report; and a whole run.
"""
from __future__ import annotations

from guidance_nodes.launcher.demo import new_output_folder
from guidance_nodes.launcher.demo import run_demo
from guidance_nodes.launcher.graph import NodeSpec
from guidance_nodes.launcher.pictures import contact_sheet
from guidance_nodes.launcher.pictures import FREE_BGR
from guidance_nodes.launcher.pictures import grid_picture
from guidance_nodes.launcher.pictures import OCCUPIED_BGR
from guidance_nodes.launcher.pictures import UNKNOWN_BGR
from launcher_fixtures import child_env
from launcher_fixtures import write_tiny_bag
import numpy as np


def test_output_folders_are_always_new(tmp_path):
    first, second = new_output_folder(tmp_path), new_output_folder(tmp_path)
    assert first != second and first.is_dir() and second.is_dir() and first.parent == tmp_path


def test_the_grid_picture_has_forward_up_and_the_left_on_the_left():
    resolution, origin = 0.05, (0.0, -10.0)              # 20 m ahead, 10 m to each side
    cells = np.full((400, 400), -1, np.int8)             # rows along +y, columns along +x
    # free: 0..3 m ahead, 0..3 m to the LEFT (+y)
    cells[200:260, 0:60] = 0
    cells[190:210, 100:120] = 100                        # occupied: 5..6 m ahead, straight on
    picture = grid_picture(cells, resolution, origin, pixels_per_m=20, ahead_m=16, side_m=10)

    def px(x, y):   # footprint (x, y) -> pixel
        return picture[int((16 - x) * 20), int((10 - y) * 20)]

    assert tuple(px(1.5, 1.5)) == FREE_BGR               # ahead-left: left half, near the bottom
    assert tuple(px(1.5, -1.5)) == UNKNOWN_BGR           # ahead-right is not free
    assert tuple(px(5.5, 0.2)) == OCCUPIED_BGR           # the obstacle is up the middle
    assert picture.shape == (17 * 20, 20 * 20, 3)


def test_a_contact_sheet_has_one_row_per_case():
    frame = np.zeros((960, 1280, 3), np.uint8)
    sheet = contact_sheet([('case a', [frame] * 4), ('case b', [frame] * 2)], thumb_width=160)
    assert sheet.shape[0] == 2 * (120 + 6) and sheet.shape[1] == 260 + 4 * 160


def test_a_demo_run_writes_a_new_folder_with_the_report(tmp_path):
    bags = tmp_path / 'bags'
    write_tiny_bag(bags / 'case_one', frames=3)
    write_tiny_bag(bags / 'case_two', frames=2)
    fake = (NodeSpec('fake_graph', 'fake_graph_node'),)
    out = run_demo(out_parent=tmp_path / 'out', bags=bags, nodes=fake, env=child_env(),
                   say=lambda _t: None)
    assert out.parent == tmp_path / 'out'
    report = (out / 'report.md').read_text()
    assert '| case_one | 3 | 3 | 0 |' in report and '| case_two | 2 | 2 | 0 |' in report
    assert 'n/a' in report                                # no ground truth in these bags
    assert (out / 'contact_sheet.png').is_file() and (
        out / 'recordings' / 'case_one' / 'metadata.yaml'
    ).is_file()
    assert (out / 'commands.txt').read_text().count('Front 15') == 5
