# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
floor_expansion.

Fisheye image + /floor/plane + /floor/depth_mask (+ /obstacles/points, /floor/drops) ->
/floor/expanded_mask.

Every fisheye frame (raw or compressed, whichever arrives) yields one mask stamped by it, all
zero without a plane or without a usable picture (image_check: flat, saturated, noise, decode
garbage; said on /diagnostics). Its superpixels are computed as soon as it arrives, while
floor_plane is still working on the capture's depth frame. The depth outputs pair by stamp
(CapturePairing): exact, else the nearest within pair_tolerance_s once no closer one can come; a
frame waits at most input_wait_s for them. Frames with a bad stamp are refused (stamp_check).

Fed faster than it works (a flood), the node keeps up by dropping the oldest frames: at most
max_queued_frames wait for each worker and max_pending_frames for their depth outputs; drops are
counted on /diagnostics (dropped_overload), so latency and memory stay bounded. Before that, like
floor_plane, it takes at most max_rate_hz frames per second of stamp time (skipped_over_rate).
/floor/drops (internal, floor_plane's drop edge) is waited for while something publishes it:
nothing past a drop edge is grown.
"""
from __future__ import annotations

from concurrent.futures import CancelledError
from concurrent.futures import Future
from dataclasses import dataclass
import sys
import time

from geometry_msgs.msg import TransformStamped
from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.drop_message import scan_to_drops
from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from guidance_nodes.flood_throttle import FloodThrottle
from guidance_nodes.floor_expansion.expander import ExpansionResult
from guidance_nodes.floor_expansion.expander import FloorExpander
from guidance_nodes.floor_expansion.expansion_options import ExpansionOptions
from guidance_nodes.floor_expansion.superpixels import Superpixels
from guidance_nodes.image_check import UnusableImage
from guidance_nodes.plane_message import transform_to_floor_plane
from guidance_nodes.rig import load_rig
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.input_guard import InputGuard
from guidance_nodes.ros_support.parameters import CAPTURE_MAX_RATE
from guidance_nodes.ros_support.parameters import declare_options
from guidance_nodes.ros_support.parameters import declare_parameters
from guidance_nodes.ros_support.parameters import ParamSpec
from guidance_nodes.ros_support.qos import CAPTURE_CACHE_FRAMES
from guidance_nodes.ros_support.qos import CAPTURE_QOS
from guidance_nodes.ros_support.qos import STREAM_QOS
from guidance_nodes.ros_support.qos import WAIT_CHECK_PERIOD_S
from guidance_nodes.ros_support.runner import run_node
from guidance_nodes.ros_support.sensor_inputs import SensorInputs
from guidance_nodes.stamp_pairing import Answer
from guidance_nodes.stamp_pairing import CapturePairing
from guidance_nodes.stamp_pairing import Input
from guidance_nodes.stamp_pairing import seconds_to_ns
from guidance_nodes.work_queue import DropOldestWorker
from msg_adapters import array_to_image
from msg_adapters import cloud_to_points
from msg_adapters import colour_image_to_bgr
from msg_adapters import image_to_array
from msg_adapters import make_header
from msg_adapters import MessageError
from msg_adapters import stamp_to_ns
import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import CompressedImage
from sensor_msgs.msg import Image
from sensor_msgs.msg import LaserScan
from sensor_msgs.msg import PointCloud2

# The node's own parameters; the expander's options are declared from ExpansionOptions
# (declare_options).
PARAMS = (
    ParamSpec('rig_file', '',
              'rig.yaml with the fisheye model and extrinsics (empty: config/rig.yaml)'),
    ParamSpec('pair_tolerance_s', 0.04,
              'depth outputs pair with a fisheye frame stamped within this'),
    ParamSpec('input_wait_s', 0.5, 'how long a fisheye frame waits for its depth outputs'),
    CAPTURE_MAX_RATE,
    ParamSpec('max_queued_frames', 2,
              'frames waiting for each worker at most; beyond, the oldest is dropped',
              read_only=True, low=1, high=100),
    ParamSpec('max_pending_frames', 10,
              'frames waiting for their depth outputs at most; beyond, the oldest is '
              'dropped', read_only=True, low=1, high=1000),
)


@dataclass(frozen=True)
class _Frame:
    """A fisheye frame waiting for its depth outputs; its superpixels are being made meanwhile."""

    stamp: int
    arrived: float
    topic: str
    made: Future                   # -> (Superpixels or None, the Failure that says why not)

    def is_bad(self) -> bool:
        """Known to be a bad image (answered at once, with an all-zero mask) or dropped."""
        made = self.made
        return made.done() and (made.cancelled() or made.exception() is not None
                                or made.result()[0] is None)


def _needs(frame: _Frame, matches) -> tuple[str, ...]:
    """
    Tell what a frame waits for.

    Nothing when its image is bad, the mask, and the plane and the obstacle points when the mask
    has floor.
    """
    if frame.is_bad():
        return ()
    mask = matches['mask']
    return ('mask',) if mask is None or not mask[1].any() else ('mask', 'plane', 'obstacles')


class FloorExpansionNode(Node):
    NODE_NAME = 'floor_expansion'

    def __init__(self) -> None:
        super().__init__(self.NODE_NAME)
        self.p = p = declare_parameters(self, PARAMS)
        self.rig = load_rig(p.rig_file or paths.default_rig_file())
        options = declare_options(self, ExpansionOptions(), on_change=self._options_changed)
        self.expander = FloorExpander(self.rig, options=options)
        self.health = NodeHealth(self, 'floor expansion')
        # The depth outputs of one depth frame share its stamp: the mask pairs with the fisheye
        # frame (settled), the plane and the obstacle points at the mask's stamp.
        depth_outputs = (Input('mask', CAPTURE_CACHE_FRAMES, settle=True),
                         Input('plane', CAPTURE_CACHE_FRAMES, via='mask'),
                         Input('obstacles', CAPTURE_CACHE_FRAMES, via='mask'),
                         Input('drops', CAPTURE_CACHE_FRAMES, via='mask'))
        self.pairing: CapturePairing[_Frame] = CapturePairing(
            depth_outputs, tolerance_ns=seconds_to_ns(p.pair_tolerance_s),
            input_wait_s=p.input_wait_s,
            needs=self._needs, max_pending=p.max_pending_frames)
        # A pipeline of two worker threads: one makes each frame's superpixels as it arrives,
        # the other grows and publishes the floor of frames whose depth outputs are in. Decoding,
        # SEEDS and the watershed run in OpenCV without the GIL, so at 15 Hz (~3/4 of a core of
        # work) the next frame's superpixels are made while this one's floor grows, on a second
        # core when one is free; this thread only pairs the inputs. Each worker's queue is
        # bounded (the oldest waiting frame is dropped): a flood must not queue every frame.
        self._superpixel_worker: DropOldestWorker[_Frame] = DropOldestWorker(
            p.max_queued_frames, name='superpixels'
        )
        self._floor_worker: DropOldestWorker[int] = DropOldestWorker(p.max_queued_frames,
                                                                     name='floor')
        self._overflow = 0
        # the same frames as floor_plane's (by stamp)
        self.throttle = FloodThrottle(p.max_rate_hz)
        self._size = (self.rig.fisheye.width, self.rig.fisheye.height)
        self.guard = InputGuard(self, self.health)
        self.guard.watch_camera_info(topics.FISHEYE_INFO, self.rig.fisheye)
        rel = topics.relative
        self.mask_pub = self.create_publisher(Image, rel(topics.FLOOR_EXPANDED_MASK), STREAM_QOS)
        # reliable and best-effort camera publishers alike
        self.inputs = SensorInputs(self, self.health)
        for msg_type, topic in ((Image, topics.FISHEYE_IMAGE), (CompressedImage,
                                                                topics.FISHEYE_COMPRESSED)):
            self.inputs.subscribe(msg_type, rel(topic), lambda m,
                                  topic=topic: self._on_fisheye(m, topic),
                                  depth=CAPTURE_QOS.depth)
        self.create_subscription(TransformStamped, rel(topics.FLOOR_PLANE), self._on_plane,
                                 CAPTURE_QOS)
        self.create_subscription(Image, rel(topics.FLOOR_DEPTH_MASK), self._on_mask, CAPTURE_QOS)
        self.create_subscription(PointCloud2, rel(topics.OBSTACLE_POINTS), self._on_obstacles,
                                 CAPTURE_QOS)
        self.create_subscription(LaserScan, rel(topics.FLOOR_DROPS), self._on_drops, CAPTURE_QOS)
        self.create_timer(WAIT_CHECK_PERIOD_S, self._flush)

    def _options_changed(self, options: ExpansionOptions) -> None:
        """
        Apply a runtime parameter change.

        A new expander, swapped in on the floor worker between two frames.

        A frame whose superpixels the old expander made, answered by the new one, gets an all-zero
        mask (Reason.OPTIONS_CHANGED) when the change was to the superpixels, colours or work
        scale.
        """
        expander = FloorExpander(self.rig, options=options)
        self._floor_worker.submit(-1, self._use_expander, expander, droppable=False)

    def _use_expander(self, expander: FloorExpander) -> None:
        self.expander = expander
        self.get_logger().info('expansion options changed: new expander in use')

    def _on_plane(self, msg: TransformStamped) -> None:
        self._store('plane', msg, topics.FLOOR_PLANE, transform_to_floor_plane)

    def _on_mask(self, msg: Image) -> None:
        self._store('mask', msg, topics.FLOOR_DEPTH_MASK, lambda m: image_to_array(m) > 127)

    def _on_obstacles(self, msg: PointCloud2) -> None:
        self._store('obstacles', msg, topics.OBSTACLE_POINTS, cloud_to_points)

    def _on_drops(self, msg: LaserScan) -> None:
        self._store('drops', msg, topics.FLOOR_DROPS, scan_to_drops)

    def _needs(self, frame: _Frame, matches) -> tuple[str, ...]:
        """
        Return _needs, and the drop edge of a mask with floor.

        The drop edge only while something publishes /floor/drops.
        """
        needed = _needs(frame, matches)
        return (
            needed + ('drops',)
            if 'plane' in needed and self.count_publishers(topics.relative(topics.FLOOR_DROPS))
            else needed)

    def _store(self, name: str, msg, topic: str, decode) -> None:
        try:
            self.pairing.put(name, stamp_to_ns(msg.header.stamp), decode(msg))
        except (MessageError, ValueError) as err:
            self.health.reject(Failure(Reason.BAD_MESSAGE, str(err)), topic=topic)
        self._flush()

    def _on_fisheye(self, msg, topic: str) -> None:
        self.health.frame_in()
        if not self.guard.stamp_ok(topic, msg):   # refused (said on /diagnostics): no answer
            return
        stamp = stamp_to_ns(msg.header.stamp)
        if not self.throttle.admit(stamp):   # a flood: thinned to max_rate_hz by stamps, counted
            self.health.set_value('skipped_over_rate', self.throttle.skipped)
            return
        made = Future()   # the superpixel worker's job sets it; a dropped job cancels it
        frame = _Frame(stamp, time.monotonic(), topic, made)
        job, dropped = self._superpixel_worker.submit(frame, self._superpixels, msg)
        job.add_done_callback(lambda done: _pass_on(done, made))
        for old in dropped:        # the oldest frames waiting for superpixels: not answered
            old.made.cancel()
            self.pairing.discard(old.stamp, old)
        for old in self.pairing.add(stamp, frame):   # too many frames waiting for depth outputs
            old.capture.made.cancel()
            self._overflow += 1
        self._flush()

    def _superpixels(self, msg) -> tuple[Superpixels | None, Failure | None]:
        """On the worker thread (no ROS calls): the frame's superpixels, or None and why not."""
        try:   # full size: decoded at 1/2, indoor4's precision fell 0.982 -> 0.976
            return self.expander.prepare(colour_image_to_bgr(msg, expected_size=self._size)), None
        except UnusableImage as err:   # another size, or no picture (image_check)
            return None, err.failure
        # never decoded: another size by its header, broken data
        except (MessageError, ValueError) as err:
            return None, Failure(Reason.BAD_IMAGE, str(err))

    def _flush(self) -> None:
        """
        Hand pending frames to the floor worker.

        Every pending frame whose depth outputs are in, or whose wait is over.
        """
        for answer in self.pairing.poll().answers:
            self._floor_worker.submit(answer.stamp_ns, self._answer, answer)
        self.health.set_values(self.pairing.counts())
        self.health.set_value('dropped_overload', self._superpixel_worker.dropped
                              + self._floor_worker.dropped
                              + self._overflow)

    def _answer(self, answer: Answer[_Frame]) -> None:
        """
        On the floor worker: the frame's expanded mask, published (all zero for a bad image).

        The depth half of the work is done first, while the superpixel worker may still be on
        this frame: in lockstep the depth outputs come before the superpixels are made.
        """
        frame, depth_mask = answer.capture, answer.get('mask')
        # a mask without floor needs no plane
        has_floor = depth_mask is not None and depth_mask.any()
        plane, obstacle_points = (answer.get('plane'),
                                  answer.get('obstacles')) if has_floor else (None, None)
        drops = answer.get('drops') if has_floor else None
        try:
            evidence = self.expander.depth_evidence(plane, depth_mask,
                                                    obstacle_points=obstacle_points, drops=drops)
            try:
                prepared, problem = frame.made.result()   # waits for the superpixel worker
            except CancelledError:   # dropped while waiting for the superpixel worker (a flood)
                return
            if problem is not None:
                self.health.reject(problem, topic=frame.topic)
            result = None if prepared is None else self.expander.expand_from(prepared, evidence)
            self._publish(frame.stamp, result, frame.arrived)
        # a worker's error would otherwise vanish in its Future: say it, answer
        except Exception as err:
            self.get_logger().error(
                f'floor expansion failed for {frame.stamp}: {type(err).__name__}: {err}'
            )
            self.health.reject(Failure(Reason.INTERNAL,
                                       f'floor expansion failed: {type(err).__name__}: {err}'))
            self._publish(frame.stamp, None, frame.arrived)

    def _publish(self, stamp: int, result: ExpansionResult | None, arrived: float) -> None:
        """Publish the mask of result (all zero without one), and its figures on /diagnostics."""
        mask = np.zeros((self.rig.fisheye.height, self.rig.fisheye.width),
                        bool) if result is None else result.mask
        if result is not None:
            self.health.set_value('last_result', result.reason or 'floor expanded')
            self.health.set_value('a1_m2', f'{result.a1_m2:.2f}')
            self.health.set_value('a2_m2', f'{result.a2_m2:.2f}')
            self.health.set_value('area_ratio', f'{result.area_ratio:.1f}')
        header = make_header(stamp, self.rig.fisheye.frame_id)
        self.mask_pub.publish(array_to_image(mask.view(np.uint8) * np.uint8(255), 'mono8', header))
        self.health.frame_out(time.monotonic() - arrived)

    def destroy_node(self) -> None:
        for worker in (self._superpixel_worker, self._floor_worker):
            worker.shutdown(wait=True)
        super().destroy_node()


def _pass_on(job: Future, made: Future) -> None:
    """Pass the superpixel job's outcome into the frame's own future (a drop may cancel it)."""
    if job.cancelled():
        made.cancel()
    elif made.set_running_or_notify_cancel():
        error = job.exception()
        if error is None:
            made.set_result(job.result())
        else:
            made.set_exception(error)


def main(args=None) -> int:
    return run_node(FloorExpansionNode, args)


if __name__ == '__main__':
    sys.exit(main())
