# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
`ros2 launch guidance_nodes guidance.launch.py` starts what guidance-launch starts.

launch_ros is not on PyPI, so the launch file runs here against a stub of the launch API that
records what it builds; the nodes, executables, parameters and priorities are compared with the
argv guidance-launch gives each node (graph.node_command), node for node.
"""
from __future__ import annotations

import importlib.metadata
import importlib.util
from pathlib import Path
from types import SimpleNamespace

from guidance_nodes import paths
from guidance_nodes.launcher.graph import ALL_NODES
from guidance_nodes.launcher.graph import graph_commands
from guidance_nodes.launcher.graph import OverrideError
from guidance_nodes.launcher.graph import PROCESSING_NODES
from guidance_nodes.launcher.launch_graph import launch_nodes
from guidance_nodes.launcher.launch_graph import parameter_value
import pytest

LAUNCH_FILE = Path(__file__).resolve().parents[3] / 'launch' / 'guidance.launch.py'
OVERRIDES = ('guidance.repeat_s:=3', 'speech.enabled:=false', 'floor_plane.ransac.hypotheses:=250',
             'overlay.output_scale:=0.5')


def _from_argv(argv: list[str]) -> dict:
    """Read a guidance-launch node command: module, name, params files, -p values, niceness."""
    args = argv[argv.index('--ros-args') + 1:]
    out = {'module': argv[argv.index('--ros-args') - 1], 'files': [], 'parameters': {},
           'nice': int(argv[argv.index('--nice') + 1]) if '--nice' in argv else 0}
    for flag, value in zip(args[::2], args[1::2]):
        if flag == '-r':
            out['name'] = value.removeprefix('__node:=')
        elif flag == '--params-file':
            out['files'].append(value)
        elif flag == '-p':
            name, _sep, text = value.partition(':=')
            out['parameters'][name] = parameter_value(text)
    return out


def _console_scripts() -> dict[str, str]:
    eps = importlib.metadata.distribution('guidance_nodes').entry_points
    return {ep.name: ep.value for ep in eps if ep.group == 'console_scripts'}


@pytest.mark.parametrize('mode, nodes, sim_time', [('live', ALL_NODES, False),
                                                   ('replay', PROCESSING_NODES, True)])
def test_launch_nodes_equal_the_launchers_commands(mode, nodes, sim_time):
    rig = paths.default_rig_file()
    commands = graph_commands(nodes, rig_file=rig, use_sim_time=sim_time, overrides=OVERRIDES)
    entries = launch_nodes(mode, rig_file=rig, overrides=OVERRIDES)
    scripts = _console_scripts()
    assert [e.name for e in entries] == list(commands) == [s.name for s in nodes]
    for entry, spec in zip(entries, nodes):
        want = _from_argv(commands[spec.name])
        assert entry.name == want['name']
        # the installed executable runs that module
        assert scripts[entry.executable] == f"{want['module']}:main"
        assert list(entry.parameter_files) == want['files']
        assert entry.parameters == want['parameters']
        assert entry.prefix == (f"nice -n {want['nice']}" if want['nice'] else None)
    assert entries[[e.name for e in entries].index('guidance')].parameters['repeat_s'] == 3


def test_bad_mode_skip_or_override_is_refused():
    with pytest.raises(OverrideError, match='mode:=record'):
        launch_nodes('record')
    with pytest.raises(OverrideError, match='--skip radar'):
        launch_nodes('live', skip=['radar'])
    with pytest.raises(OverrideError, match='no node'):
        launch_nodes('replay', overrides=['depth_bridge.device:=x'])   # a driver is not in replay


class _StubApi:
    """The launch API as the launch file uses it, recording instead of launching."""

    def __init__(self, values: dict[str, str]):
        self.values = values
        self.LaunchDescription = lambda entities: SimpleNamespace(entities=list(entities))
        self.DeclareLaunchArgument = lambda name, **kw: SimpleNamespace(
            kind='argument', name=name, **kw
        )
        self.OpaqueFunction = lambda function: SimpleNamespace(kind='opaque', function=function)
        self.LaunchConfiguration = lambda name: SimpleNamespace(
            perform=lambda _context: self.values[name]
        )
        self.Node = lambda **kw: SimpleNamespace(kind='node', **kw)


def _launch_file():
    spec = importlib.util.spec_from_file_location('guidance_launch_file', LAUNCH_FILE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize('mode', ['live', 'replay'])
def test_the_launch_file_builds_those_nodes(mode):
    module = _launch_file()
    defaults = {name: default for name, default, _text in module.ARGUMENTS}
    api = _StubApi({**defaults, 'mode': mode, 'params': ' '.join(OVERRIDES),
                    'skip': 'door_detection'})
    description = module.generate_launch_description(api)
    declared = [e.name for e in description.entities if e.kind == 'argument']
    assert declared == ['mode', 'rig_file', 'use_sim_time', 'skip', 'params']
    opaque = [e for e in description.entities if e.kind == 'opaque']
    built = opaque[0].function(context=None)
    want = launch_nodes(mode, overrides=OVERRIDES, skip=['door_detection'])
    assert [n.name for n in built] == [e.name for e in want] and 'door_detection' not in [
        n.name for n in built
    ]
    for node, entry in zip(built, want):
        assert (node.package, node.executable, node.prefix) == ('guidance_nodes', entry.executable,
                                                                entry.prefix)
        assert node.parameters == [*entry.parameter_files, entry.parameters]
        assert node.parameters[-1]['rig_file'] == str(paths.default_rig_file())
        assert node.parameters[-1].get('use_sim_time', False) == (mode == 'replay')
