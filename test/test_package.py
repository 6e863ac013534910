# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The package is honest for colcon, rosdep and pip.

Manifest, rosdep keys, install layout, scripts.
"""
from __future__ import annotations

import ast
from pathlib import Path
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent
ROSDEP_KEYS = yaml.safe_load((ROOT / 'test' / 'data' / 'rosdep_keys.yaml').read_text())
# What a third-party import of the package's code needs declared: its rosdep key, or None for a
# documented pip route (README: primesense, the OpenNI2 bindings of the live depth driver).
IMPORT_KEYS = {'numpy': 'python3-numpy', 'cv2': 'python3-opencv', 'yaml': 'python3-yaml',
               'rosbags': 'python3-rosbags-pip', 'primesense': None}
ROS_IMPORTS = {'rclpy', 'rcl_interfaces', 'std_msgs', 'sensor_msgs', 'geometry_msgs', 'nav_msgs',
               'visualization_msgs', 'diagnostic_msgs', 'rosgraph_msgs', 'tf2_msgs', 'launch',
               'launch_ros'}


def _manifest() -> ET.Element:
    return ET.parse(ROOT / 'package.xml').getroot()


def _depends() -> dict[str, set[str]]:
    tags = ('depend', 'build_depend', 'exec_depend', 'test_depend', 'buildtool_depend',
            'build_export_depend')
    return {tag: {e.text.strip() for e in _manifest().iter(tag)} for tag in tags}


def test_package_xml_format_3_ament_python():
    root = _manifest()
    assert root.get('format') == '3'
    assert root.findtext('name') == 'guidance_nodes'
    assert root.find('export/build_type').text == 'ament_python'


def test_every_depend_is_a_rosdep_key_of_the_checked_snapshot():
    keys = ROSDEP_KEYS['keys']
    assert len(ROSDEP_KEYS['rosdistro_commit']) == 40
    unknown = {tag: sorted(names - set(keys)) for tag, names in _depends().items() if names
               - set(keys)}
    assert (
        not unknown
    ), f'not rosdep keys in rosdistro {ROSDEP_KEYS["rosdistro_commit"]}: {unknown}'
    # the ones that broke `rosdep install` before, and open3d (a benchmark's, not the package's)
    declared = set().union(*_depends().values())
    assert not declared & {'espeak-ng', 'libopenni2-0', 'python3-open3d-pip'}


def _third_party_imports() -> set[str]:
    names = set()
    for folder in ('guidance_nodes', 'msg_adapters', 'launch'):
        for path in (ROOT / folder).rglob('*.py'):
            for node in ast.walk(ast.parse(path.read_text())):
                if isinstance(node, ast.Import):
                    names |= {a.name.split('.')[0] for a in node.names}
                elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                    names.add(node.module.split('.')[0])
    return names - set(sys.stdlib_module_names) - {'guidance_nodes', 'msg_adapters'}


def test_what_the_code_imports_is_declared():
    exec_depends = _depends()['exec_depend']
    imports = _third_party_imports()
    unruled = imports - set(IMPORT_KEYS) - ROS_IMPORTS
    assert not unruled, f'imports without a rule here: {unruled}'
    missing = sorted(m for m in imports & ROS_IMPORTS if m not in exec_depends)
    keys = {IMPORT_KEYS[m] for m in imports & set(IMPORT_KEYS) if IMPORT_KEYS[m]}
    missing += sorted(keys - exec_depends)
    assert not missing, missing
    readme = (ROOT / 'README.md').read_text()
    assert all('pip install' in readme and m in readme for m, key in IMPORT_KEYS.items()
               if key is None)


def test_colcon_layout_files_exist():
    assert (ROOT / 'resource' / 'guidance_nodes').is_file()
    cfg = (ROOT / 'setup.cfg').read_text()
    assert 'script_dir=$base/lib/guidance_nodes' in cfg
    assert 'install_scripts=$base/lib/guidance_nodes' in cfg
    assert (
        ROOT / 'interfaces' / 'COLCON_IGNORE'
    ).is_file(), 'colcon must not build our tf2_msgs over the distro one'


def test_the_install_has_what_the_commands_need_and_paths_finds_it(tmp_path):
    """
    share/guidance_nodes/ of an install holds config/, launch/ and every bag.

    The installed package (no source tree beside it) finds them there, as `guidance-launch demo`
    does.
    """
    prefix = tmp_path / 'install'
    run = subprocess.run([sys.executable, 'setup.py', '-q', 'install_data', '--install-dir',
                          str(prefix)],
                         cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    share = prefix / 'share' / 'guidance_nodes'
    assert (share / 'package.xml').is_file() and (
        share / 'launch' / 'guidance.launch.py'
    ).is_file()
    assert sorted(p.name for p in (share / 'config').iterdir()) == sorted(
        p.name for p in (ROOT / 'config').iterdir()
    )
    bags = sorted(p.relative_to(ROOT / 'bags') for p in (ROOT / 'bags').rglob('*') if p.is_file())
    assert bags and sorted(p.relative_to(share / 'bags') for p in (share / 'bags').rglob('*')
                           if p.is_file()) == bags
    site = (
        prefix / 'lib' / f'python{sys.version_info.major}.{sys.version_info.minor}'
        / 'site-packages')
    for package in ('guidance_nodes', 'msg_adapters'):
        shutil.copytree(ROOT / package, site / package,
                        ignore=shutil.ignore_patterns('__pycache__'))
    probe = (
        'from guidance_nodes import paths; from guidance_nodes.launcher.demo import bundled_bags;'
        ' print(paths.config_dir(), paths.bags_dir(), paths.launch_dir(), len(bundled_bags()),'
        ' sep="\\n")')
    out = subprocess.run([sys.executable, '-c', probe], cwd=tmp_path, capture_output=True,
                         text=True, timeout=120,
                         env={'PATH': '/usr/bin:/bin', 'PYTHONPATH': str(site),
                              'HOME': str(tmp_path)})
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == [str(share / 'config'), str(share / 'bags'),
                                  str(share / 'launch'),
                                  str(len({b.parts[0] for b in bags
                                           if b.name == 'metadata.yaml'}))]


def test_guidance_launch_help_exits_zero():
    exe = Path(sys.executable).parent / 'guidance-launch'
    result = subprocess.run([str(exe), '--help'], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert 'replay' in result.stdout and 'demo' in result.stdout


@pytest.mark.parametrize('tool', ['guidance-launch', 'guidance-sim', 'guidance-rig',
                                  'guidance-calibrate'])
def test_every_tool_help_says_what_it_does(tool):
    """Each tool's --help shows its module's summary (argparse's description) after the usage."""
    exe = Path(sys.executable).parent / tool
    result = subprocess.run([str(exe), '--help'], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    after_usage = result.stdout.split('\n\n', 1)[1]
    description = after_usage.lstrip('\n').splitlines()[0]
    assert description and not description.endswith(':'), result.stdout[:400]
