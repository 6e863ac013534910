# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
door_detection.

Fisheye image + /floor/expanded_mask + /floor/plane -> /doors/poses, /doors/markers.

Every expanded mask yields one PoseArray and one MarkerArray stamped by it (empty without
doors). The mask carries the fisheye stamp (its image pairs exactly, else the nearest within
pair_tolerance_s); the plane carries the depth stamp (nearest within pair_tolerance_s). A
mask waits at most input_wait_s for them. The detector's doors go through the DoorTracker
(parameters tracker.*): only confirmed doors are published, each where this capture measured
it, and each marker's id is its track's id (the same while the door is tracked, never reused:
the guidance node announces a door once by it). Markers start with DELETEALL so stale doors vanish.
"""
from __future__ import annotations

import sys
import time

from geometry_msgs.msg import PoseArray
from geometry_msgs.msg import TransformStamped
from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.doors.detector import DoorDetector
from guidance_nodes.doors.detector import REDUCTIONS
from guidance_nodes.doors.options import DoorOptions
from guidance_nodes.doors.tracker import DoorTracker
from guidance_nodes.doors.tracker import TrackerOptions
from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.projection_table import ray_table
from guidance_nodes.plane_message import transform_to_floor_plane
from guidance_nodes.rig import load_rig
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.input_guard import InputGuard
from guidance_nodes.ros_support.parameters import declare_options
from guidance_nodes.ros_support.parameters import declare_parameters
from guidance_nodes.ros_support.parameters import ParamSpec
from guidance_nodes.ros_support.qos import STREAM_QOS
from guidance_nodes.ros_support.qos import WAIT_CHECK_PERIOD_S
from guidance_nodes.ros_support.runner import run_node
from guidance_nodes.ros_support.sensor_inputs import SensorInputs
from guidance_nodes.stamp_pairing import Answer
from guidance_nodes.stamp_pairing import CapturePairing
from guidance_nodes.stamp_pairing import Input
from guidance_nodes.stamp_pairing import seconds_to_ns
from msg_adapters import colour_image_to_bgr
from msg_adapters import image_to_array
from msg_adapters import make_header
from msg_adapters import MessageError
from msg_adapters import poses_to_pose_array
from msg_adapters import stamp_to_ns
from msg_adapters.factories import RCLPY
from msg_adapters.transform import matrix_to_pose
from rclpy.node import Node
from sensor_msgs.msg import CompressedImage
from sensor_msgs.msg import Image
from visualization_msgs.msg import MarkerArray

NODE_PARAMS = (   # the detector's own parameters are DoorOptions (declared by declare_options)
    ParamSpec('rig_file', '',
              'rig.yaml with the fisheye model and extrinsics (empty: config/rig.yaml)'),
    ParamSpec('pair_tolerance_s', 0.04, 'image and plane pair with a mask stamped within this'),
    ParamSpec('input_wait_s', 0.5, 'how long a mask waits for its fisheye image and plane'),
    ParamSpec('image_reduction', 2,
              'compressed fisheye images are decoded reduced by this (1, 2 or 4): '
              'the vertical view does not need the full size'),
    ParamSpec('max_rate_hz', 7.5,
              'look for doors in at most this many captures per second of stamp time (0: all)'),
)


class DoorDetectionNode(Node):
    NODE_NAME = 'door_detection'

    def __init__(self) -> None:
        super().__init__(self.NODE_NAME)
        self.p = p = declare_parameters(self, NODE_PARAMS)
        self.rig = load_rig(p.rig_file or paths.default_rig_file())
        r, f = p.image_reduction, self.rig.fisheye
        self.reduction = r if r in REDUCTIONS and f.width % r == 0 and f.height % r == 0 else 1
        self.detector = DoorDetector(options=declare_options(self, DoorOptions(),
                                                             on_change=self._on_options))
        # Ids from the start time in ms: a restarted node does not reuse the ids its predecessor
        # published (the guidance node announces each id once); they stay within a marker's int32.
        self.tracker = DoorTracker(options=declare_options(self, TrackerOptions(),
                                                           prefix='tracker.',
                                                           on_change=self._on_tracker_options),
                                   first_id=time.time_ns() // 1_000_000 % 1_000_000_000 + 1)
        ray_table(fisheye_model(self.rig.fisheye))   # built now, not on the first capture
        self.health = NodeHealth(self, 'door detection')
        self.guard = InputGuard(self, self.health)
        # The newest ready mask is answered and older ones are skipped, not answered late: when
        # the node falls behind (it yields the cores to the critical path), a door of half a second
        # ago is of no use to the wearer, and catching up would keep it behind. A door does not
        # move between frames 1/15 s apart: half the captures of a 15 Hz camera tell the wearer as
        # much, for half the CPU (max_rate_hz; the critical path needs it at 15 Hz).
        self.pairing: CapturePairing[object] = CapturePairing(
            (Input('image', 10), Input('plane', 30, settle=True)),
            tolerance_ns=seconds_to_ns(p.pair_tolerance_s),
            input_wait_s=p.input_wait_s, needs=_needs, newest_only=True, max_rate_hz=p.max_rate_hz)
        rel = topics.relative
        self.poses_pub = self.create_publisher(PoseArray, rel(topics.DOOR_POSES), STREAM_QOS)
        self.markers_pub = self.create_publisher(MarkerArray, rel(topics.DOOR_MARKERS), STREAM_QOS)
        # reliable and best-effort camera publishers alike
        self.inputs = SensorInputs(self, self.health)
        for msg_type, topic in ((Image, topics.FISHEYE_IMAGE), (CompressedImage,
                                                                topics.FISHEYE_COMPRESSED)):
            self.inputs.subscribe(msg_type, rel(topic), lambda m,
                                  topic=topic: self._on_image(m, topic),
                                  depth=STREAM_QOS.depth)
        self.create_subscription(TransformStamped, rel(topics.FLOOR_PLANE), self._on_plane,
                                 STREAM_QOS)
        self.create_subscription(Image, rel(topics.FLOOR_EXPANDED_MASK), self._on_mask, STREAM_QOS)
        self.create_timer(WAIT_CHECK_PERIOD_S, self._flush)

    def _on_options(self, options: DoorOptions) -> None:
        """
        Apply a validated runtime change of a detector parameter.

        The next capture uses a new detector (callbacks run one at a time, so never during a
        detection).
        """
        self.detector = DoorDetector(options=options)

    def _on_tracker_options(self, options: TrackerOptions) -> None:
        """Apply a validated runtime change of a tracker parameter: the tracks so far are kept."""
        self.tracker.options = options

    def _on_image(self, msg, topic: str) -> None:
        # a duplicate stamp must not replace the capture's image
        if self.guard.stamp_ok(topic, msg):
            # decoded only when its mask comes
            self.pairing.put('image', stamp_to_ns(msg.header.stamp), msg)
        self._flush()

    def _on_plane(self, msg: TransformStamped) -> None:
        try:
            self.pairing.put('plane', stamp_to_ns(msg.header.stamp), transform_to_floor_plane(msg))
        except (MessageError, ValueError) as err:
            self.health.reject(Failure(Reason.BAD_PLANE, str(err)), topic=topics.FLOOR_PLANE)
        self._flush()

    def _on_mask(self, msg: Image) -> None:
        self.health.frame_in()
        try:
            mask = image_to_array(msg)
            if mask.ndim != 2:
                raise MessageError(f'expanded mask must be mono8, got shape {mask.shape}')
        except MessageError as err:
            self.health.reject(Failure(Reason.BAD_FLOOR_MASK, str(err)),
                               topic=topics.FLOOR_EXPANDED_MASK)
            mask = None   # still answer this stamp, with no doors
        self.pairing.add(stamp_to_ns(msg.header.stamp), mask)
        self._flush()

    def _flush(self) -> None:
        """Answer the newest pending mask whose image and plane are in, or whose wait is over."""
        for answer in self.pairing.poll().answers:
            self._answer(answer)
        self.health.set_values(self.pairing.counts())

    def _answer(self, answer: Answer[object]) -> None:
        stamp, mask, image_msg, plane = (
            answer.stamp_ns, answer.capture, answer.get('image'), answer.get('plane'),)
        result = None
        if mask is not None and mask.any() and image_msg is None:
            self.health.reject(Failure(Reason.NO_IMAGE,
                                       f'no fisheye image for the mask of {stamp}'))
        elif mask is not None and mask.any():
            try:
                bgr = colour_image_to_bgr(image_msg, reduction=self.reduction,
                                          expected_size=(self.rig.fisheye.width,
                                                         self.rig.fisheye.height))
                result = self.detector.detect(bgr, mask, plane, self.rig)
            except MessageError as err:
                self.health.reject(Failure(Reason.BAD_IMAGE, str(err)))
            else:
                if result.bad_input:
                    self.health.reject(result.failure if result.failure is not None
                                       else result.reason)
                self.health.set_value('last_result', result.reason
                                      or f'{len(result.doors)} door(s) verified')
                self.health.set_value('detect_ms', f'{result.timings_ms.get("total", 0.0):.1f}')
        tracked = self.tracker.update(stamp, result)
        self.health.set_values(self.tracker.diagnostics())
        doors = [t.door for t in tracked]
        header = make_header(stamp, topics.FOOTPRINT_FRAME)
        poses = poses_to_pose_array([d.pose_matrix() for d in doors], header)
        self.poses_pub.publish(poses)
        self.markers_pub.publish(door_markers(doors, header, poses=poses.poses,
                                              ids=[t.track_id for t in tracked]))
        self.health.frame_out(time.monotonic() - answer.arrived_s)


def _needs(mask, _matches) -> tuple[str, ...]:
    """
    Tell what a mask waits for.

    A mask with floor waits for its image and its (settled) plane; one without floor for nothing.
    """
    return () if mask is None or not mask.any() else ('image', 'plane')


def door_markers(doors, header, *, types=RCLPY, poses=None, ids=None):
    """
    MarkerArray.

    DELETEALL, then one CUBE per door (pose at floor level, as the ground truth); `poses` are the
    doors' Pose messages when already made (those of the PoseArray), `ids` the doors' track ids
    (default: their index).
    """
    markers = [types.new('visualization_msgs/msg/Marker', header=header, ns='doors', id=0,
                         action=3)]
    for i, d in enumerate(doors):
        markers.append(types.new(
            'visualization_msgs/msg/Marker', header=header, ns='doors',
            id=i if ids is None else int(ids[i]), type=1,
            action=0,
            pose=poses[i] if poses is not None else matrix_to_pose(d.pose_matrix(), types=types),
            scale=types.new('geometry_msgs/msg/Vector3', x=d.thickness_m, y=d.width_m,
                            z=d.height_m),
            color=types.new('std_msgs/msg/ColorRGBA', r=0.1, g=0.9, b=0.2, a=0.6)))
    return types.new('visualization_msgs/msg/MarkerArray', markers=markers)


def main(args=None) -> int:
    return run_node(DoorDetectionNode, args)


if __name__ == '__main__':
    sys.exit(main())
