#!/usr/bin/env python3
# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Benchmark and score guidance-calibrate on the bundled calibration bag or another simulated one.

usage: bench_calibration.py [--bag DIR] [--starts N] [--runs N] [--replay OUT_DIR]
       bench_calibration.py --synthetic [--seeds N]

Extracts the lines of every capture once (median ms per capture), then solves from the bag's own
rig.yaml and from --starts more starting rigs 5 deg and 5 cm off the rendered extrinsics (random
axes and directions), printing each start's error and the recovered error against the extrinsics
the simulator rendered with (metadata.yaml), and the solver's time (median of --runs). --replay
replays the bag in lockstep with the rendered, the starting and the recovered rig (OUT_DIR must
not exist) and prints the floor scores (P, R) and sector agreement of each. --synthetic solves
known-answer correspondences instead (30 random lines 1-3 m away, fisheye normals fitted to pixels
with Gaussian noise, starts 5 deg and 5 cm off; also with a third of the matches wrong), with the
paper's two steps alone and with the joint refinement, and prints median and worst errors.
"""
from __future__ import annotations

import one_blas_thread  # noqa: F401  (first: before numpy loads)

import argparse  # noqa: I100  (after one_blas_thread, which must come before numpy)
from pathlib import Path
import statistics
import sys
import time

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from guidance_nodes import paths   # noqa: E402
from guidance_nodes.calibration.captures import capture_count, paired_frames   # noqa: E402
from guidance_nodes.calibration.correspondences import LineCorrespondences   # noqa: E402
from guidance_nodes.calibration.mount import floor_prior   # noqa: E402
from guidance_nodes.calibration.pipeline import calibrate_extrinsics, extract_capture  # noqa: E402
from guidance_nodes.calibration.rotations import exp_so3, rotation_angle_deg   # noqa: E402
from guidance_nodes.calibration.solver import solve_extrinsics, SolverOptions   # noqa: E402
from guidance_nodes.calibration.synthetic import start_off, synthetic_correspondences  # noqa: E402
from guidance_nodes.failure import Failure   # noqa: E402
from guidance_nodes.geometry.camera_models import fisheye_model   # noqa: E402
from guidance_nodes.rig import load_rig, save_rig, with_extrinsics   # noqa: E402
from guidance_nodes.sim.bag_writer import rendered_extrinsics   # noqa: E402
import numpy as np  # noqa: E402  (sorted after the checkout's packages, below sys.path.insert)


def _errors(R, t, R_true, t_true) -> str:
    return f'{rotation_angle_deg(R, R_true):.3f} deg, {np.linalg.norm(t - t_true) * 1e3:.1f} mm'


def _with_wrong_matches(corr: LineCorrespondences,
                        rng: np.random.Generator) -> LineCorrespondences:
    """Return the correspondences with a third of the normals given to other lines."""
    wrong = rng.choice(len(corr), len(corr) // 3, replace=False)
    normals = corr.normals.copy()
    normals[wrong] = np.roll(normals[wrong], 1, axis=0)
    return LineCorrespondences.of(corr.points, corr.directions, normals, None, corr.rotation_sigma,
                                  corr.translation_sigma)


def synthetic(seeds: int) -> None:
    """
    Print the errors on known-answer correspondences per pixel noise.

    The paper's two steps alone and with the joint step.
    """
    model = fisheye_model(load_rig(paths.default_rig_file()).fisheye)
    R_true, t_true = exp_so3(np.radians([1.5, -2.0, 0.8])), np.array([0.012, -0.058, 0.015])
    for noise_px in (0.25, 0.5, 1.0):
        for wrong in (False, True):
            for joint in (False, True):
                rot, trans, times = [], [], []
                for seed in range(seeds):
                    rng = np.random.default_rng(seed)
                    corr = synthetic_correspondences(rng, 30, model, R_true, t_true,
                                                     noise_px=noise_px)
                    corr = _with_wrong_matches(corr, rng) if wrong else corr
                    R0, t0 = start_off(R_true, t_true, rng)
                    t_start = time.perf_counter()
                    s = solve_extrinsics(corr, R0, t0, options=SolverOptions(joint=joint))
                    times.append(time.perf_counter() - t_start)
                    rot.append(rotation_angle_deg(s.R, R_true))
                    trans.append(np.linalg.norm(s.t - t_true) * 1e3)
                print(
                    f'noise {noise_px:.2f} px, {"a third wrong" if wrong else "all right  "},'
                    f' {"joint    " if joint else "two steps"}: rotation median'
                    f' {np.median(rot):.3f} worst {max(rot):.3f} deg, translation median'
                    f' {np.median(trans):.1f} worst {max(trans):.1f} mm ({seeds} sets, solver'
                    f' {np.median(times) * 1e3:.0f} ms)')


def _replay(bag: Path, rigs: dict[str, object], out: Path) -> None:
    from guidance_nodes.scoring.case import evaluate_case
    from guidance_nodes.launcher.replay import ReplayJob, ReplayOptions, run_replay
    out.mkdir(parents=True)
    for name, rig in rigs.items():
        rig_file = save_rig(rig, out / f'{name}.yaml')
        options = ReplayOptions(lockstep=True, rig=rig_file, overrides=('speech.enabled:=false',),
                                log_dir=out / f'logs_{name}', progress=False,
                                answer_timeout_s=10.0)
        record = out / f'recorded_{name}'
        run_replay([ReplayJob(bag, record)], options)
        ev = evaluate_case(bag, record, rig_file=rig_file)
        floor = ev.floor
        print(f'replay with the {name} rig: floor P {floor.precision:.4f} R {floor.recall:.4f}, '
              f'sectors {ev.sector_matches}/{ev.sector_total}, false doors {ev.false_doors}')


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--bag', type=Path, default=None)
    parser.add_argument('--starts', type=int, default=8)
    parser.add_argument('--runs', type=int, default=5)
    parser.add_argument('--replay', type=Path, default=None)
    parser.add_argument('--synthetic', action='store_true')
    parser.add_argument('--seeds', type=int, default=20)
    args = parser.parse_args(argv)
    if args.synthetic:
        synthetic(args.seeds)
        return 0
    bag = args.bag or next(p for p in sorted(paths.bags_dir().iterdir())
                           if 'calibration' in p.name)
    rig = load_rig(bag / 'rig.yaml')
    truth = rendered_extrinsics(bag)
    if truth is None:
        print(f'{bag} does not record the extrinsics it was rendered with', file=sys.stderr)
        return 1
    R_true, t_true = truth
    source, _total = capture_count(bag)
    captures, times = [], []
    for frames in paired_frames(source, rig.depth.depth_scale):
        t0 = time.perf_counter()
        captures.append(extract_capture(frames, rig, floor_prior(rig.mount))[0])
        times.append(time.perf_counter() - t0)
    print(
        f'{bag.name}: {len(captures)} captures, lines {statistics.median(times) * 1e3:.0f} ms per'
        ' capture (median)')
    rng = np.random.default_rng(7)
    starts = [(rig.R, rig.t)] + [start_off(R_true, t_true, rng) for _ in range(args.starts)]
    worst = (0.0, 0.0)
    recovered = None
    for k, (R0, t0) in enumerate(starts):
        result = calibrate_extrinsics(captures, R0, t0)
        if isinstance(result, Failure):
            print(f'start {k} ({_errors(R0, t0, R_true, t_true)} off): FAILED {result.message}')
            worst = (np.inf, np.inf)
            continue
        s = result.solution
        recovered = recovered or s
        print(
            f'start {k} ({_errors(R0, t0, R_true, t_true)} off): recovered within'
            f' {_errors(s.R, s.t, R_true, t_true)}, {s.n_inliers} inliers, solver'
            f' {result.solve_s:.2f} s')
        worst = (max(worst[0], rotation_angle_deg(s.R, R_true)), max(worst[1],
                                                                     np.linalg.norm(s.t - t_true)
                                                                     * 1e3))
    print(f'worst over {len(starts)} starts: {worst[0]:.3f} deg, {worst[1]:.1f} mm')
    solve = [calibrate_extrinsics(captures, rig.R, rig.t).solve_s for _ in range(args.runs)]
    print(
        'solver time (matching + solving, from the bag rig): median'
        f' {statistics.median(solve):.3f} s over {args.runs} runs')
    if args.replay is not None and recovered is not None:
        _replay(bag, {'rendered': with_extrinsics(rig, R_true, t_true), 'start': rig,
                      'recovered': with_extrinsics(rig, recovered.R, recovered.t)}, args.replay)
    return 0


if __name__ == '__main__':
    sys.exit(main())
