"""The package is honest for colcon and pip: manifest, entry points, set-up scripts."""
from __future__ import annotations

import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RUN_DEPENDS = {'rclpy', 'sensor_msgs', 'geometry_msgs', 'nav_msgs', 'std_msgs', 'visualization_msgs',
               'diagnostic_msgs', 'python3-numpy', 'python3-opencv', 'python3-yaml'}


def test_package_xml_format_3_names_the_run_dependencies():
    root = ET.parse(ROOT / 'package.xml').getroot()
    assert root.get('format') == '3'
    assert root.findtext('name') == 'guidance_nodes'
    depends = {e.text for e in root.iter('exec_depend')}
    assert RUN_DEPENDS <= depends
    assert root.find('export/build_type').text == 'ament_python'


def test_colcon_layout_files_exist():
    assert (ROOT / 'resource' / 'guidance_nodes').is_file()
    cfg = (ROOT / 'setup.cfg').read_text()
    assert 'script_dir=$base/lib/guidance_nodes' in cfg
    assert 'install_scripts=$base/lib/guidance_nodes' in cfg


def test_guidance_launch_help_exits_zero():
    exe = Path(sys.executable).parent / 'guidance-launch'
    result = subprocess.run([str(exe), '--help'], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert 'replay' in result.stdout and 'demo' in result.stdout
