# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Node parameters: one source of defaults, config files with only what differs, runtime changes.

The option dataclasses give every parameter its default, description and range; config/<node>.yaml
may only override them. A `set_parameters` call through a node's parameter service (a real node
process over DDS) either changes what the node does from then on or, for a read-only parameter,
is refused.
"""
from __future__ import annotations

import os
from pathlib import Path
import subprocess
import sys
import time

from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.drivers.driver_options import DepthDriverOptions
from guidance_nodes.drivers.driver_options import FisheyeDriverOptions
from guidance_nodes.floor_plane_options import FloorOptions
from guidance_nodes.floor_plane_options import RIG_RANGES
from guidance_nodes.free_space import FreeSpaceOptions
from guidance_nodes.free_space import GridSpec
from guidance_nodes.nodes import depth_bridge
from guidance_nodes.nodes import fisheye_driver
from guidance_nodes.nodes import floor_plane_node
from guidance_nodes.nodes import free_space_node
from guidance_nodes.nodes import overlay_node
from guidance_nodes.nodes import speech_node
from guidance_nodes.overlay import OverlayOptions
from guidance_nodes.ros_support.parameters import option_specs
from guidance_nodes.ros_support.qos import LATCHED_QOS
from guidance_nodes.speech import SpeechOptions
from guidance_nodes.voice_command import VoiceOptions
from msg_adapters import array_to_image
from msg_adapters import grid_to_occupancy
from msg_adapters import make_header
from msg_adapters import occupancy_to_grid
from nav_msgs.msg import OccupancyGrid
import numpy as np
import pytest
from rcl_interfaces.srv import GetParameters
from rcl_interfaces.srv import SetParameters
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from sensor_msgs.msg import Image
from std_msgs.msg import String
import yaml

RELIABLE = QoSProfile(depth=20, reliability=ReliabilityPolicy.RELIABLE)
S = 1_000_000_000

# Each node's declared parameters: its wiring ParamSpecs and the options it declares (prefix,
# exclude).
DECLARED = {
    'floor_plane': floor_plane_node.PARAMS + option_specs(FloorOptions(), exclude=RIG_RANGES),
    'free_space': free_space_node.PARAMS + option_specs(GridSpec(), prefix='grid.')
    + option_specs(FreeSpaceOptions()), 'guidance': option_specs(VoiceOptions()),
    'overlay': overlay_node.PARAMS + option_specs(OverlayOptions()),
    'speech': speech_node.PARAMS + option_specs(SpeechOptions()),
    'depth_bridge': depth_bridge.PARAMS + option_specs(DepthDriverOptions()),
    'fisheye_driver': fisheye_driver.PARAMS + option_specs(FisheyeDriverOptions())}


@pytest.mark.parametrize('node_name', sorted(DECLARED))
def test_config_file_holds_only_values_that_differ_from_the_defaults(node_name):
    config = yaml.safe_load((paths.config_dir() / f'{node_name}.yaml').read_text())
    values = config[node_name]['ros__parameters'] or {}
    defaults = {spec.name: spec.default for spec in DECLARED[node_name]}
    assert len(defaults) == len(DECLARED[node_name]), 'a parameter is declared twice'
    assert set(values) <= set(
        defaults
    ), f'not parameters of {node_name}: {set(values) - set(defaults)}'
    assert not [name for name, value in values.items() if value == defaults[name]]


class NodeUnderTest:
    """One node process with its config file, and a test node that talks to it over DDS."""

    def __init__(self, name: str) -> None:
        self.name = name
        self.proc = subprocess.Popen(
            [str(Path(sys.executable).parent / name), '--ros-args', '--params-file',
             str(paths.config_dir() / f'{name}.yaml')],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=dict(os.environ))
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(f'{name}_parameter_test', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._set = self.node.create_client(SetParameters, f'/{name}/set_parameters')
        self._get = self.node.create_client(GetParameters, f'/{name}/get_parameters')

    def spin_until(self, predicate, timeout_s: float = 30.0) -> bool:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if predicate():
                return True
            assert self.proc.poll() is None, f'{self.name} exited: {self.proc.stdout.read()}'
            self.executor.spin_once(timeout_sec=0.05)
        return predicate()

    def _call(self, client, request):
        assert self.spin_until(client.service_is_ready,
                               60.0), f'{self.name} offers no parameter service'
        future = client.call_async(request)
        assert self.spin_until(future.done,
                               20.0), f'{self.name} did not answer {type(request).__name__}'
        return future.result()

    def set_parameter(self, name: str, value):
        """Return the SetParametersResult of one parameter set through the parameter service."""
        request = SetParameters.Request(parameters=[Parameter(name,
                                                              value=value).to_parameter_msg()])
        return self._call(self._set, request).results[0]

    def get_parameter(self, name: str):
        value = self._call(self._get, GetParameters.Request(names=[name])).values[0]
        return Parameter.from_parameter_msg(type('P', (), {'name': name, 'value': value})()).value

    def close(self) -> str:
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return self.proc.stdout.read()


@pytest.fixture
def node_under_test():
    started: list[NodeUnderTest] = []

    def start(name: str) -> NodeUnderTest:
        started.append(NodeUnderTest(name))
        return started[-1]
    yield start
    for item in started:
        logs = item.close()
        assert 'Traceback' not in logs, logs


def test_a_runtime_change_of_guidance_repeat_interval_changes_how_often_it_speaks(node_under_test):
    guidance = node_under_test('guidance')
    # as free_space
    grids = guidance.node.create_publisher(OccupancyGrid, topics.FREE_SPACE_GRID, LATCHED_QOS)
    commands: list[str] = []
    guidance.node.create_subscription(String, topics.GUIDANCE_COMMAND,
                                      lambda m: commands.append(m.data), RELIABLE)
    spec = GridSpec()
    cells = np.zeros(spec.shape, np.int8)            # free all round: the same command every time
    assert guidance.spin_until(lambda: grids.get_subscription_count() > 0
                               and guidance.node.count_publishers(topics.GUIDANCE_COMMAND) > 0,
                               60.0)

    def say(first_s: float, count: int) -> list[str]:
        """Grids 0.5 s of capture time apart; the commands they brought."""
        before = len(commands)
        for i in range(count):
            stamp = int((first_s + 0.5 * i) * S)
            grids.publish(grid_to_occupancy(cells, spec.resolution_m, spec.origin_xy,
                                            make_header(stamp, topics.FOOTPRINT_FRAME)))
            guidance.spin_until(lambda: False, 0.2)
        guidance.spin_until(lambda: False, 1.0)
        return commands[before:]

    # Warm up until the first grid is answered (the grid's reader may see us late).
    assert guidance.spin_until(lambda: bool(say(1.0, 1) or commands), 30.0)
    # repeat_interval_s 3.0: nothing due until 4.0 s
    assert say(1.5, 4) == []
    result = guidance.set_parameter('repeat_interval_s', 0.4)
    assert result.successful, result.reason
    repeated = say(3.5, 4)
    # every grid 0.5 s apart: said again
    assert len(repeated) == 4 and len(set(repeated)) == 1, repeated
    assert not guidance.set_parameter('repeat_interval_s', -1.0).successful     # out of its range


def test_a_runtime_grid_change_applies_and_read_only_wiring_is_refused(node_under_test):
    free_space = node_under_test('free_space')
    masks = free_space.node.create_publisher(Image, topics.FLOOR_EXPANDED_MASK, RELIABLE)
    grids: list[OccupancyGrid] = []
    free_space.node.create_subscription(OccupancyGrid, topics.FREE_SPACE_GRID, grids.append,
                                        RELIABLE)
    rig = free_space_node.load_rig(paths.default_rig_file())
    # no floor: answered at once
    empty = np.zeros((rig.fisheye.height, rig.fisheye.width), np.uint8)
    assert free_space.spin_until(lambda: masks.get_subscription_count() > 0
                                 and free_space.node.count_publishers(topics.FREE_SPACE_GRID) > 0,
                                 60.0)

    def grid_for(stamp_s: float) -> OccupancyGrid:
        stamp = int(stamp_s * S)

        def mine():
            return [g for g in grids if g.header.stamp.sec * S + g.header.stamp.nanosec == stamp]

        for _ in range(10):   # a volatile reader may miss the first masks while it matches us
            masks.publish(array_to_image(empty, 'mono8', make_header(stamp, topics.FISHEYE_FRAME)))
            if free_space.spin_until(lambda: bool(mine()), 3.0):
                return mine()[0]
        raise AssertionError(f'no grid for the mask at {stamp_s} s')

    assert occupancy_to_grid(grid_for(1.0))[1] == pytest.approx(0.05)
    result = free_space.set_parameter('grid.resolution_m', 0.1)
    assert result.successful, result.reason
    cells, resolution_m, _origin = occupancy_to_grid(grid_for(2.0))
    assert resolution_m == pytest.approx(0.1) and cells.shape == GridSpec(resolution_m=0.1).shape
    refused = free_space.set_parameter('rig_file', '/elsewhere/rig.yaml')
    assert not refused.successful and 'read-only' in refused.reason
    assert free_space.get_parameter('rig_file') == ''
    # the options' own check (x0 <= x1)
    assert not free_space.set_parameter('wearer_x_m', [0.5, -0.5]).successful
    assert free_space.get_parameter('grid.resolution_m') == pytest.approx(0.1)
