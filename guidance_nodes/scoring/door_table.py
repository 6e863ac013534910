# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The paper's Table III for one case.

The detector's time and Hd, Dd per hypothesis kind, from running it offline on the case's captures
(what the door_detection node is given).

    table = recorded_door_table(input_bag, recording)   # the floor the graph made in that replay
    table.kinds['two-line'].hd, table.kinds['two-line'].dd, table.detect_ms

Hd = true doors matched by a hypothesis of that kind / true doors in view; Dd = of those, the
ones a verified door of that kind also matches (scoring.doors.score_frame). A hypothesis is an
on-wall candidate of DoorResult.candidates; its kind is Door.hypothesis. Found / in view, false
doors and the confirmation delay are the whole graph's (scoring.case on the recording): the
detector alone knows nothing of the tracker.
"""
from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field
from pathlib import Path
import statistics
import time
from typing import Sequence

from guidance_nodes.doors.detector import DoorDetector
from guidance_nodes.doors.detector import DoorResult
from guidance_nodes.doors.detector import ONE_LINE
from guidance_nodes.doors.detector import TWO_LINE
from guidance_nodes.doors.options import DoorOptions
from guidance_nodes.rig import Rig
from guidance_nodes.scoring.door_captures import bag_rig
from guidance_nodes.scoring.door_captures import Capture
from guidance_nodes.scoring.door_captures import read_captures
from guidance_nodes.scoring.doors import DoorScore
from guidance_nodes.scoring.doors import FrameDoorScore
from guidance_nodes.scoring.doors import score_frame
from guidance_nodes.scoring.doors import total
import numpy as np

HYPOTHESIS_KINDS = (TWO_LINE, ONE_LINE)   # the paper's Table III columns ('two-line', 'one-line')
NODE_IMAGE_REDUCTION = 2                      # door_detection's image_reduction default


@dataclass
class DoorTable:
    """One case: captures, the detector's median CPU ms per capture looked at, scores per kind."""

    captures: int
    detect_ms: float
    kinds: dict[str, DoorScore] = field(default_factory=dict)
    frames: list[dict[str, FrameDoorScore]] = field(default_factory=list)   # per capture, per kind


def kind_scores(truth: Sequence[np.ndarray], result: DoorResult
                | None) -> dict[str, FrameDoorScore]:
    """One capture's hypotheses and verified doors scored per hypothesis kind."""
    out = {}
    for kind in HYPOTHESIS_KINDS:
        hypotheses = [d.pose_matrix() for d in (result.candidates if result
                                                else []) if d.hypothesis == kind]
        verified = [d.pose_matrix() for d in (result.doors if result
                                              else []) if d.hypothesis == kind]
        out[kind] = score_frame(truth, hypotheses, verified)
    return out


def detect_capture(detector: DoorDetector, capture: Capture, rig: Rig, *,
                   reduction: int = NODE_IMAGE_REDUCTION) -> DoorResult | None:
    """
    Run the detector on one capture as the node runs it.

    None when the mask has no floor (not looked at).
    """
    from geometry_msgs.msg import TransformStamped
    from guidance_nodes.plane_message import transform_to_floor_plane
    from msg_adapters import colour_image_to_bgr
    from msg_adapters import image_to_array
    from rclpy.serialization import deserialize_message
    from sensor_msgs.msg import Image
    mask = image_to_array(deserialize_message(capture.mask, Image))
    if not mask.any():
        return None
    plane = (
        transform_to_floor_plane(deserialize_message(capture.plane, TransformStamped))
        if capture.plane else None)
    bgr = colour_image_to_bgr(deserialize_message(*capture.image), reduction=reduction)
    return detector.detect(bgr, mask, plane, rig)


def door_table(captures: Sequence[Capture], rig: Rig, *,
               options: DoorOptions = DoorOptions()) -> DoorTable:
    """Table III of these captures: the detector run on each, scored per hypothesis kind."""
    detector = DoorDetector(options=options)
    cpu_ms, frames = [], []
    for capture in captures:
        c0 = time.process_time()
        result = detect_capture(detector, capture, rig)
        if result is not None:
            cpu_ms.append((time.process_time() - c0) * 1e3)
        frames.append(kind_scores(capture.truth, result))
    return DoorTable(captures=len(captures), detect_ms=statistics.median(cpu_ms) if cpu_ms
                     else float('nan'),
                     kinds={k: total(f[k] for f in frames) for k in HYPOTHESIS_KINDS},
                     frames=frames)


def recorded_door_table(input_bag: Path, recording: Path, *,
                        options: DoorOptions = DoorOptions()) -> DoorTable:
    """Table III of a case on the floor the whole graph made in a recorded replay."""
    rig = (
        bag_rig(Path(recording)) if (Path(recording) / 'rig.yaml').is_file()
        else bag_rig(Path(input_bag)))
    return door_table(read_captures(Path(input_bag), rig, floor='recorded',
                                    recording=Path(recording)), rig,
                      options=options)
