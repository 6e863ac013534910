# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
overlay: fisheye image + expanded mask + plane + doors + sectors -> /guidance/overlay (bgr8).

Inputs are cached by stamp; the picture of a capture is drawn when its /guidance/sectors
(the last stage) and its image are in, with the doors of that stamp if they come within
doors_wait_s of the sectors. The doors are /doors/markers (a MarkerArray stamped by its markers'
headers: DELETEALL, then one CUBE per door, scale = thickness, width, height), each drawn with
its own width and height (OverlayOptions' fixed size for a marker without a usable scale).
The picture is output_scale times the fisheye's size (a JPEG is decoded reduced to it), stamped
by the fisheye image. Parameters: wiring (read-only) and
OverlayOptions (a change applies from the next picture).
"""
from __future__ import annotations

import sys
import time

from geometry_msgs.msg import TransformStamped
from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.overlay import decode_reduction
from guidance_nodes.overlay import DoorBox
from guidance_nodes.overlay import OverlayOptions
from guidance_nodes.overlay import picture_bgr
from guidance_nodes.overlay import picture_size
from guidance_nodes.overlay import render_overlay
from guidance_nodes.plane_message import transform_to_floor_plane
from guidance_nodes.rig import load_rig
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.input_guard import InputGuard
from guidance_nodes.ros_support.parameters import declare_options
from guidance_nodes.ros_support.parameters import declare_parameters
from guidance_nodes.ros_support.parameters import PAIR_TOLERANCE
from guidance_nodes.ros_support.parameters import ParamSpec
from guidance_nodes.ros_support.parameters import RIG_FILE
from guidance_nodes.ros_support.qos import STREAM_QOS
from guidance_nodes.ros_support.qos import WAIT_CHECK_PERIOD_S
from guidance_nodes.ros_support.runner import run_node
from guidance_nodes.ros_support.sensor_inputs import SensorInputs
from guidance_nodes.stamp_pairing import Answer
from guidance_nodes.stamp_pairing import CapturePairing
from guidance_nodes.stamp_pairing import Input
from guidance_nodes.stamp_pairing import seconds_to_ns
from msg_adapters import array_to_image
from msg_adapters import image_to_array
from msg_adapters import make_header
from msg_adapters import marker_array_cubes
from msg_adapters import marker_array_stamp
from msg_adapters import MessageError
from msg_adapters import scan_to_ranges
from msg_adapters import stamp_to_ns
from rclpy.node import Node
from sensor_msgs.msg import CompressedImage
from sensor_msgs.msg import Image
from sensor_msgs.msg import LaserScan
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

PARAMS = (
    RIG_FILE, PAIR_TOLERANCE,
    ParamSpec('doors_wait_s', 0.3,
              'how long a capture waits for its doors before it is drawn without (s)',
              read_only=True, low=0.0, high=10.0),
    ParamSpec('image_wait_s', 2.0,
              'how long sectors wait for their fisheye image before the capture is '
              'dropped (s)', read_only=True, low=0.0, high=60.0),
    ParamSpec('cache_frames', 20, 'captures of each input kept while waiting for their sectors',
              read_only=True, low=1, high=1000),
    ParamSpec('output_scale', 0.5, 'size of the picture relative to the fisheye image',
              read_only=True,
              low=0.01, high=1.0),
    ParamSpec('max_rate_hz', 7.5,
              'draw at most this many pictures per second of stamp time (0: every capture)',
              read_only=True, low=0.0, high=1000.0),
)


class OverlayNode(Node):
    NODE_NAME = 'overlay'

    def __init__(self) -> None:
        super().__init__(self.NODE_NAME)
        self.p = p = declare_parameters(self, PARAMS)
        self.rig = load_rig(p.rig_file or paths.default_rig_file())
        self.model = fisheye_model(self.rig.fisheye)
        self.options = declare_options(self, OverlayOptions(), on_change=self._use)
        self.size = picture_size(self.model.width, self.model.height, p.output_scale)
        self.reduction = decode_reduction(self.model.width, self.model.height, self.size)
        self.health = NodeHealth(self, 'overlay')
        self.guard = InputGuard(self, self.health)
        # A capture is drawn when its sectors (the last stage) and its image are in, with its doors
        # if they come within doors_wait_s; only the newest such, older ones are skipped (a person
        # watching wants the present), at most max_rate_hz pictures per second of stamp time.
        n = p.cache_frames
        inputs = (Input('image', n, wait_s=p.image_wait_s, required=True),
                  Input('doors', n, wait_s=p.doors_wait_s),
                  Input('mask', n), Input('plane', n))
        self.pairing: CapturePairing[LaserScan] = CapturePairing(
            inputs, tolerance_ns=seconds_to_ns(p.pair_tolerance_s), input_wait_s=p.doors_wait_s,
            needs=lambda _sectors, _matches: ('image', 'doors'), newest_only=True,
            max_rate_hz=p.max_rate_hz)
        self.command = ''
        rel = topics.relative
        self.pub = self.create_publisher(Image, rel(topics.GUIDANCE_OVERLAY), STREAM_QOS)
        # reliable and best-effort camera publishers alike
        self.inputs = SensorInputs(self, self.health)
        for msg_type, topic in ((Image, topics.FISHEYE_IMAGE), (CompressedImage,
                                                                topics.FISHEYE_COMPRESSED)):
            self.inputs.subscribe(msg_type, rel(topic), lambda m,
                                  topic=topic: self._on_image(m, topic),
                                  depth=STREAM_QOS.depth)
        sub = self.create_subscription
        sub(Image, rel(topics.FLOOR_EXPANDED_MASK), lambda m: self._keep('mask', m), STREAM_QOS)
        sub(TransformStamped, rel(topics.FLOOR_PLANE), lambda m: self._keep('plane', m),
            STREAM_QOS)
        sub(MarkerArray, rel(topics.DOOR_MARKERS), self._on_doors, STREAM_QOS)
        sub(LaserScan, rel(topics.GUIDANCE_SECTORS), self._on_sectors, STREAM_QOS)
        sub(String, rel(topics.GUIDANCE_COMMAND), lambda m: setattr(self, 'command', m.data),
            STREAM_QOS)
        self.create_timer(WAIT_CHECK_PERIOD_S, self._flush)

    def _use(self, options: OverlayOptions) -> None:
        self.options = options

    def _keep(self, name: str, msg) -> None:
        """Cache the raw message (decoded only if drawn)."""
        self.pairing.put(name, stamp_to_ns(msg.header.stamp), msg)

    def _on_image(self, msg, topic: str) -> None:
        # a duplicate stamp must not replace the capture's image
        if self.guard.stamp_ok(topic, msg):
            self._keep('image', msg)
        self._flush()

    def _on_doors(self, msg: MarkerArray) -> None:
        """Cache the raw doors by their markers' stamp (one without markers has none)."""
        try:
            stamp = marker_array_stamp(msg)
        except MessageError as err:
            self.health.reject(Failure(Reason.BAD_MESSAGE, str(err)), topic=topics.DOOR_MARKERS)
            return
        self.pairing.put('doors', stamp, msg)
        self._flush()

    def _on_sectors(self, msg: LaserScan) -> None:
        self.health.frame_in()
        self.pairing.add(stamp_to_ns(msg.header.stamp), msg)
        self._flush()

    def _flush(self) -> None:
        """Draw the newest waiting capture whose image is in and whose doors are in or overdue."""
        poll = self.pairing.poll()
        for dropped in poll.dropped:
            self.health.reject(Failure(Reason.NO_IMAGE,
                                       f'no fisheye image came for capture {dropped.stamp_ns}; '
                                       'not drawn'))
        for answer in poll.answers:
            self._draw(answer)
        self.health.set_values(self.pairing.counts())

    def _take(self, answer: Answer[LaserScan], name: str, decode, default):
        """Decode the input message paired with the capture; default when none or malformed."""
        msg = answer.get(name)
        return default if msg is None else self._take_msg(msg, decode, default)

    def _take_msg(self, msg, decode, default=None):
        try:
            return decode(msg)
        except (MessageError, ValueError) as err:
            self.health.reject(Failure(Reason.BAD_MESSAGE,
                                       f'drawing without a malformed {type(msg).__name__}: {err}'))
            return default

    def _draw(self, answer: Answer[LaserScan]) -> None:
        """
        Draw the picture of one capture.

        Whatever goes wrong is said and the node goes on (a side branch).
        """
        try:
            self._draw_picture(answer)
        except MessageError as err:
            self.health.reject(Failure(Reason.BAD_IMAGE,
                                       f'fisheye image of capture {answer.stamp_ns}: {err}'))
        except Exception as err:   # noqa: BLE001 - an overlay that dies on one frame helps nobody
            self.health.reject(Failure(Reason.INTERNAL,
                                       f'drawing capture {answer.stamp_ns} failed: '
                                       f'{type(err).__name__}: {err}'))

    def _draw_picture(self, answer: Answer[LaserScan]) -> None:
        started = time.monotonic()
        image_stamp, image = answer.matches['image']
        bgr = picture_bgr(image, self.size, self.reduction,
                          full_size=(self.model.width, self.model.height))
        picture = render_overlay(
            bgr, self.model, self.rig.T_fisheye_depth,
            floor_mask=self._take(answer, 'mask', image_to_array, None),
            plane=self._take(answer, 'plane', transform_to_floor_plane, None),
            sector_distances_m=self._take_msg(answer.capture, scan_to_ranges),
            command=self.command,
            doors=self._take(answer, 'doors', door_boxes, []),
            options=self.options)
        self.pub.publish(array_to_image(picture, 'bgr8', make_header(image_stamp,
                                                                     self.rig.fisheye.frame_id)))
        self.health.frame_out(time.monotonic() - started)


def door_boxes(msg: MarkerArray) -> list[DoorBox]:
    """(pose 4x4, width_m, height_m) of each door (CUBE) of a /doors/markers MarkerArray."""
    return [(cube.pose, cube.scale[1], cube.scale[2]) for cube in marker_array_cubes(msg)[1]]


def main(args=None) -> int:
    return run_node(OverlayNode, args)


if __name__ == '__main__':
    sys.exit(main())
