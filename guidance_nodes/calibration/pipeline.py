# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The calibration from captures to extrinsics: lines per capture, matching rounds, the solver.

    lines, floor = extract_capture(frames, rig, prior)           # per capture
    result = calibrate_extrinsics([lines, ...], rig.R, rig.t)      # CalibrationResult | Failure

The first round matches through the starting extrinsics with a wide gate; each further round
matches again through the solver's last answer with a narrow gate and solves again.
"""
from __future__ import annotations

from dataclasses import dataclass
from dataclasses import replace
import time

from guidance_nodes.calibration.captures import Frames
from guidance_nodes.calibration.depth_lines import depth_lines
from guidance_nodes.calibration.depth_lines import DepthLineOptions
from guidance_nodes.calibration.fisheye_lines import fisheye_lines
from guidance_nodes.calibration.fisheye_lines import FisheyeLineOptions
from guidance_nodes.calibration.matching import CaptureLines
from guidance_nodes.calibration.matching import match_lines
from guidance_nodes.calibration.matching import Matches
from guidance_nodes.calibration.matching import MatchOptions
from guidance_nodes.calibration.mount import capture_floor
from guidance_nodes.calibration.rotations import rotation_angle_deg
from guidance_nodes.calibration.solver import ExtrinsicsSolution
from guidance_nodes.calibration.solver import solve_extrinsics
from guidance_nodes.calibration.solver import SolverOptions
from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from guidance_nodes.floor_plane import MountPrior
from guidance_nodes.geometry.camera_models import depth_model
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.options import group
from guidance_nodes.options import option
from guidance_nodes.rig import Rig
import numpy as np


@dataclass(frozen=True)
class CalibrationOptions:
    """guidance-calibrate: line extraction, matching rounds and the solver."""

    depth: DepthLineOptions = group(DepthLineOptions)
    fisheye: FisheyeLineOptions = group(FisheyeLineOptions)
    matching: MatchOptions = group(MatchOptions)
    solver: SolverOptions = group(SolverOptions)
    narrow_gate_deg: float = option(1.5, 'gate of the matching rounds after the first', low=0.05,
                                    high=45.0)
    rounds: int = option(2, 'matching rounds after the first (wide) one', low=0, high=20)
    max_shift_m: float = option(
        0.2, 'an answer whose translation moved more than this from the start is '
        'refused (the matching locked onto wrong lines: start closer)', low=0.01, high=10.0)
    max_turn_deg: float = option(25.0, 'and one whose rotation turned more than this', low=0.1,
                                 high=180.0)


@dataclass(frozen=True)
class CalibrationResult:
    solution: ExtrinsicsSolution
    matches: Matches              # the last round's candidates (solution.inliers index them)
    solve_s: float                # matching and solving, all rounds (seconds)
    rounds: int                   # matching rounds whose solution was kept


def extract_capture(
    frames: Frames, rig: Rig, prior: MountPrior, options: CalibrationOptions = CalibrationOptions()
) -> tuple[CaptureLines, FloorPlane | None]:
    """One capture's depth lines, fisheye great circles and floor plane."""
    lines, _planes = depth_lines(frames.depth_m, depth_model(rig.depth), options=options.depth)
    circles = fisheye_lines(frames.bgr, fisheye_model(rig.fisheye), options=options.fisheye)
    floor = capture_floor(frames.depth_m, depth_model(rig.depth), prior)
    return CaptureLines(frames.stamp_ns, lines, circles), floor


def calibrate_extrinsics(
    captures: list[CaptureLines],
    R0: np.ndarray,
    t0: np.ndarray,
    options: CalibrationOptions = CalibrationOptions(),
) -> CalibrationResult | Failure:
    """Match (wide gate) and solve, then match (narrow gate) and solve again, `rounds` times."""
    start = time.perf_counter()
    R, t = np.asarray(R0, float), np.asarray(t0, float)
    gate = options.matching
    result: CalibrationResult | None = None
    for done in range(1, 2 + options.rounds):
        matches = match_lines(captures, R, t, gate)
        attempt = solve_extrinsics(matches.correspondences, R, t, options=options.solver)
        if isinstance(attempt, Failure):
            if result is None:
                return attempt
            break   # keep the last answer: the narrow gate found too little
        result = CalibrationResult(attempt, matches, 0.0, done)
        R, t = attempt.R, attempt.t
        gate = replace(gate, gate_deg=options.narrow_gate_deg)
    refused = _implausible(result.solution, R0, t0, options)
    return refused if refused is not None else replace(result, solve_s=time.perf_counter() - start)


def _implausible(solution: ExtrinsicsSolution, R0: np.ndarray, t0: np.ndarray,
                 options: CalibrationOptions) -> Failure | None:
    """
    Return a Failure when the answer is too far from the start to be this rig's.

    Such an answer comes from wrong matches agreeing.
    """
    shift_m = float(np.linalg.norm(solution.t - np.asarray(t0, float)))
    turn_deg = rotation_angle_deg(solution.R, np.asarray(R0, float))
    if shift_m <= options.max_shift_m and turn_deg <= options.max_turn_deg:
        return None
    return Failure(
        Reason.IMPLAUSIBLE_EXTRINSICS,
        f'{solution.n_inliers} lines agree on extrinsics {shift_m * 1e3:.0f} mm and {turn_deg:.1f}'
        f' deg from the start, more than {options.max_shift_m * 1e3:.0f} mm or'
        f' {options.max_turn_deg:g} deg: the start is too far off for the matching (within about'
        f' {options.matching.gate_deg:g} deg and 10 cm works); give a closer starting rig with'
        ' --from')
