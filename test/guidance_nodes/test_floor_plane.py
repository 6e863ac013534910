# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Stage 1 (floor plane from depth) on synthetic depth images and on real RGB-D frames."""
from __future__ import annotations

import math
from pathlib import Path

import cv2
from guidance_nodes import floor_plane
from guidance_nodes.floor_plane import classify_depth
from guidance_nodes.floor_plane import find_floor
from guidance_nodes.floor_plane import FloorEstimator
from guidance_nodes.floor_plane import FloorTracker
from guidance_nodes.floor_plane import MountPrior
from guidance_nodes.floor_plane import PlaneOptions
from guidance_nodes.floor_plane import track_floor
from guidance_nodes.floor_plane_options import FloorOptions
from guidance_nodes.geometry.camera_models import PinholeModel
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.paths import real_data
from guidance_nodes.rig import Mount
import numpy as np
import pytest

XTION = PinholeModel(width=640, height=480, fx=570.3, fy=570.3, cx=319.5, cy=239.5)


def _rays(model: PinholeModel) -> np.ndarray:
    v, u = np.mgrid[0:model.height, 0:model.width]
    return np.stack([(u - model.cx) / model.fx, (v - model.cy) / model.fy, np.ones(u.shape)],
                    axis=-1)


def render_depth(*, pitch_deg=45.0, roll_deg=0.0, height_m=1.3, wall_m=None, table=None,
                 floor=True,
                 noise=0.0, model=XTION, seed=0) -> tuple[np.ndarray, np.ndarray]:
    """
    Render the depth (float32 m, NaN = none) of a floor, a wall and a table top.

    The wall is optional, ahead at wall_m (horizontal distance), and so is the table top (height_m
    above the floor, (near, far) distances ahead); returns (depth, the true up vector). noise:
    Kinect-like sigma = noise * z^2.
    """
    up = MountPrior(pitch_deg=pitch_deg, roll_deg=roll_deg).up_vector()
    forward = np.array([0.0, 0.0, 1.0]) - up[2] * up
    forward /= np.linalg.norm(forward)
    rays = _rays(model)
    z = np.full(rays.shape[:2], np.inf)
    with np.errstate(divide='ignore', invalid='ignore'):
        if floor:
            c = rays @ up
            z = np.minimum(z, np.where(c < 0, -height_m / c, np.inf))
        if wall_m is not None:
            c = rays @ forward
            z = np.minimum(z, np.where(c > 0, wall_m / c, np.inf))
        if table is not None:
            top_m, (near, far) = table
            c = rays @ up
            t = np.where(c < 0, -(height_m - top_m) / c, np.inf)
            ahead = t * (rays @ forward)
            z = np.minimum(z, np.where((ahead >= near) & (ahead <= far), t, np.inf))
    rng = np.random.default_rng(seed)
    z = z + rng.normal(0.0, 1.0, z.shape) * noise * np.where(np.isfinite(z), z, 0) ** 2
    z[~np.isfinite(z)] = np.nan
    return z.astype(np.float32), up


def _angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    return math.degrees(math.acos(float(np.clip(a @ b, -1, 1))))


@pytest.mark.parametrize('pitch_deg, roll_deg, height_m', [(45, 0, 1.3), (30, 8, 1.1),
                                                           (60, -5, 1.7), (40, 3, 0.9)])
def test_plane_is_recovered_within_a_degree_and_a_centimetre(pitch_deg, roll_deg, height_m):
    depth, up = render_depth(pitch_deg=pitch_deg, roll_deg=roll_deg, height_m=height_m, wall_m=2.5,
                             noise=0.0025, seed=pitch_deg)
    plane, reason = find_floor(depth, XTION, prior=MountPrior(pitch_deg=45, roll_deg=0))
    assert plane is not None, reason
    assert _angle_deg(plane.normal, up) < 1.0
    assert abs(plane.offset - height_m) < 0.01


def test_floor_wins_over_a_dominant_wall():
    depth, up = render_depth(wall_m=0.9, noise=0.002)
    plane, reason = find_floor(depth, XTION)
    assert plane is not None, reason
    mask, _floor, obstacles = classify_depth(depth, XTION, plane)
    assert mask.mean() < 0.4           # the wall fills most of the view ...
    # ... the floor is found
    assert _angle_deg(plane.normal, up) < 1.0 and abs(plane.offset - 1.3) < 0.01
    assert len(obstacles) > 10000       # and the wall comes out as obstacle points


