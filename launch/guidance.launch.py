# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
r"""
The guidance graph for people who have ROS 2 Jazzy installed.

    ros2 launch guidance_nodes guidance.launch.py mode:=live [rig_file:=RIG] [skip:=speech]
    ros2 launch guidance_nodes guidance.launch.py mode:=replay rig_file:=BAG/rig.yaml
        # then: ros2 bag play BAG --clock
    ros2 launch guidance_nodes guidance.launch.py mode:=live \
        params:="guidance.repeat_s:=3 speech.enabled:=false"

The nodes, their config files, the rig file, the overrides and the priorities come from
guidance_nodes.launcher.launch_graph, which reads the node table guidance-launch starts, so the
two cannot drift. live: drivers and processing nodes; replay: the processing nodes on sim time.
"""

from types import SimpleNamespace

ARGUMENTS = (
    ('mode', 'live',
     'live (drivers + processing) or replay (processing, fed by ros2 bag play --clock)'),
    ('rig_file', '', 'the rig file (empty: share/guidance_nodes/config/rig.yaml)'),
    ('use_sim_time', '', 'true / false (empty: true in replay, false live)'),
    ('skip', '', 'nodes not to start, comma-separated (e.g. speech,overlay)'),
    ('params', '', 'overrides NODE.NAME:=VALUE, space-separated (as guidance-launch --param)'),
)


def real_launch_api() -> SimpleNamespace:
    from launch_ros.actions import Node

    from launch import LaunchDescription
    from launch.actions import DeclareLaunchArgument
    from launch.actions import OpaqueFunction
    from launch.substitutions import LaunchConfiguration
    return SimpleNamespace(LaunchDescription=LaunchDescription,
                           DeclareLaunchArgument=DeclareLaunchArgument,
                           OpaqueFunction=OpaqueFunction, LaunchConfiguration=LaunchConfiguration,
                           Node=Node)


def nodes_for(api, values: dict) -> list:
    """launch_ros Nodes of the graph, from the launch arguments' values."""
    from guidance_nodes.launcher.launch_graph import launch_nodes
    sim_time = {'true': True, 'false': False}.get(values['use_sim_time'].strip().lower())
    entries = launch_nodes(values['mode'], rig_file=values['rig_file'] or None,
                           use_sim_time=sim_time,
                           overrides=values['params'].split(),
                           skip=[s for s in values['skip'].split(',') if s])
    return [api.Node(package='guidance_nodes', executable=e.executable, name=e.name,
                     output='screen',
                     parameters=[*e.parameter_files, e.parameters],
                     prefix=e.prefix) for e in entries]


def generate_launch_description(api=None):
    api = api or real_launch_api()

    def evaluate(context, *_args, **_kwargs):
        return nodes_for(api, {name: api.LaunchConfiguration(name).perform(context) for name,
                               *_ in ARGUMENTS})

    return api.LaunchDescription(
        [api.DeclareLaunchArgument(name, default_value=default, description=text) for name,
         default, text in ARGUMENTS]
        + [api.OpaqueFunction(function=evaluate)])
