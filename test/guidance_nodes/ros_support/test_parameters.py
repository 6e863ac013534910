# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
declare_parameters, declare_options.

Defaults, --params-file overrides, types, descriptors, checks.
"""
from __future__ import annotations

import array
from dataclasses import dataclass

from guidance_nodes.errors import GuidanceError
from guidance_nodes.options import group
from guidance_nodes.options import option
from guidance_nodes.ros_support.parameters import declare_options
from guidance_nodes.ros_support.parameters import declare_parameters
from guidance_nodes.ros_support.parameters import ParamSpec
import pytest
import rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter
import yaml

SPECS = (
    ParamSpec('pair_tolerance_s', 0.04, 'largest stamp difference that still pairs, seconds'),
    ParamSpec('rig_file', '', 'rig.yaml path; empty = the default rig'),
    ParamSpec('queue_depth', 5, 'subscription queue'),
    ParamSpec('publish_points', True, 'publish /floor/points'),
    ParamSpec('bearings_deg', [-90.0, 90.0], 'scan range'),
    ParamSpec('grid.resolution_m', 0.05, 'cell size, metres'),
    ParamSpec('frame_id', 'user_footprint', 'output frame', read_only=True),)


def node_with(tmp_path, overrides: dict | None, name: str = 'param_test_node'):
    args = []
    if overrides is not None:
        path = tmp_path / 'params.yaml'
        path.write_text(yaml.safe_dump({name: {'ros__parameters': overrides}}))
        args = ['--ros-args', '--params-file', str(path)]
    ctx = rclpy.Context()
    rclpy.init(context=ctx, args=args)
    return ctx, Node(name, context=ctx)


@pytest.fixture
def made(tmp_path):
    created = []

    def make(overrides=None):
        ctx, node = node_with(tmp_path, overrides)
        created.append((ctx, node))
        return node
    yield make
    for ctx, node in created:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)


def test_defaults_and_descriptors(made):
    node = made()
    p = declare_parameters(node, SPECS)
    assert (p.pair_tolerance_s, p.rig_file, p.queue_depth, p.publish_points) == (0.04, '', 5, True)
    assert p.bearings_deg == [-90.0, 90.0] and p.grid_resolution_m == 0.05
    assert node.describe_parameter('pair_tolerance_s').description.startswith('largest stamp')
    assert node.describe_parameter('frame_id').read_only


def test_params_file_overrides(made):
    node = made({'pair_tolerance_s': 0.02, 'rig_file': '/tmp/rig.yaml', 'queue_depth': 9,
                 'publish_points': False, 'bearings_deg': [-45, 45],
                 'grid': {'resolution_m': 0.025},
                 'frame_id': 'map'})
    p = declare_parameters(node, SPECS)
    assert p.pair_tolerance_s == 0.02 and p.rig_file == '/tmp/rig.yaml' and p.queue_depth == 9
    assert p.publish_points is False and p.grid_resolution_m == 0.025 and p.frame_id == 'map'
    # integers in YAML for float parameters are accepted as floats
    assert p.bearings_deg == [-45.0, 45.0] and all(type(v) is float for v in p.bearings_deg)


def test_integer_for_float_becomes_float(made):
    node = made({'pair_tolerance_s': 1})
    p = declare_parameters(node, SPECS)
    assert p.pair_tolerance_s == 1.0 and type(p.pair_tolerance_s) is float
    assert node.get_parameter('pair_tolerance_s').type_ == Parameter.Type.DOUBLE


@pytest.mark.parametrize('overrides, message', [
    ({'pair_tolerance_s': 'soon'}, "parameter pair_tolerance_s must be a number, got 'soon'"),
    ({'queue_depth': 2.5}, 'parameter queue_depth must be an integer, got 2.5'),
    ({'publish_points': 1}, 'parameter publish_points must be a boolean, got 1'),
    ({'bearings_deg': ['a', 'b']}, 'parameter bearings_deg must be a list of numbers')])
def test_wrong_types_refused(made, overrides, message):
    node = made(overrides)
    with pytest.raises(GuidanceError, match=message):
        declare_parameters(node, SPECS)


def test_runtime_changes_checked(made):
    node = made()
    declare_parameters(node, SPECS)
    bad = node.set_parameters([Parameter('queue_depth', value='many')])[0]
    assert not bad.successful and 'queue_depth must be an integer' in bad.reason
    ok = node.set_parameters([Parameter('pair_tolerance_s', value=0.1)])[0]
    assert ok.successful and node.get_parameter('pair_tolerance_s').value == 0.1
    assert not node.set_parameters([Parameter('frame_id', value='map')])[0].successful


def test_untyped_default_refused(made):
    with pytest.raises(ValueError, match='empty list'):
        declare_parameters(made(), (ParamSpec('names', [], 'no type'),))


@dataclass(frozen=True)
class _Growing:
    """Region growing."""

    similarity_min: float = option(0.7, 'Bhattacharyya coefficient to a reference, at least',
                                   low=0.0, high=1.0)
    rings: int = option(3, 'rings of superpixels', low=1, high=10)
    value_ratio: tuple[float, float] = option((0.9, 1.3), 'brightness over the seed, low and high')


@dataclass(frozen=True)
class _Expansion:
    work_scale: int = option(2, 'process at 1/work_scale', low=1, high=8)
    growing: _Growing = group(_Growing)


def test_options_become_parameters_with_descriptions_and_ranges(made):
    node = made({'growing': {'similarity_min': 0.8, 'value_ratio': [0.8, 1.4]}})
    options = declare_options(node, _Expansion())
    assert options.growing.similarity_min == 0.8 and options.growing.value_ratio == (0.8, 1.4)
    assert options.work_scale == 2 and options.growing.rings == 3
    described = node.describe_parameter('growing.similarity_min')
    assert described.description.startswith('Bhattacharyya')
    assert (described.floating_point_range[0].from_value,
            described.floating_point_range[0].to_value) == (0.0, 1.0)
    assert node.describe_parameter('growing.rings').integer_range[0].to_value == 10


def test_an_option_out_of_its_range_is_refused_at_start_with_its_name(made):
    node = made({'growing': {'rings': 0}})
    with pytest.raises(GuidanceError, match=r'growing.rings must lie in \[1, 10\]'):
        declare_options(node, _Expansion())


def test_a_runtime_change_is_validated_and_applied(made):
    node = made()
    seen = []
    declare_options(node, _Expansion(), on_change=seen.append)
    assert not node.set_parameters([Parameter('growing.similarity_min', value=1.5)])[0].successful
    assert node.set_parameters([Parameter('growing.similarity_min', value=0.9)])[0].successful
    assert seen and seen[-1].growing.similarity_min == 0.9 and seen[-1].work_scale == 2


def test_options_without_a_change_handler_are_read_only(made):
    node = made()
    declare_options(node, _Expansion(), prefix='expansion.')
    assert node.describe_parameter('expansion.growing.rings').read_only
    assert not node.set_parameters([Parameter('expansion.growing.rings', value=4)])[0].successful


@dataclass(frozen=True)
class _Band:
    low_m: float = option(0.5, 'lower edge', low=0.0, high=10.0)
    high_m: float = option(4.0, 'upper edge', low=0.0, high=10.0)
    edges_m: tuple[float, float] = option((1.0, 2.0), 'two edges')

    def __post_init__(self) -> None:
        if self.low_m > self.high_m:
            raise GuidanceError(f'low_m ({self.low_m}) must not exceed high_m ({self.high_m})')


def test_excluded_leaves_are_not_parameters_and_keep_their_value(made):
    node = made()
    options = declare_options(node, _Band(high_m=6.0), exclude=('high_m',))
    assert (
        options.high_m == 6.0 and not node.has_parameter('high_m') and node.has_parameter('low_m')
    )


def test_a_change_the_options_own_checks_refuse_is_refused_and_not_applied(made):
    node = made()
    seen = []
    declare_options(node, _Band(), on_change=seen.append)
    refused = node.set_parameters([Parameter('low_m', value=5.0)])[0]
    assert not refused.successful and 'must not exceed' in refused.reason
    assert node.get_parameter('low_m').value == 0.5 and seen == []


def test_a_combination_the_options_refuse_ends_the_start_with_one_error(made):
    node = made({'low_m': 5.0})
    with pytest.raises(GuidanceError, match='must not exceed'):
        declare_options(node, _Band())


def test_a_list_from_the_parameter_service_is_taken(made):
    node = made()
    seen = []
    declare_options(node, _Band(), on_change=seen.append)
    # The parameter service hands list values over as array.array, not list.
    assert node.set_parameters([Parameter('edges_m',
                                          value=array.array('d', [1.5, 2.5]))])[0].successful
    assert seen[-1].edges_m == (1.5, 2.5)