def test_floor_wins_over_a_larger_desk_top_because_nothing_lies_below_a_floor():
    # A desk 0.75 m high fills most of the view (as in deplex_tum_fr3); the floor shows around it.
    depth, up = render_depth(pitch_deg=50, height_m=1.5, table=(0.75, (0.5, 1.2)), noise=0.002)
    floor_only, _ = render_depth(pitch_deg=50, height_m=1.5, noise=0.002)
    desk = np.abs(depth - floor_only) > 0.1
    prior = MountPrior(pitch_deg=50, min_height_m=0.7)
    plane, reason = find_floor(depth, XTION, prior=prior)
    assert plane is not None, reason
    mask, _f, _o = classify_depth(depth, XTION, plane)
    # the desk is the larger plane ...
    assert desk.mean() > mask.mean()
    # ... the floor wins
    assert abs(plane.offset - 1.5) < 0.01 and _angle_deg(plane.normal, up) < 1.0
    # Without the rule (no penalty for points below a plane), the larger desk top wins.
    naive, _ = find_floor(depth, XTION, prior=prior, options=PlaneOptions(below_weight=0.0))
    assert naive is not None and abs(naive.offset - 0.75) < 0.02


@pytest.mark.parametrize('height_m, pitch_deg', [(0.6, 40.0), (1.8, 55.0)])
@pytest.mark.parametrize('stated', [True, False], ids=['mount', 'no_mount'])
def test_the_floor_is_found_for_a_rig_worn_low_or_high_with_or_without_its_mount(
    height_m, pitch_deg, stated
):
    depth, up = render_depth(pitch_deg=pitch_deg, roll_deg=2.0, height_m=height_m, wall_m=2.5,
                             noise=0.0025)
    mount = Mount(height_m=height_m, pitch_deg=pitch_deg, roll_deg=2.0) if stated else None
    estimator = FloorEstimator.from_options(XTION, FloorOptions(), mount=mount)
    result = estimator.process(depth, stamp_ns=1)
    assert result.plane is not None, result.reason
    assert _angle_deg(result.plane.normal, up) < 1.0 and abs(result.plane.offset - height_m) < 0.01
    assert result.floor_mask.mean() > 0.3


def test_a_stated_mount_narrows_the_prior_and_without_it_any_wear_from_0_5_to_2_m_is_looked_for():
    open_prior = FloorOptions().mount
    assert (open_prior.min_height_m, open_prior.max_height_m) == (0.5, 2.0)
    assert open_prior.for_mount(None) is open_prior
    prior = open_prior.for_mount(Mount(height_m=0.7, pitch_deg=30.0, roll_deg=-3.0))
    assert (prior.pitch_deg, prior.roll_deg) == (30.0, -3.0)
    assert prior.min_height_m == pytest.approx(0.3) and prior.max_height_m == pytest.approx(1.1)
    off = MountPrior(from_rig=False)
    assert off.for_mount(Mount(height_m=0.7, pitch_deg=30.0)) is off


@pytest.mark.parametrize('stated', [True, False], ids=['mount', 'no_mount'])
def test_a_desk_top_0_7_m_below_a_camera_at_1_5_m_still_loses_to_the_floor(stated):
    # The desk top (0.8 m high) fills more of the view than the floor around it, and it lies within
    # the open prior's heights (0.7 m below the camera): the floor wins because nothing lies below
    # it.
    depth, up = render_depth(pitch_deg=50, height_m=1.5, table=(0.8, (0.5, 1.2)), noise=0.002)
    floor_only, _ = render_depth(pitch_deg=50, height_m=1.5, noise=0.002)
    desk = np.abs(depth - floor_only) > 0.1
    mount = Mount(height_m=1.5, pitch_deg=50.0) if stated else None
    result = FloorEstimator.from_options(XTION, FloorOptions(),
                                         mount=mount).process(depth, stamp_ns=1)
    assert result.plane is not None, result.reason
    assert desk.mean() > result.floor_mask.mean()
    assert abs(result.plane.offset - 1.5) < 0.01 and _angle_deg(result.plane.normal, up) < 1.0
    assert not np.any(result.floor_mask & desk)


