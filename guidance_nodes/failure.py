# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Why a stage gave no result.

A reason code to branch on and a message for people (pure, no rclpy).

Code decides by `failure.code` (a Reason), never by the text of `failure.message`; the message
carries the figures (`floor candidate covers only 0.08 m^2`) and goes to the log and /diagnostics.
Log throttling and the replay's rejected-input counts group by the code, which stays the same
when the figures change from frame to frame.
"""
from __future__ import annotations

from dataclasses import dataclass
from enum import Enum


class Reason(Enum):
    """What went wrong, by kind. Values are short stable words (they appear on /diagnostics)."""

    # inputs
    BAD_IMAGE = 'bad_image'                   # wrong size, encoding or channels for the rig
    # decodes, but carries no picture (flat, saturated, noise)
    UNUSABLE_IMAGE = 'unusable_image'
    BAD_DEPTH = 'bad_depth'                   # a depth image of the wrong size or encoding
    TOO_LITTLE_DEPTH = 'too_little_depth'     # too few valid returns to find a floor
    BAD_MESSAGE = 'bad_message'               # a malformed message (MessageError)
    # camera_info that does not fit the rig (size, intrinsics, NaN)
    BAD_CAMERA_INFO = 'bad_camera_info'
    STAMP_ZERO = 'stamp_zero'                 # a header stamp of 0: no time at all
    STAMP_NEGATIVE = 'stamp_negative'         # a header stamp before 1970
    STAMP_DUPLICATE = 'stamp_duplicate'       # the stamp of the stream's previous frame again
    STAMP_OUT_OF_ORDER = 'stamp_out_of_order'  # older than the stream's previous frame
    # far ahead of the node's clock (a wrong clock, a bad header)
    STAMP_AHEAD = 'stamp_ahead'
    INPUT_LATE = 'input_late'                 # answered without an input that did not come in time
    # a capture whose fisheye image never came (or was refused)
    NO_IMAGE = 'no_image'
    # floor plane
    NO_FLOOR_PLANE = 'no_floor_plane'         # no plane that is a floor (none found, or refused)
    FLOOR_HELD = 'floor_held'                 # the tracked plane held over a frame without a floor
    # floor expansion
    NO_PLANE = 'no_plane'                     # no floor plane for this capture
    BAD_DEPTH_MASK = 'bad_depth_mask'         # the depth floor mask does not fit the rig
    NO_SEED = 'no_seed'                       # the depth floor seeds nothing in the fisheye
    NO_FLOOR = 'no_floor'                     # no floor in the expanded mask
    # inputs prepared with options changed since (one frame)
    OPTIONS_CHANGED = 'options_changed'
    # doors
    BAD_PLANE = 'bad_plane'                   # a floor plane that is not finite
    BAD_FLOOR_MASK = 'bad_floor_mask'         # the expanded floor mask does not fit the rig
    CAMERA_HEIGHT = 'camera_height'           # the plane puts the camera at an implausible height
    NO_FLOOR_BOUNDARY = 'no_floor_boundary'   # no floor boundary in view
    # extrinsic calibration (guidance-calibrate)
    TOO_FEW_LINES = 'too_few_lines'           # fewer line correspondences than a solution needs
    # the lines leave the rotation or translation undetermined
    DEGENERATE_LINES = 'degenerate_lines'
    # lines agree only far from the start: wrong matches
    IMPLAUSIBLE_EXTRINSICS = 'implausible_extrinsics'
    # anything else a stage refuses
    INTERNAL = 'internal'


@dataclass(frozen=True)
class Failure:
    """A reason code and the message that explains it."""

    code: Reason
    message: str

    def __str__(self) -> str:
        return self.message


__all__ = ['Failure', 'Reason']
