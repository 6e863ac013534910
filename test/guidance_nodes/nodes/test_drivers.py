# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
depth_bridge and fisheye_driver: real node classes, real DDS, a subscriber in another process.

The camera is a scripted FrameSource (frames, an unplugged cable, frames again); the probe process
checks what a consumer sees: bit-exact images, camera_info from the rig with the image's stamp,
and the diagnostics going OK -> ERROR (with the reason) -> OK while the node keeps running.
Start-up failures run the real entry points as subprocesses.
"""
from __future__ import annotations

import os
from pathlib import Path
import signal
import subprocess
import sys
import threading
import time

from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.drivers.ueye_source import missing_parts
from guidance_nodes.rig import load_rig
from msg_adapters import camera_info_from_rig
from msg_adapters import compressed_to_bgr
from msg_adapters import make_header
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'drivers'))
from driver_fixtures import (  # noqa: E402, I100  (a sibling helper, after its sys.path line)
    colour_frames,
    depth_frames,
    image_array,
    Probe,
    ScriptedSource,
)

ERROR = 2
OUTAGE_S = 1.5
RECONNECT_ARGS = ['--ros-args', '-p', 'reconnect_initial_s:=0.2', '-p', 'reconnect_max_s:=0.4']


def _run_node(node_class, source: ScriptedSource, probe: Probe, *,
              params: tuple[str, ...] = ()) -> None:
    """Spin node_class(source=source) until the probe has its images, then tear down."""
    rclpy.init(args=RECONNECT_ARGS + [arg for param in params for arg in ('-p', param)])
    try:
        node = node_class(source=source)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        spinner = threading.Thread(target=executor.spin, daemon=True)
        spinner.start()
        try:
            probe.wait_ready()   # the probe's readers matched the node's writers ...
            # ... and the writers the readers: a writer sends to matched readers only
            deadline = time.monotonic() + 30.0
            while not (node.image_pub.get_subscription_count()
                       and node.info_pub.get_subscription_count()):
                assert (
                    time.monotonic() < deadline
                ), "the node's publishers never matched the probe"
                time.sleep(0.05)
            source.go()
            probe.process.wait(timeout=60)
            assert node.capture.running, 'the capture thread must survive the outage'
        finally:
            source.end()
            executor.shutdown(timeout_sec=2.0)
            node.destroy_node()
    finally:
        probe.kill()
        rclpy.shutdown()


def _expected_info(intrinsics, stamp_ns: int) -> dict:
    msg = camera_info_from_rig(intrinsics, make_header(stamp_ns, intrinsics.frame_id))
    return {'width': msg.width, 'height': msg.height, 'distortion_model': msg.distortion_model,
            'd': list(msg.d), 'k': list(msg.k), 'p': list(msg.p), 'frame_id': intrinsics.frame_id}


def _check_infos(got: dict, intrinsics) -> None:
    """
    Every image has its info, between the first and last info.

    The probe joins and leaves mid-stream.
    """
    infos = {info['stamp_ns']: info for info in got['infos']}
    assert infos, 'no camera_info received'
    images = [i for i in got['images'] if min(infos) <= i['stamp_ns'] <= max(infos)]
    assert len(images) >= len(got['images']) - 3
    for image in images:
        info = infos.get(image['stamp_ns'])
        assert info is not None, f'no camera_info with the stamp of image {image["stamp_ns"]}'
        assert {k: info[k] for k in _expected_info(intrinsics, 0)} == _expected_info(intrinsics, 0)


def _check_outage(got: dict, source: ScriptedSource, n_before: int) -> None:
    """
    Check the outage's diagnostics and retries.

    ERROR naming the pulled cable between the last frame before and the first after; OK after.
    """
    diags = got['diagnostics']
    # Capture times (host clock) of the last frame before the outage and the first after it.
    last_before = got['images'][n_before - 1]['stamp_ns'] * 1e-9
    first_after = got['images'][n_before]['stamp_ns'] * 1e-9
    errors = [d for d in diags if d['level'] == ERROR and 'USB cable pulled' in d['message']]
    assert errors, f'no ERROR about the pulled cable in {[d["message"] for d in diags]}'
    assert last_before <= errors[0]['recv_s'] <= first_after
    assert 'retrying in' in errors[0]['message']
    # Back: no longer ERROR (a WARN may remain while a rejected frame is recent).
    back = [d for d in diags if d['level'] < ERROR and 'is back' in d['message']]
    assert back and back[0]['recv_s'] > errors[0]['recv_s']
    assert diags[-1]['level'] < ERROR
    # Retried during the outage, at a bounded rate (0.2 s doubling to 0.4 s over 1.5 s: 3..8
    # tries).
    assert 1 <= len(source.failed_opens) <= OUTAGE_S / 0.2 + 1
    assert source.opens == 2


def test_depth_bridge_publishes_exact_frames_and_survives_unplug(tmp_path):
    from guidance_nodes.nodes.depth_bridge import DepthBridge
    rig = load_rig(paths.default_rig_file())
    before, after = depth_frames(4, seed=1), depth_frames(3, seed=2)
    wrong_size = depth_frames(1, seed=3, width=320, height=240)[0]
    source = ScriptedSource(before[:2] + [wrong_size] + before[2:], after, outage_s=OUTAGE_S)
    probe = Probe(tmp_path, image_topic=topics.DEPTH_IMAGE, info_topic=topics.DEPTH_INFO,
                  node='depth_bridge', expect_images=7, timeout_s=40)
    _run_node(DepthBridge, source, probe)
    got = probe.result()

    good = [(stamp, frame) for stamp, frame in source.emitted if frame.shape == (480, 640)]
    assert len(got['images']) == len(good) == 7
    for record, (stamp_ns, frame) in zip(got['images'], good):
        assert record['encoding'] == '16UC1' and record['frame_id'] == 'camera_depth_optical_frame'
        assert record['stamp_ns'] == stamp_ns
        np.testing.assert_array_equal(image_array(record), frame)
    _check_infos(got, rig.depth)
    mismatch = [d for d in got['diagnostics'] if d['level'] == ERROR and '320x240' in d['message']]
    assert mismatch and 'rig file calibrates 640x480' in mismatch[0]['message']
    assert any(d['values'].get('rejected') == '1' for d in got['diagnostics'])
    _check_outage(got, source, n_before=4)


def test_fisheye_driver_publishes_exact_frames_and_survives_unplug(tmp_path):
    from guidance_nodes.nodes.fisheye_driver import FisheyeDriver
    rig = load_rig(paths.default_rig_file())
    before, after = colour_frames(3, seed=4), colour_frames(2, seed=5)
    source = ScriptedSource(before, after, outage_s=OUTAGE_S, fps=15)
    probe = Probe(tmp_path, image_topic=topics.FISHEYE_IMAGE, info_topic=topics.FISHEYE_INFO,
                  node='fisheye_driver', expect_images=5, timeout_s=40)
    _run_node(FisheyeDriver, source, probe)
    got = probe.result()

    assert len(got['images']) == 5
    for record, (stamp_ns, frame) in zip(got['images'], source.emitted):
        assert record['encoding'] == 'bgr8' and record['frame_id'] == 'fisheye_optical_frame'
        assert record['stamp_ns'] == stamp_ns
        np.testing.assert_array_equal(image_array(record), frame)
    _check_infos(got, rig.fisheye)
    _check_outage(got, source, n_before=3)


def test_fisheye_driver_compressed_topic(tmp_path):
    from guidance_nodes.nodes.fisheye_driver import FisheyeDriver
    smooth = np.zeros((960, 1280, 3), np.uint8)
    smooth[..., 0] = np.linspace(0, 255, 1280, dtype=np.uint8)[None, :]
    smooth[..., 2] = np.linspace(0, 255, 960, dtype=np.uint8)[:, None]
    source = ScriptedSource([smooth], [smooth], outage_s=0.3, fps=15)
    probe = Probe(tmp_path, image_topic=topics.FISHEYE_COMPRESSED, info_topic=topics.FISHEYE_INFO,
                  node='fisheye_driver', expect_images=2, timeout_s=40, compressed=True)
    _run_node(FisheyeDriver, source, probe, params=('compressed:=true',))
    got = probe.result()
    assert len(got['images']) == 2
    for record, (stamp_ns, frame) in zip(got['images'], source.emitted):
        assert record['format'] == 'jpeg' and record['stamp_ns'] == stamp_ns
        decoded = compressed_to_bgr(type('Msg', (), {'format': 'jpeg', 'data': record['data']})())
        assert decoded.shape == frame.shape
        assert np.abs(decoded.astype(int) - frame).mean() < 2.0   # jpeg q90 of a smooth picture
    assert {i['stamp_ns'] for i in got['infos']} >= {r['stamp_ns'] for r in got['images']}


def _openni_available() -> bool:
    from guidance_nodes.drivers.openni_source import LIBRARY_NAME, library_dirs
    return any((Path(d) / LIBRARY_NAME).is_file() for d in library_dirs())


def _stop(process: subprocess.Popen) -> str:
    process.send_signal(signal.SIGINT)
    output, _ = process.communicate(timeout=20)
    assert process.returncode == 0, output
    assert 'Traceback' not in output
    return output


@pytest.mark.skipif(not _openni_available(), reason='libOpenNI2.so is not installed')
def test_depth_bridge_streams_real_openni2_frames(tmp_path):
    """
    The entry point on libOpenNI2's software device ('Dummy', 320x240).

    Real library, real frames.
    """
    rig = yaml.safe_load(paths.default_rig_file().read_text())
    rig['depth'].update(width=320, height=240, fx=285.15, fy=285.15, cx=159.5, cy=119.5)
    rig_file = tmp_path / 'rig.yaml'
    rig_file.write_text(yaml.safe_dump(rig))
    probe = Probe(tmp_path, image_topic=topics.DEPTH_IMAGE, info_topic=topics.DEPTH_INFO,
                  node='depth_bridge', expect_images=15, timeout_s=40)
    node = subprocess.Popen([_entry_point('depth_bridge'), '--ros-args', '-p', 'uri:=Dummy', '-p',
                             f'rig_file:={rig_file}'], env=dict(os.environ),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        got = probe.result()
    finally:
        probe.kill()
        output = _stop(node)
    assert 'refused depth mode 320x240' not in output
    images = got['images']
    assert len(images) >= 15
    assert {(i['encoding'], i['width'], i['height']) for i in images} == {('16UC1', 320, 240)}
    assert len({i['data'] for i in images}) >= len(images) - 1          # the device's scene moves
    stamps = [i['stamp_ns'] for i in images]
    assert stamps == sorted(stamps)
    gap_ms = float(np.median(np.diff(stamps))) / 1e6
    assert 20 < gap_ms < 50                                              # the sensor's 30 fps
    _check_infos(got, load_rig(rig_file).depth)


@pytest.mark.skipif(not _openni_available(), reason='libOpenNI2.so is not installed')
def test_depth_bridge_reports_a_device_that_does_not_fit_the_rig(tmp_path):
    """The same 320x240 device against the default 640x480 rig: no images, an ERROR saying why."""
    probe = Probe(tmp_path, image_topic=topics.DEPTH_IMAGE, info_topic=topics.DEPTH_INFO,
                  # until it says why
                  node='depth_bridge', expect_images=0, timeout_s=60, until_rejected=10)
    node = subprocess.Popen([_entry_point('depth_bridge'), '--ros-args', '-p', 'uri:=Dummy'],
                            env=dict(os.environ), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)
    try:
        got = probe.result()
    finally:
        probe.kill()
        output = _stop(node)
    assert got['images'] == []
    errors = [d for d in got['diagnostics'] if d['level'] == ERROR]
    assert (
        errors
        and 'depth frame is 320x240 but the rig file calibrates 640x480' in errors[-1]['message'])
    assert int(errors[-1]['values']['rejected']) >= 10
    assert 'refused depth mode 640x480 @ 30 fps' in output                # logged at start-up


def _entry_point(name: str) -> str:
    script = Path(sys.executable).with_name(name)
    return str(script) if script.exists() else name


@pytest.mark.parametrize('argv, expect', [
    (['depth_bridge'], 'no OpenNI2 device found (is the Xtion plugged in? lsusb should list'),
    (['depth_bridge', '--ros-args', '-p', 'uri:=/nonexistent/walk.oni'],
     'no OpenNI2 recording /nonexistent/walk.oni'),
    (['fisheye_driver', '--ros-args', '-p', 'device:=/dev/video_nonexistent'],
     'no V4L2 device /dev/video_nonexistent (is the camera plugged in?'),
    (['fisheye_driver', '--ros-args', '-p', 'source:=ueye'],
     'uEye camera support needs '
     + ' and '.join(missing_parts()) if missing_parts() else 'no uEye camera found'),
], ids=['openni-no-device', 'openni-no-file', 'v4l2-no-device', 'ueye-no-sdk'])
def test_missing_device_is_one_clear_line_and_exit_1(argv, expect):
    result = subprocess.run([_entry_point(argv[0]), *argv[1:]], env=dict(os.environ),
                            capture_output=True,
                            text=True, timeout=60)
    output = (result.stdout + result.stderr).strip()
    assert result.returncode == 1, output
    assert 'Traceback' not in output
    lines = output.splitlines()
    assert len(lines) == 1, output
    assert expect in lines[0] and argv[0] in lines[0]