def test_a_bed_is_no_floor_for_a_low_rig_without_a_mount():
    # A bed 0.5 m high, 0.4 m below a wheelchair user's rig (0.9 m): within the open prior, it
    # still loses.
    depth, up = render_depth(pitch_deg=35, height_m=0.9, table=(0.5, (0.8, 2.6)), wall_m=3.2,
                             noise=0.002)
    result = FloorEstimator.from_options(XTION, FloorOptions()).process(depth, stamp_ns=1)
    assert result.plane is not None, result.reason
    assert abs(result.plane.offset - 0.9) < 0.01 and _angle_deg(result.plane.normal, up) < 1.0


@pytest.mark.parametrize('case, why', [
    ({'floor': False, 'wall_m': 0.8}, 'expected up direction'),   # facing a wall, no floor at all
    ({'wall_m': 0.55}, ''),                                     # a sliver of floor at a wall
    # a floor far too low to be walked on
    ({'height_m': 3.0}, 'expected up direction'),
])
def test_no_plane_when_there_is_no_floor(case, why):
    depth, _up = render_depth(noise=0.002, **case)
    plane, reason = find_floor(depth, XTION)
    assert plane is None
    assert reason and why in reason


@pytest.mark.parametrize('fill', [np.nan, 0.0])
def test_all_invalid_depth_gives_no_plane_and_says_why(fill):
    depth = np.full((480, 640), fill, np.float32)
    result = FloorEstimator(XTION).process(depth, stamp_ns=1)
    assert result.plane is None and 'too little valid depth' in result.reason
    assert result.floor_mask.shape == (480, 640) and not result.floor_mask.any()
    assert result.floor_points.shape == (0, 3) and result.obstacle_points.shape == (0, 3)


def test_wrong_size_is_refused_with_a_reason():
    result = FloorEstimator(XTION).process(np.ones((240, 320), np.float32), stamp_ns=1)
    assert result.plane is None and '320x240' in result.reason


def test_inputs_are_not_modified():
    depth, _ = render_depth(noise=0.002)
    before = depth.copy()
    FloorEstimator(XTION).process(depth, stamp_ns=1)
    np.testing.assert_array_equal(np.nan_to_num(depth, nan=-1), np.nan_to_num(before, nan=-1))


def test_obstacle_points_lie_between_the_heights_and_the_mask_excludes_them():
    depth, up = render_depth(pitch_deg=50, height_m=1.5, table=(0.4, (0.9, 1.3)), noise=0.001)
    plane, _ = find_floor(depth, XTION, prior=MountPrior(pitch_deg=50))
    options = PlaneOptions()
    mask, floor_points, obstacle_points = classify_depth(depth, XTION, plane, options=options)
    heights = plane.signed_distance(obstacle_points)
    assert len(obstacle_points) > 1000
    assert (
        heights.min() >= options.obstacle_min_height_m
        and heights.max() <= options.obstacle_max_height_m)
    assert np.all(np.abs(plane.signed_distance(floor_points)) < 0.05)
    box_top = np.abs(depth - _table_depth(depth)) < 1e-6
    assert not np.any(mask & box_top)


def _table_depth(depth: np.ndarray) -> np.ndarray:
    """Depth of the same scene without the table: pixels where they differ are the table's."""
    floor_only, _ = render_depth(pitch_deg=50, height_m=1.5, noise=0.001)
    return np.where(np.abs(floor_only - depth) > 0.02, depth, np.nan)


def _plane(tilt_deg: float = 0.0, offset: float = 1.3) -> FloorPlane:
    return FloorPlane(normal=MountPrior(pitch_deg=45 + tilt_deg).up_vector(), offset=offset)


