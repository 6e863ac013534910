# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""ament_python package: builds with colcon on ROS 2 Jazzy and installs with pip into a venv."""
from glob import glob
from pathlib import Path

from setuptools import find_packages
from setuptools import setup

PACKAGE = 'guidance_nodes'

NODES = {
    'depth_bridge': 'guidance_nodes.nodes.depth_bridge:main',
    'fisheye_driver': 'guidance_nodes.nodes.fisheye_driver:main',
    'floor_plane': 'guidance_nodes.nodes.floor_plane_node:main',
    'floor_expansion': 'guidance_nodes.nodes.floor_expansion_node:main',
    'door_detection': 'guidance_nodes.nodes.door_detection_node:main',
    'free_space': 'guidance_nodes.nodes.free_space_node:main',
    'guidance': 'guidance_nodes.nodes.guidance_node:main',
    'overlay': 'guidance_nodes.nodes.overlay_node:main',
    'speech': 'guidance_nodes.nodes.speech_node:main'}
TOOLS = {
    'guidance-launch': 'guidance_nodes.launcher.cli:main',
    'guidance-sim': 'guidance_nodes.sim.cli:main', 'guidance-rig': 'guidance_nodes.rig_cli:main',
    'guidance-calibrate': 'guidance_nodes.calibration.cli:main'}


def share_tree(folder: str) -> list[tuple[str, list[str]]]:
    """data_files entries that install every file under `folder` into share/<package>/<folder>."""
    dirs = sorted({path.parent for path in Path(folder).rglob('*') if path.is_file()})
    return [(f'share/{PACKAGE}/{d.as_posix()}', sorted(str(f) for f in d.iterdir()
                                                       if f.is_file())) for d in dirs]


setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(
        include=['guidance_nodes', 'guidance_nodes.*', 'msg_adapters', 'msg_adapters.*']
    ),
    data_files=[
        ('share/ament_index/resource_index/packages', [f'resource/{PACKAGE}']),
        (f'share/{PACKAGE}', ['package.xml']),
        (f'share/{PACKAGE}/config', glob('config/*.yaml') + glob('config/*.xml')),
        (f'share/{PACKAGE}/launch', glob('launch/*.launch.py')),
        *share_tree('bags'),  # guidance-launch demo replays them from share/ in a colcon install
    ],
    # rclpy and the message packages come from the ROS install (colcon) or the
    # ros-jazzy-* wheels (pip); they are not listed here so colcon never pulls them from PyPI.
    install_requires=['setuptools', 'numpy', 'pyyaml'],
    zip_safe=True,
    maintainer='Guidance graph maintainers',
    maintainer_email='maintainers@guidance-graph.invalid',
    description=(
        'Floor extraction, floor expansion, door detection and spoken guidance as a ROS 2 graph.'
    ),
    license='Apache-2.0',
    entry_points={
        'console_scripts': [f'{name} = {target}' for name, target in {**NODES, **TOOLS}.items()],
    },
)
