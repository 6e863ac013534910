# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
door_detection's parameters.

The detector's are DoorOptions (one per leaf, described, ranged), the config file's values are the
defaults, and a runtime change is validated and gives a new detector.

The node is made in this process (no DDS traffic is needed to read and set its parameters).
"""
from __future__ import annotations

from pathlib import Path
import sys

from guidance_nodes import paths
from guidance_nodes.doors.options import DoorOptions
from guidance_nodes.nodes.door_detection_node import DoorDetectionNode
from guidance_nodes.options import leaves
from guidance_nodes.rig import save_rig
import pytest
import rclpy
from rclpy.parameter import Parameter

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'doors'))
import door_scenes  # noqa: E402, I100  (a sibling helper, after its sys.path line)


@pytest.fixture
def node(tmp_path):
    rig_file = tmp_path / 'rig.yaml'
    save_rig(door_scenes.RIG, rig_file)
    rclpy.init(args=['--ros-args', '--params-file',
                     str(paths.config_dir() / 'door_detection.yaml'),
                     '-p', f'rig_file:={rig_file}'])
    try:
        made = DoorDetectionNode()
        try:
            yield made
        finally:
            made.destroy_node()
    finally:
        rclpy.shutdown()


def test_the_config_gives_the_values_used_before_the_options_were_declared(node):
    o = node.detector.options
    assert o == DoorOptions()
    # the values config/door_detection.yaml held when it listed them (max_distance_m was 6.0 until
    # issue 12: doors are counted to 8 m, and the wall's foot from the image reaches them;
    # width_max_m was 1.4 until double doors up to 1.8 m joined, single_width_max_m keeps 1.4)
    assert (o.hypotheses.width_min_m, o.hypotheses.width_max_m, o.hypotheses.single_width_max_m,
            o.hypotheses.max_distance_m) == (0.6, 1.9, 1.4, 7.5)
    assert (o.verify.door_height_min_m, o.verify.door_height_max_m,
            o.verify.min_wall_contrast) == (1.9, 2.25, 8.0)
    assert (o.lines.min_score, o.lines.gradient_min, o.door_thickness_m) == (0.7, 40.0, 0.12)
    p = node.p
    assert (p.pair_tolerance_s, p.input_wait_s, p.image_reduction,
            p.max_rate_hz) == (0.04, 0.5, 2, 7.5)


def test_every_option_is_a_described_parameter(node):
    for leaf in leaves(DoorOptions()):
        described = node.describe_parameter(leaf.path)
        assert described.description == leaf.description and described.description
        if leaf.low is not None and isinstance(leaf.default, float):
            assert described.floating_point_range[0].from_value == leaf.low


def test_a_runtime_change_is_validated_and_applied_to_a_new_detector(node):
    before = node.detector
    assert not node.set_parameters([Parameter('hypotheses.width_max_m', value=-1.0)])[0].successful
    assert node.detector is before
    assert node.set_parameters([Parameter('hypotheses.width_max_m', value=1.2)])[0].successful
    assert node.detector is not before and node.detector.options.hypotheses.width_max_m == 1.2
    assert node.detector.options.verify == DoorOptions().verify
    assert node.set_parameters([Parameter('view.width_px', value=360)])[0].successful
    assert node.detector.cache.spec.width_px == 360                # a new view (tables) too