def test_tracker_smooths_holds_and_relocks():
    tracker = FloorTracker(max_jump_deg=10, max_jump_m=0.15, hold_s=0.5, smoothing_time_s=0.03,
                           confirm_frames=3)
    ms = 1_000_000
    plane, status = tracker.update(_plane(), 0)
    assert status == 'fresh'
    plane, status = tracker.update(_plane(2.0, 1.32), 33 * ms)
    assert status == 'smoothed' and 1.3 < plane.offset < 1.32    # blended, not replaced
    jumped = _plane(30.0, 1.0)
    plane, status = tracker.update(jumped, 66 * ms)
    assert status == 'held' and plane.offset > 1.25                # a jump is refused ...
    tracker.update(jumped, 99 * ms)
    plane, status = tracker.update(jumped, 133 * ms)
    assert status == 'relocked' and plane.offset == pytest.approx(1.0)   # ... until confirmed
    plane, status = tracker.update(None, 200 * ms)
    assert status == 'held'                                        # a missing plane is bridged ...
    plane, status = tracker.update(None, 700 * ms)
    assert plane is None and status == 'none'                      # ... for hold_s only


def test_tracker_blends_by_time_so_far_apart_frames_do_not_lag():
    tracker = FloorTracker(smoothing_time_s=0.03)
    tracker.update(_plane(), 0)
    near, _ = tracker.update(_plane(3.0), 33_000_000)        # 33 ms later: blended
    tracker.reset()
    tracker.update(_plane(), 0)
    far, _ = tracker.update(_plane(3.0), 333_000_000)        # 333 ms later: the new plane
    target = _plane(3.0).normal
    assert 0.5 < np.degrees(np.arccos(near.normal @ _plane().normal)) < 2.5
    assert np.degrees(np.arccos(np.clip(far.normal @ target, -1, 1))) < 0.01


def test_tracker_relocks_after_the_hold_and_resets_when_time_goes_back():
    tracker = FloorTracker(hold_s=0.2, confirm_frames=10)
    tracker.update(_plane(), 0)
    _plane_out, status = tracker.update(_plane(25.0, 1.0), 500_000_000)
    # the old plane is too old to defend
    assert status == 'relocked'
    _plane_out, status = tracker.update(_plane(), 100)
    assert status == 'fresh'                                       # a bag started again


def test_estimator_holds_a_plane_only_while_it_explains_the_depth():
    estimator = FloorEstimator(XTION, tracker=FloorTracker(hold_s=1.0))
    depth, _ = render_depth(noise=0.002)
    assert estimator.process(depth, 0).status == 'fresh'
    wall, _ = render_depth(floor=False, wall_m=0.8)
    result = estimator.process(wall, 33_000_000)
    assert result.plane is None and 'held plane does not fit' in result.reason
    partial = depth.copy()
    # most depth lost, floor still there
    partial[:, 200:] = np.nan
    result = estimator.process(partial, 66_000_000)
    assert result.plane is not None and result.floor_mask[:, :200].mean() > 0.9


def test_tracking_refits_a_moved_floor_and_refuses_one_that_is_gone():
    depth, up = render_depth(pitch_deg=47, roll_deg=2, height_m=1.32, wall_m=2.5, noise=0.0025)
    # 2 deg, 4 cm off
    moved = FloorPlane(normal=MountPrior(pitch_deg=45, roll_deg=0).up_vector(), offset=1.28)
    plane, reason = track_floor(depth, XTION, moved)
    assert plane is not None, reason
    assert _angle_deg(plane.normal, up) < 0.5 and abs(plane.offset - 1.32) < 0.01
    wall, _ = render_depth(floor=False, wall_m=0.8)
    plane, reason = track_floor(wall, XTION, moved)
    assert plane is None and ('not a floor' in reason or 'support' in reason)


def test_estimator_searches_every_nth_frame_and_after_a_gap(monkeypatch):
    searches = []
    real_find = floor_plane.find_floor
    monkeypatch.setattr(floor_plane, 'find_floor', lambda *a, **k: searches.append(1)
                        or real_find(*a, **k))
    depth, up = render_depth(noise=0.002)
    estimator = FloorEstimator(XTION, options=PlaneOptions(search_every_n_frames=3))
    period_ns = 33_333_333
    for k in range(7):                                             # a 30 Hz stream
        result = estimator.process(depth, k * period_ns)
        assert result.plane is not None and _angle_deg(result.plane.normal, up) < 1.0
    assert len(searches) == 3                                      # frames 0, 3 and 6
    estimator.process(depth, 7 * period_ns + 300_000_000)          # a gap: no plane to follow
    assert len(searches) == 4
    every = FloorEstimator(XTION, options=PlaneOptions(search_every_n_frames=1))
    for k in range(3):
        every.process(depth, k * period_ns)
    assert len(searches) == 7


