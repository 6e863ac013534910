# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
`guidance-launch live`: the drivers and the processing nodes, supervised until Ctrl-C / SIGTERM.

With a record folder, the sensor inputs (record.INPUT_TYPES) are written to a new rosbag2 folder
with the rig's rig.yaml beside them, so the recording can be replayed later.
"""
from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
import threading

from guidance_nodes.launcher.graph import ALL_NODES
from guidance_nodes.launcher.graph import child_specs
from guidance_nodes.launcher.graph import graph_commands
from guidance_nodes.launcher.graph import NodeSpec
from guidance_nodes.launcher.record import BagRecorder
from guidance_nodes.launcher.record import check_new_bag_path
from guidance_nodes.launcher.record import INPUT_TYPES
from guidance_nodes.launcher.supervisor import Supervisor
from guidance_nodes.rig import load_rig
from guidance_nodes.ros_support.transport import ensure_transport_profile


def run_live(*, rig_file: Path, record: Path | None, overrides: tuple[str, ...],
             stop: threading.Event,
             nodes: tuple[NodeSpec, ...] = ALL_NODES, echo_nodes: bool = True, log_dir: Path
             | None = None,
             say: Callable[[str], None] = print, startup_s: float = 10.0) -> dict[str, int] | None:
    """
    Run until `stop` is set; StartupFailure if a node cannot start. Returns recorded counts.

    A node that exits within startup_s of its start cannot start (its imports take a few seconds
    on a loaded machine); one that dies later is restarted with backoff.
    """
    load_rig(rig_file)
    if record is not None:
        check_new_bag_path(record)
    commands = graph_commands(nodes, rig_file=rig_file.resolve(), overrides=overrides)
    supervisor = Supervisor(child_specs(nodes, commands),
                            echo=echo_nodes, log_dir=log_dir, stop_timeout_s=4.5,
                            startup_s=startup_s)
    recording = _InputRecording(record, rig_file) if record is not None else None
    supervisor.start()
    try:
        say(f'started {", ".join(commands)}; Ctrl-C stops')
        while not stop.wait(0.1):
            supervisor.check()
    finally:
        supervisor.stop()
        counts = recording.close() if recording is not None else None
    return counts


class _InputRecording:
    """A BagRecorder of the input topics on an rclpy node of our own, spun in a thread."""

    def __init__(self, path: Path, rig_file: Path):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.signals import SignalHandlerOptions
        self._rclpy = rclpy
        self._context = rclpy.Context()
        ensure_transport_profile()   # the recorder takes every image: large shared-memory segments
        rclpy.init(context=self._context, signal_handler_options=SignalHandlerOptions.NO)
        self._node = rclpy.create_node('guidance_live_recorder', context=self._context)
        self.recorder = BagRecorder(path, INPUT_TYPES, rig_file=rig_file)
        self.recorder.attach(self._node)
        self._executor = SingleThreadedExecutor(context=self._context)
        self._executor.add_node(self._node)
        self._thread = threading.Thread(target=self._executor.spin, name='live-recorder',
                                        daemon=True)
        self._thread.start()

    def close(self) -> dict[str, int]:
        self._executor.shutdown(timeout_sec=2.0)
        counts = self.recorder.close()
        self._node.destroy_node()
        self._rclpy.shutdown(context=self._context)
        self._thread.join(timeout=5.0)   # no thread left in rclpy when the interpreter exits
        return counts
