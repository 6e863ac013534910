"""floor_expansion: fisheye image + /floor/plane + /floor/depth_mask (+ /obstacles/points) -> /floor/expanded_mask.

Every fisheye frame (raw or compressed, whichever arrives) yields one mask stamped by it, all
zero without a plane. Its superpixels are computed as soon as it arrives, while floor_plane is
still working on the capture's depth frame. The depth outputs pair by stamp: exact, else the
nearest within pair_tolerance_s once a later depth frame shows no closer one will come; a frame
waits at most input_wait_s for them.
"""
from __future__ import annotations

import sys
import time
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np
from geometry_msgs.msg import TransformStamped
from rclpy.node import Node
from sensor_msgs.msg import CompressedImage, Image, PointCloud2

from guidance_nodes import paths, topics
from guidance_nodes.floor_expansion import ExpansionOptions, ExpansionResult, FloorExpander, Superpixels
from guidance_nodes.rig import load_rig
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.parameters import ParamSpec, declare_parameters
from guidance_nodes.ros_support.qos import CAPTURE_CACHE_FRAMES, CAPTURE_QOS, STREAM_QOS, WAIT_CHECK_PERIOD_S
from guidance_nodes.ros_support.runner import run_node
from guidance_nodes.stamp_pairing import Answer, CapturePairing, Input, seconds_to_ns
from msg_adapters import (MessageError, array_to_image, cloud_to_points, colour_image_to_bgr,
                          image_to_array, make_header, stamp_to_ns)
from guidance_nodes.plane_message import transform_to_floor_plane

DEFAULTS = ExpansionOptions()
PARAMS = (
    ParamSpec('rig_file', '', 'rig.yaml with the fisheye model and extrinsics (empty: config/rig.yaml)'),
    ParamSpec('pair_tolerance_s', 0.04, 'depth outputs pair with a fisheye frame stamped within this'),
    ParamSpec('input_wait_s', 0.5, 'how long a fisheye frame waits for its depth outputs'),
    ParamSpec('work_scale', DEFAULTS.work_scale, 'process the fisheye image at 1/work_scale'),
    ParamSpec('superpixels', DEFAULTS.superpixels, 'SEEDS superpixels asked for'),
    ParamSpec('seeds_iterations', DEFAULTS.seeds_iterations, 'SEEDS iterations per frame'),
    ParamSpec('similarity_min', DEFAULTS.similarity_min, 'Bhattacharyya coefficient to a seed histogram to join'),
    ParamSpec('adaptive_slack', DEFAULTS.adaptive_slack, 'or as alike as seed superpixels are, less this'),
    ParamSpec('neighbour_similarity_min', DEFAULTS.neighbour_similarity_min, 'or this close to the floor neighbour'),
    ParamSpec('value_ratio', DEFAULTS.value_ratio, 'brightness within the seed range widened by this factor'),
    ParamSpec('achromatic_value_bins', DEFAULTS.achromatic_value_bins, 'brightness bins for greyish pixels (0: H-S only)'),
    ParamSpec('achromatic_tint_bins', DEFAULTS.achromatic_tint_bins, 'coarse hues kept by greyish pixels (0: off)'),
    ParamSpec('achromatic_tint_saturation_min', DEFAULTS.achromatic_tint_saturation_min,
              'saturation (0..255) a greyish pixel needs to keep its tint'),
    ParamSpec('bin_smoothing', DEFAULTS.bin_smoothing, "share of a histogram bin's count spread to each neighbour"),
    ParamSpec('neighbour_value_ratio', DEFAULTS.neighbour_value_ratio, 'or brightness this close to the floor neighbour'),
    ParamSpec('watershed', DEFAULTS.watershed, 'where colour is ambiguous, let a watershed find the floor edge'),
    ParamSpec('watershed_contrast', DEFAULTS.watershed_contrast, 'ambiguous below this seed-vs-above-horizon contrast'),
    ParamSpec('horizon_margin_deg', DEFAULTS.horizon_margin_deg, 'floor rays point at least this far below the horizon'),
    ParamSpec('obstacle_dilate_px', DEFAULTS.obstacle_dilate_px, 'grow the floor removed under obstacles (working px)'),
    ParamSpec('body_radius_m', DEFAULTS.body_radius_m, "the wearer's body behind the rig, a cylinder (0: off)"),
    ParamSpec('body_offset_m', DEFAULTS.body_offset_m, "its axis this far behind the camera's foot point"),
    ParamSpec('max_area_distance_m', DEFAULTS.max_area_distance_m, 'floor further than this is not counted in A1/A2'),
    ParamSpec('obstacle_min_height_m', DEFAULTS.obstacle_min_height_m, 'obstacle points lower than this are ignored'),
    ParamSpec('watershed_near_m', DEFAULTS.watershed_near_m, 'the watershed also starts from grown floor this near'),
    ParamSpec('watershed_far_contrast', DEFAULTS.watershed_far_contrast,
              '... and from grown floor far ahead this unlike what lies above the horizon (-1: off)'),
    ParamSpec('watershed_far_max_m', DEFAULTS.watershed_far_max_m, '... up to this far (m)'),
    ParamSpec('border_band_px', DEFAULTS.border_band_px, 'floor-coloured band joined at the floor border (px)'),
    ParamSpec('border_completion', DEFAULTS.border_completion,
              "refused superpixels on the floor's border give their floor-coloured pixels (far ahead)"),
    ParamSpec('border_min_m', DEFAULTS.border_min_m, '... at least this far ahead (m; 0: anywhere)'),
    ParamSpec('border_cone_deg', DEFAULTS.border_cone_deg, "... within this bearing of the camera's view direction"),
    ParamSpec('border_rings', DEFAULTS.border_rings, '... ring after ring of superpixels, at most this many'),
    ParamSpec('shadow_near_m', DEFAULTS.shadow_near_m,
              "the wearer's shadow: enclosed pockets of the floor's chromaticity this near join (m; 0: off)"),
    ParamSpec('shadow_chroma_max', DEFAULTS.shadow_chroma_max, "... their chromaticity this close to the floor's (L1)"),
    ParamSpec('shadow_open_share', DEFAULTS.shadow_open_share, '... at most this share of their border open'),
    ParamSpec('far_pockets', DEFAULTS.far_pockets,
              "a lamp's bright band far ahead: pockets of the floor's chromaticity between floor join"),
    ParamSpec('far_open_share', DEFAULTS.far_open_share, '... at most this share of their border open'),
)