# ----------------------------------------------------------------------------- real RGB-D frames

needs_real = pytest.mark.skipif(not real_data('open3d_rgbd').is_dir(),
                                reason='no real RGB-D frames '
                                f"(test/data/real or {real_data('open3d_rgbd').parent})")
PRIMESENSE = PinholeModel(width=640, height=480, fx=525.0, fy=525.0, cx=319.5, cy=239.5)


def _nyu_depth(path: Path) -> np.ndarray:
    """NYU raw disparity: little-endian samples despite the PGM header (SOURCE.md)."""
    data = path.read_bytes()
    raw = np.frombuffer(data[len(data) - 640 * 480 * 2:],
                        '<u2').reshape(480, 640).astype(np.float64)
    with np.errstate(divide='ignore'):
        depth = 351.3 / (1092.5 - raw)
    depth[(depth <= 0) | (depth > 7)] = 0
    return depth


def _read(folder: str, name: str) -> np.ndarray:
    image = cv2.imread(str(real_data(folder) / name), cv2.IMREAD_UNCHANGED)
    assert image is not None, f'cannot read {folder}/{name}'
    return image


def _sun_depth() -> np.ndarray:
    v = _read('open3d_rgbd', 'SUN_depth.png').astype(np.uint16)
    return ((v >> 3) | (v << 13)).astype(np.uint16) / 1000.0


# name: (depth in metres, colour file or None, model, camera pitch for the prior). No ground truth
# ships with these frames, so their camera heights are not pinned here (the simulated bags' are,
# against their truth); pitch is each frame's camera, not the rig's 45 deg. esanet has no
# intrinsics: Kinect v2-like ones are assumed.
REAL_FRAMES = {
    'tum': (lambda: _read('open3d_rgbd', 'TUM_depth.png') / 5000.0, ('open3d_rgbd',
                                                                     'TUM_color.png'),
            PRIMESENSE, 30),
    'sun': (_sun_depth, ('open3d_rgbd', 'SUN_color.jpg'), PRIMESENSE, 5),
    'nyu': (lambda: _nyu_depth(real_data('open3d_rgbd') / 'NYU_depth.pgm'),
            ('open3d_rgbd', 'NYU_color.ppm'),
            PRIMESENSE, 15),
    'cape': (lambda: _read('cape_tunnel', 'depth_0.png') / 1000.0, ('cape_tunnel', 'rgb_0.png'),
             PinholeModel(640, 480, 575.92685448804468, 576.40791601093247, 315.15026356388171,
                          230.58580662101753), 20),
    'esanet': (lambda: _read('esanet_sample', 'sample_depth.png') / 10000.0,
               ('esanet_sample', 'sample_rgb.png'),
               PinholeModel(512, 424, 365.0, 365.0, 255.5, 211.5), 20),
    'deplex': (lambda: _read('deplex_tum_fr3', '1341848230.910894.png') / 5000.0, None,
               PinholeModel(640, 480, 535.4, 539.2, 320.1, 247.6), 30),
}


def _evidence(folder: Path, name: str, depth: np.ndarray, colour, mask: np.ndarray,
              plane: FloorPlane) -> None:
    # colour not kept in test/data
    if colour is None or not (real_data(colour[0]) / colour[1]).is_file():
        grey = np.nan_to_num(np.clip(depth / 5.0 * 255, 0, 255)).astype(np.uint8)
        image = cv2.applyColorMap(grey, cv2.COLORMAP_BONE)
    else:
        image = cv2.resize(_read(*colour)[..., :3], (depth.shape[1], depth.shape[0]))
    image[mask] = (0.5 * image[mask] + (0, 127, 0)).astype(np.uint8)
    pitch = math.degrees(math.asin(float(np.clip(-plane.normal[2], -1, 1))))
    cv2.putText(image, f'{name}: floor {plane.offset:.2f} m below, pitch {pitch:.0f} deg', (8, 24),
                cv2.FONT_HERSHEY_SIMPLEX, 0.6, (0, 0, 255), 2)
    cv2.imwrite(str(folder / f'plane_{name}.png'), image)


