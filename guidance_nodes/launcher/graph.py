# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The node graph the launcher starts, and the command line of each node's process.

Each node runs as `sys.executable -m guidance_nodes.launcher.node_main [--nice N]
guidance_nodes.nodes.<module>` (which calls the module's main(); works from the venv and from a
colcon install alike) with `--ros-args -r __node:=<name> --params-file config/<name>.yaml -p
rig_file:=<rig> [-p use_sim_time:=true]` and the user's overrides (`--param node.name:=value`).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
import sys

from guidance_nodes import paths
from guidance_nodes.errors import GuidanceError


@dataclass(frozen=True)
class NodeSpec:
    """One node of the graph: its ROS name, its Python module and the config file it reads."""

    name: str
    module: str          # a module with main(): guidance_nodes.nodes.<name>[_node]
    niceness: int = 0    # scheduling priority: higher yields the cores to the others
    # critical: on the path to the spoken command; False: a side branch that cannot start is
    # left out (said), never stopping the graph
    critical: bool = True

    @property
    def config_name(self) -> str:
        return f'{self.name}.yaml'


NODE_MAIN = 'guidance_nodes.launcher.node_main'
_NODES = 'guidance_nodes.nodes.'
# The path from a capture to the spoken command (floor_plane -> floor_expansion -> free_space ->
# guidance) runs first when the cores are busy; doors come a little later, the overlay (a
# picture for a sighted helper) last.
PROCESSING_NODES = (
    NodeSpec('floor_plane', _NODES + 'floor_plane_node'),
    NodeSpec('floor_expansion', _NODES + 'floor_expansion_node'),
    NodeSpec('door_detection', _NODES + 'door_detection_node', niceness=3, critical=False),
    NodeSpec('free_space', _NODES + 'free_space_node'),
    NodeSpec('guidance', _NODES + 'guidance_node'),
    NodeSpec('overlay', _NODES + 'overlay_node', niceness=8, critical=False),
    NodeSpec('speech', _NODES + 'speech_node', critical=False),)
DRIVER_NODES = (
    NodeSpec('depth_bridge', _NODES + 'depth_bridge'),
    NodeSpec('fisheye_driver', _NODES + 'fisheye_driver'),)
ALL_NODES = DRIVER_NODES + PROCESSING_NODES


class OverrideError(GuidanceError):
    """A `--param node.name:=value` override is malformed or names no node of the graph."""


def parse_overrides(overrides: list[str] | tuple[str, ...], *,
                    nodes: tuple[NodeSpec, ...] = ALL_NODES) -> dict[str, list[str]]:
    """
    Parse the overrides by node, checked against the graph.

    `['guidance.repeat_s:=3', ...]` -> {'guidance': ['repeat_s:=3'], ...}.
    """
    known = {spec.name for spec in nodes}
    by_node: dict[str, list[str]] = {}
    for text in overrides:
        target, sep, assignment = text.partition('.')
        name, assign, _value = assignment.partition(':=')
        if not sep or not assign or not name:
            raise OverrideError(
                f'--param {text!r}: expected NODE.NAME:=VALUE, e.g. guidance.repeat_s:=3'
            )
        if target not in known:
            raise OverrideError(
                f'--param {text!r}: no node {target!r} in the graph (nodes:'
                f' {", ".join(sorted(known))})')
        by_node.setdefault(target, []).append(assignment)
    return by_node


def select_nodes(nodes: tuple[NodeSpec, ...], skip: list[str]
                 | tuple[str, ...]) -> tuple[NodeSpec, ...]:
    """Return the graph without the skipped nodes; OverrideError for a name that is not in it."""
    names = {spec.name for spec in nodes}
    unknown = sorted(set(skip) - names)
    if unknown:
        raise OverrideError(
            f'--skip {", ".join(unknown)}: no such node (nodes: {", ".join(sorted(names))})'
        )
    return tuple(spec for spec in nodes if spec.name not in skip)


def node_command(spec: NodeSpec, *, rig_file: Path, use_sim_time: bool = False,
                 overrides: list[str] | tuple[str, ...] = (), config_dir: Path | None = None,
                 python: str = sys.executable) -> list[str]:
    """Build the argv starting one node with its config file, the rig and the user's overrides."""
    config = (config_dir or paths.config_dir()) / spec.config_name
    argv = [python, '-m', NODE_MAIN] + (['--nice', str(spec.niceness)] if spec.niceness else [])
    argv += [spec.module, '--ros-args', '-r', f'__node:={spec.name}']
    if config.is_file():
        argv += ['--params-file', str(config)]
    argv += ['-p', f'rig_file:={rig_file}']
    if use_sim_time:
        argv += ['-p', 'use_sim_time:=true']
    for assignment in overrides:   # last: a user's value wins over the config file
        argv += ['-p', assignment]
    return argv


def child_specs(nodes: tuple[NodeSpec, ...], commands: dict[str, list[str]]) -> list:
    """Supervisor ChildSpecs of graph_commands' argv, each critical as its NodeSpec says."""
    from guidance_nodes.launcher.supervisor import ChildSpec
    critical = {spec.name: spec.critical for spec in nodes}
    return [ChildSpec(name, argv, critical=critical.get(name, True)) for name,
            argv in commands.items()]


def graph_commands(nodes: tuple[NodeSpec, ...], *, rig_file: Path, use_sim_time: bool = False,
                   overrides: list[str] | tuple[str, ...] = (),
                   config_dir: Path | None = None) -> dict[str, list[str]]:
    """{node name: argv} for every node of `nodes`; overrides as given to parse_overrides."""
    by_node = parse_overrides(overrides, nodes=nodes)
    return {spec.name: node_command(spec, rig_file=rig_file, use_sim_time=use_sim_time,
                                    overrides=by_node.get(spec.name, ()), config_dir=config_dir)
            for spec in nodes}