@dataclass(frozen=True)
class _Frame:
    """A fisheye frame waiting for its depth outputs; its superpixels are being made meanwhile."""

    stamp: int
    arrived: float
    made: Future                   # -> (Superpixels or None, why the image is bad)

    def is_bad(self) -> bool:
        """Known to be a bad image (answered at once, with an all-zero mask)."""
        return self.made.done() and (self.made.exception() is not None or self.made.result()[0] is None)


def _needs(frame: _Frame, matches) -> tuple[str, ...]:
    """What a frame waits for: nothing when its image is bad, the mask, and the plane and the
    obstacle points when the mask has floor."""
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
        tuned = {spec.name: getattr(p, spec.name) for spec in PARAMS if hasattr(DEFAULTS, spec.name)}
        options = ExpansionOptions(**tuned)
        self.expander = FloorExpander(self.rig, options=options)
        self.health = NodeHealth(self, 'floor expansion')
        # The depth outputs of one depth frame share its stamp: the mask pairs with the fisheye
        # frame (settled), the plane and the obstacle points at the mask's stamp.
        depth_outputs = (Input('mask', CAPTURE_CACHE_FRAMES, settle=True),
                         Input('plane', CAPTURE_CACHE_FRAMES, via='mask'),
                         Input('obstacles', CAPTURE_CACHE_FRAMES, via='mask'))
        self.pairing: CapturePairing[_Frame] = CapturePairing(
            depth_outputs, tolerance_ns=seconds_to_ns(p.pair_tolerance_s), input_wait_s=p.input_wait_s,
            needs=_needs)
        # A pipeline of two worker threads: one makes each frame's superpixels as it arrives,
        # the other grows and publishes the floor of frames whose depth outputs are in. Decoding,
        # SEEDS and the watershed run in OpenCV without the GIL, so at 15 Hz (~3/4 of a core of
        # work) the next frame's superpixels are made while this one's floor grows, on a second
        # core when one is free; this thread only pairs the inputs.
        self._superpixel_worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix='superpixels')
        self._floor_worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix='floor')
        self.mask_pub = self.create_publisher(Image, topics.FLOOR_EXPANDED_MASK, STREAM_QOS)
        self.create_subscription(Image, topics.FISHEYE_IMAGE, self._on_fisheye, CAPTURE_QOS)
        self.create_subscription(CompressedImage, topics.FISHEYE_COMPRESSED, self._on_fisheye, CAPTURE_QOS)
        self.create_subscription(TransformStamped, topics.FLOOR_PLANE, self._on_plane, CAPTURE_QOS)
        self.create_subscription(Image, topics.FLOOR_DEPTH_MASK, self._on_mask, CAPTURE_QOS)
        self.create_subscription(PointCloud2, topics.OBSTACLE_POINTS, self._on_obstacles, CAPTURE_QOS)
        self.create_timer(WAIT_CHECK_PERIOD_S, self._flush)

    def _on_plane(self, msg: TransformStamped) -> None:
        self._store('plane', msg, '/floor/plane', transform_to_floor_plane)

    def _on_mask(self, msg: Image) -> None:
        self._store('mask', msg, '/floor/depth_mask', lambda m: image_to_array(m) > 127)

    def _on_obstacles(self, msg: PointCloud2) -> None:
        self._store('obstacles', msg, '/obstacles/points', cloud_to_points)

    def _store(self, name: str, msg, topic: str, decode) -> None:
        try:
            self.pairing.put(name, stamp_to_ns(msg.header.stamp), decode(msg))
        except (MessageError, ValueError) as err:
            self.health.reject(f'bad {topic}: {err}')
        self._flush()

    def _on_fisheye(self, msg) -> None:
        self.health.frame_in()
        made = self._superpixel_worker.submit(self._superpixels, msg)
        stamp = stamp_to_ns(msg.header.stamp)
        self.pairing.add(stamp, _Frame(stamp, time.monotonic(), made))
        self._flush()

    def _superpixels(self, msg) -> tuple[Superpixels | None, str]:
        """On the worker thread (no ROS calls): the frame's superpixels, or None and why not."""
        try:   # full size: decoded at 1/2, indoor4's precision fell 0.982 -> 0.976
            return self.expander.prepare(colour_image_to_bgr(msg)), ''
        except (MessageError, ValueError) as err:   # prepare() refuses an image of another size
            return None, str(err)

    def _flush(self) -> None:
        """Hand every pending frame whose depth outputs are in, or whose wait is over, to the floor worker."""
        for answer in self.pairing.poll().answers:
            self._floor_worker.submit(self._answer, answer)
        self.health.set_values(self.pairing.counts())

    def _answer(self, answer: Answer[_Frame]) -> None:
        """On the floor worker: the frame's expanded mask, published (all zero for a bad image).

        The depth half of the work is done first, while the superpixel worker may still be on
        this frame: in lockstep the depth outputs come before the superpixels are made.
        """
        frame, depth_mask = answer.capture, answer.get('mask')
        has_floor = depth_mask is not None and depth_mask.any()   # a mask without floor needs no plane
        plane, obstacle_points = (answer.get('plane'), answer.get('obstacles')) if has_floor else (None, None)
        try:
            evidence = self.expander.depth_evidence(plane, depth_mask, obstacle_points=obstacle_points)
            prepared, problem = frame.made.result()   # waits for the superpixel worker
            if problem:
                self.health.reject(f'bad fisheye image: {problem}')
            result = None if prepared is None else self.expander.expand_from(prepared, evidence)
            self._publish(frame.stamp, result, frame.arrived)
        except Exception as err:   # a worker's error would otherwise vanish in its Future: say it, answer
            self.get_logger().error(f'floor expansion failed for {frame.stamp}: {type(err).__name__}: {err}')
            self.health.reject(f'floor expansion failed: {type(err).__name__}: {err}')
            self._publish(frame.stamp, None, frame.arrived)

    def _publish(self, stamp: int, result: ExpansionResult | None, arrived: float) -> None:
        """The mask of result (all zero without one), and its figures on /diagnostics."""
        mask = np.zeros((self.rig.fisheye.height, self.rig.fisheye.width), bool) if result is None else result.mask
        if result is not None:
            self.health.set_value('last_result', result.reason or 'floor expanded')
            self.health.set_value('a1_m2', f'{result.a1_m2:.2f}')
            self.health.set_value('a2_m2', f'{result.a2_m2:.2f}')
            self.health.set_value('area_ratio', f'{result.area_ratio:.1f}')
        header = make_header(stamp, topics.FISHEYE_FRAME)
        self.mask_pub.publish(array_to_image(mask.view(np.uint8) * np.uint8(255), 'mono8', header))
        self.health.frame_out(time.monotonic() - arrived)

    def destroy_node(self) -> None:
        for worker in (self._superpixel_worker, self._floor_worker):
            worker.shutdown(wait=True, cancel_futures=True)
        super().destroy_node()


def main(args=None) -> int:
    return run_node(FloorExpansionNode, args)


if __name__ == '__main__':
    sys.exit(main())