@needs_real
@pytest.mark.parametrize('name', sorted(REAL_FRAMES))
def test_real_depth_frames_put_the_plane_on_the_floor(name, tmp_path):
    load, colour, model, pitch_deg = REAL_FRAMES[name]
    depth = load().astype(np.float32)
    depth[depth <= 0] = np.nan
    prior = MountPrior(pitch_deg=pitch_deg, tolerance_deg=25)
    options = PlaneOptions(max_range_m=6.0)
    plane, reason = find_floor(depth, model, prior=prior, options=options)
    assert plane is not None, reason
    mask, _floor, _obstacles = classify_depth(depth, model, plane, options=options)
    _evidence(tmp_path, name, depth, colour, mask, plane)
    assert 0.5 < plane.offset < 2.2, f'{name}: floor {plane.offset:.2f} m below the camera'
    assert _angle_deg(plane.normal, prior.up_vector()) < 15
    # The floor is the lowest surface in view: next to nothing lies under it (noise, a stray
    # return).
    points = model.backproject(depth).reshape(-1, 3)
    below = plane.signed_distance(points[np.isfinite(points).all(axis=1)]) < -0.10
    assert (
        below.mean() < 0.05
    ), f'{name}: {below.mean():.1%} of the depth lies more than 10 cm under the plane'
    rows = np.nonzero(mask)[0]
    assert mask.mean() > 0.08 and np.median(rows) > model.height * 0.5   # floor in the lower image


def test_simulated_depth_frames_give_the_true_plane():
    """Every depth frame of the bundled bags, as the node sees them: the simulator's true plane."""
    from guidance_nodes import paths
    from guidance_nodes import topics
    from guidance_nodes.bag_reading import messages
    from guidance_nodes.geometry.camera_models import depth_model
    from guidance_nodes.plane_message import transform_to_floor_plane
    from guidance_nodes.rig import load_rig
    from guidance_nodes.sim.bag_writer import TRUTH_FLOOR_PLANE
    from msg_adapters import depth_to_metres
    bags = sorted(p.parent for p in paths.bags_dir().glob('*/metadata.yaml'))
    assert len(bags) >= 12
    for bag in bags:
        rig = load_rig(bag / 'rig.yaml')
        truth = {m.stamp_ns: transform_to_floor_plane(m.msg)
                 for m in messages(bag, (TRUTH_FLOOR_PLANE,))}
        estimator = FloorEstimator(depth_model(rig.depth))
        # Irregular terrain has no single plane: the truth is its mean level.
        height_m, angle_deg = (0.03, 1.0) if bag.name == 'outdoor2_irregular' else (0.01, 0.5)
        frames = list(messages(bag, (topics.DEPTH_IMAGE,)))
        assert len(frames) >= 10 and all(m.stamp_ns in truth for m in frames)
        for m in frames:
            plane = estimator.process(depth_to_metres(m.msg, rig.depth.depth_scale),
                                      m.stamp_ns).plane
            true = truth[m.stamp_ns]
            assert plane is not None, f'{bag.name} {m.stamp_ns}: no plane'
            assert abs(plane.offset - true.offset) < height_m, (bag.name, m.stamp_ns, plane.offset,
                                                                true.offset)
            assert _angle_deg(plane.normal, true.normal) < angle_deg, (bag.name, m.stamp_ns)


@needs_real
def test_real_desk_frame_is_not_taken_for_the_floor():
    # deplex_tum_fr3: the desk top (about 0.83 m below the camera) is the largest horizontal plane.
    load, _colour, model, pitch_deg = REAL_FRAMES['deplex']
    depth = load().astype(np.float32)
    depth[depth <= 0] = np.nan
    prior = MountPrior(pitch_deg=pitch_deg, min_height_m=0.7)
    plane, _ = find_floor(depth, model, prior=prior, options=PlaneOptions(max_range_m=6.0))
    naive, _ = find_floor(depth, model, prior=prior,
                          options=PlaneOptions(max_range_m=6.0, below_weight=0.0))
    assert plane.offset > 1.3
    assert naive is not None and naive.offset < 1.0    # the desk, had nothing below it counted
