# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The node graph for `ros2 launch guidance_nodes guidance.launch.py`.

It comes from the launcher's own table. launch/guidance.launch.py turns each LaunchNode into a
launch_ros Node; guidance-launch starts the same NodeSpecs (graph.py) with node_command(). Both
read the same table, config files, rig file and overrides, so the two ways to start the graph
cannot drift (test_launch_graph checks it).
"""
from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field
from pathlib import Path
from typing import Any

from guidance_nodes import paths
from guidance_nodes.launcher.graph import ALL_NODES
from guidance_nodes.launcher.graph import NodeSpec
from guidance_nodes.launcher.graph import OverrideError
from guidance_nodes.launcher.graph import parse_overrides
from guidance_nodes.launcher.graph import PROCESSING_NODES
from guidance_nodes.launcher.graph import select_nodes
import yaml

# live: drivers + processing (guidance-launch live); replay: processing only, fed by `ros2 bag
# play`.
MODES = {'live': ALL_NODES, 'replay': PROCESSING_NODES}


@dataclass(frozen=True)
class LaunchNode:
    """One launch_ros Node: its executable in lib/guidance_nodes, ROS name, parameters, prefix."""

    executable: str
    name: str
    parameter_files: tuple[str, ...]
    parameters: dict[str, Any] = field(default_factory=dict)
    prefix: str | None = None       # 'nice -n N' where the launcher lowers the node's priority


def parameter_value(text: str) -> Any:
    """Read a `-p name:=value` value as rcl does (YAML: 3 -> int, 2.5 -> float, true -> bool)."""
    return yaml.safe_load(text) if text.strip() else text


def launch_nodes(mode: str, *, rig_file: Path | str | None = None, use_sim_time: bool
                 | None = None,
                 overrides: list[str] | tuple[str, ...] = (), skip: list[str]
                 | tuple[str, ...] = (),
                 config_dir: Path | None = None) -> list[LaunchNode]:
    """
    Return the graph of `mode` as LaunchNodes.

    use_sim_time defaults to true in replay (a bag's /clock).
    """
    if mode not in MODES:
        raise OverrideError(f'mode:={mode}: expected one of {", ".join(MODES)}')
    nodes = select_nodes(MODES[mode], skip)
    by_node = parse_overrides(overrides, nodes=nodes)
    rig = str(rig_file or paths.default_rig_file())
    sim_time = (mode == 'replay') if use_sim_time is None else use_sim_time
    return [_launch_node(spec, rig, sim_time, by_node.get(spec.name, ()), config_dir
                         or paths.config_dir())
            for spec in nodes]


def _launch_node(spec: NodeSpec, rig_file: str, use_sim_time: bool, assignments,
                 config_dir: Path) -> LaunchNode:
    config = config_dir / spec.config_name
    parameters: dict[str, Any] = {'rig_file': rig_file}
    if use_sim_time:
        parameters['use_sim_time'] = True
    for assignment in assignments:   # last: a user's value wins over the config file
        name, _sep, value = assignment.partition(':=')
        parameters[name] = parameter_value(value)
    return LaunchNode(executable=spec.name, name=spec.name,
                      parameter_files=(str(config),) if config.is_file() else (),
                      parameters=parameters,
                      prefix=f'nice -n {spec.niceness}' if spec.niceness else None)


__all__ = ['MODES', 'LaunchNode', 'launch_nodes', 'parameter_value']
