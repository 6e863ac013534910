# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
floor_expansion's parameters.

Declared from ExpansionOptions, a runtime change reaches the expander.

The node runs in this process (a real rclpy node, DDS isolated by test/conftest.py); no frames
are sent: the test reads the node's expander after its floor worker swapped it in.
"""
from __future__ import annotations

from guidance_nodes import paths
from guidance_nodes.floor_expansion.expansion_options import ExpansionOptions
from guidance_nodes.nodes.floor_expansion_node import FloorExpansionNode
from guidance_nodes.nodes.floor_expansion_node import PARAMS
from guidance_nodes.options import leaves
import pytest
import rclpy
from rclpy.parameter import Parameter
import yaml

SWAP_TIMEOUT_S = 10.0


@pytest.fixture
def start_node(tmp_path):
    started = []

    def start(overrides: dict | None = None) -> FloorExpansionNode:
        files = [paths.config_dir() / 'floor_expansion.yaml']
        if overrides:
            files.append(tmp_path / 'overrides.yaml')
            files[-1].write_text(
                yaml.safe_dump({'floor_expansion': {'ros__parameters': overrides}})
            )
        args = ['--ros-args'] + [a for f in files for a in ('--params-file', str(f))]
        rclpy.init(args=args)
        started.append(FloorExpansionNode())
        return started[-1]
    yield start
    for node in started:
        node.destroy_node()
    rclpy.try_shutdown()


def _swapped(node: FloorExpansionNode) -> None:
    """Wait until the floor worker ran everything queued before (the expander's swap among it)."""
    node._floor_worker.submit(None, lambda: None,
                              droppable=False)[0].result(timeout=SWAP_TIMEOUT_S)


def _step_names(node: FloorExpansionNode) -> list[str]:
    return [step.name for step in node.expander.steps]


def test_the_config_file_gives_the_default_options_described_as_parameters(start_node):
    node = start_node()
    assert node.expander.options == ExpansionOptions()
    described = node.describe_parameter('growing.similarity_min')
    assert described.description.startswith('Bhattacharyya') and not described.read_only
    assert described.floating_point_range[0].to_value == 1.0
    assert node.get_parameter('watershed.enabled').value is True


def test_a_runtime_parameter_change_reaches_the_expander(start_node):
    node = start_node()
    first = node.expander
    assert node.set_parameters([Parameter('growing.similarity_min', value=0.8)])[0].successful
    _swapped(node)
    assert node.expander is not first and node.expander.options.growing.similarity_min == 0.8
    assert 'holes' not in _step_names(node)
    assert node.set_parameters([Parameter('holes.enabled', value=True)])[0].successful
    _swapped(node)
    assert 'holes' in _step_names(node) and node.expander.options.growing.similarity_min == 0.8
    # Out of range or of the wrong type: refused, and the expander stays as it was.
    kept = node.expander
    assert not node.set_parameters([Parameter('growing.similarity_min', value=1.5)])[0].successful
    assert not node.set_parameters([Parameter('border_band.band_px', value='wide')])[0].successful
    _swapped(node)
    assert node.expander is kept and node.get_parameter('growing.similarity_min').value == 0.8


def test_a_value_from_a_params_file_reaches_the_expander(start_node):
    node = start_node({'watershed': {'enabled': False}, 'superpixels': {'count': 600}})
    assert node.expander.options.superpixels.count == 600
    assert 'watershed' not in _step_names(node) and 'not_floor' in _step_names(node)


def test_the_config_file_holds_only_values_that_differ_from_the_defaults():
    config = yaml.safe_load((paths.config_dir() / 'floor_expansion.yaml').read_text())
    values = config['floor_expansion']['ros__parameters'] or {}
    defaults = {leaf.path: leaf.default for leaf in leaves(ExpansionOptions())}
    defaults.update({spec.name: spec.default for spec in PARAMS})
    for name, value in values.items():
        assert name in defaults, f'{name} is no parameter of floor_expansion'
        assert value != defaults[name], f'{name}: {value} is the default'
