# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The graph's command lines: node name, config file, rig, sim time, the user's overrides."""
from __future__ import annotations

import os
from pathlib import Path
import subprocess
import sys

from guidance_nodes import paths
from guidance_nodes.launcher.graph import ALL_NODES
from guidance_nodes.launcher.graph import graph_commands
from guidance_nodes.launcher.graph import node_command
from guidance_nodes.launcher.graph import NODE_MAIN
from guidance_nodes.launcher.graph import NodeSpec
from guidance_nodes.launcher.graph import OverrideError
from guidance_nodes.launcher.graph import parse_overrides
from guidance_nodes.launcher.graph import PROCESSING_NODES
from guidance_nodes.launcher.graph import select_nodes
from launcher_fixtures import child_env
import pytest


def test_a_node_command_names_the_node_its_config_the_rig_and_overrides_last(tmp_path):
    (tmp_path / 'guidance.yaml').write_text('guidance:\n  ros__parameters: {repeat_s: 4.0}\n')
    spec = NodeSpec('guidance', 'guidance_nodes.nodes.guidance_node')
    argv = node_command(spec, rig_file=Path('/r/rig.yaml'), use_sim_time=True,
                        overrides=['repeat_s:=2.0'],
                        config_dir=tmp_path)
    assert argv[:4] == [sys.executable, '-m', NODE_MAIN, 'guidance_nodes.nodes.guidance_node']
    assert argv[4:] == ['--ros-args', '-r', '__node:=guidance', '--params-file',
                        str(tmp_path / 'guidance.yaml'),
                        '-p', 'rig_file:=/r/rig.yaml', '-p', 'use_sim_time:=true', '-p',
                        'repeat_s:=2.0']
    bare = node_command(NodeSpec('overlay', 'm'), rig_file=Path('/r.yaml'), config_dir=tmp_path)
    assert '--params-file' not in bare and 'use_sim_time:=true' not in ' '.join(bare)


def test_the_graph_uses_the_repository_config_files_and_routes_overrides_to_their_node():
    commands = graph_commands(PROCESSING_NODES, rig_file=Path('/rig.yaml'),
                              overrides=['guidance.repeat_s:=3',
                                         'floor_plane.ransac.iterations:=50'])
    assert list(commands) == [spec.name for spec in PROCESSING_NODES]
    for name, argv in commands.items():
        config = paths.config_dir() / f'{name}.yaml'
        assert ('--params-file' in argv) == config.is_file()
    assert commands['guidance'][-2:] == ['-p', 'repeat_s:=3']
    # dotted parameter names survive
    assert commands['floor_plane'][-2:] == ['-p', 'ransac.iterations:=50']
    assert 'repeat_s:=3' not in commands['overlay']


@pytest.mark.parametrize('text, message', [('guidance.repeat_s=3', 'NODE.NAME:=VALUE'),
                                           ('repeat_s:=3', 'NODE.NAME:=VALUE'),
                                           ('nobody.x:=1', "no node 'nobody'"),
                                           ('depth_bridge.x:=1', "no node 'depth_bridge'")])
def test_malformed_overrides_are_refused(text, message):
    with pytest.raises(OverrideError, match=message):
        parse_overrides([text], nodes=PROCESSING_NODES)


def test_live_has_the_drivers_and_skip_removes_a_node():
    assert {'depth_bridge', 'fisheye_driver'} <= {spec.name for spec in ALL_NODES}
    assert [s.name for s in select_nodes(PROCESSING_NODES,
                                         ['speech'])] == [s.name for s in PROCESSING_NODES[:-1]]
    with pytest.raises(OverrideError, match='no such node'):
        select_nodes(PROCESSING_NODES, ['nobody'])


def test_node_main_runs_main_and_explains_a_module_without_one():
    env = child_env()
    ok = subprocess.run([sys.executable, '-m', NODE_MAIN, 'launcher_fixtures'], env=env,
                        capture_output=True, text=True)
    assert ok.returncode == 1 and 'has no main()' in ok.stderr
    gone = subprocess.run([sys.executable, '-m', NODE_MAIN, 'no_such_module_here'], env=env,
                          capture_output=True,
                          text=True)
    assert gone.returncode == 1 and 'cannot import node module no_such_module_here' in gone.stderr


def test_node_main_lowers_the_priority_of_the_node_and_its_threads():
    env = child_env()
    base = os.nice(0)
    run = subprocess.run([sys.executable, '-m', NODE_MAIN, '--nice', '4', 'niceness_probe'],
                         env=env,
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert run.stdout.split() == ['main', str(base + 4), 'thread', str(base + 4)]
    bad = subprocess.run([sys.executable, '-m', NODE_MAIN, '--nice', 'lots', 'niceness_probe'],
                         env=env,
                         capture_output=True, text=True)
    assert bad.returncode == 2 and 'usage' in bad.stderr


def test_node_main_gives_each_node_one_opencv_and_one_blas_thread():
    env = {k: v for k, v in child_env().items() if k not in ('OPENCV_FOR_THREADS_NUM',
                                                             'OPENBLAS_NUM_THREADS')}
    run = subprocess.run([sys.executable, '-m', NODE_MAIN, 'threads_probe'], env=env,
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert run.stdout.split() == ['opencv', '1', 'openblas', '1']


def test_side_branches_yield_the_cores_to_the_path_to_the_command():
    by_name = {spec.name: spec for spec in PROCESSING_NODES}
    for name in ('floor_plane', 'floor_expansion', 'free_space', 'guidance'):
        assert by_name[name].niceness == 0
        assert '--nice' not in node_command(by_name[name], rig_file=Path('rig.yaml'))
    overlay = node_command(by_name['overlay'], rig_file=Path('rig.yaml'))
    assert overlay[3:5] == ['--nice',
                            str(by_name['overlay'].niceness)] and by_name['overlay'].niceness > 0
