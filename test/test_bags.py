# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The bundled regression bags.

Contract topics, types, encodings and stamps, and ground truth that agrees with the geometry it was
rendered from.
"""
from __future__ import annotations

import math
from pathlib import Path
import subprocess

import cv2
from guidance_nodes import topics
# the module's `messages` is a fixture
from guidance_nodes.bag_reading import bag_info
from guidance_nodes.bag_reading import messages as bag_messages
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.paths import bags_dir
from guidance_nodes.paths import default_rig_file
from guidance_nodes.rig import load_rig
from guidance_nodes.rig import Mount
from guidance_nodes.rig import rig_to_dict
from guidance_nodes.rig import with_extrinsics
from guidance_nodes.sim import palette as P
from guidance_nodes.sim import raycast
from guidance_nodes.sim import truth
from guidance_nodes.sim.bag_writer import rendered_extrinsics
from guidance_nodes.sim.bag_writer import TOPIC_TYPES
from guidance_nodes.sim.bag_writer import TRUTH_FLOOR_PLANE
from guidance_nodes.sim.cases import CASES
from guidance_nodes.sim.cases import get_case
from guidance_nodes.sim.generate import build_world
from guidance_nodes.sim.motion import fisheye_pose
from guidance_nodes.sim.motion import wearer_body
from guidance_nodes.sim.scene import Box
import msg_adapters as ma
import numpy as np
import pytest

BAGS = sorted(p for p in bags_dir().iterdir()
              if (p / 'metadata.yaml').is_file()) if bags_dir().is_dir() else []
PAIR_TOLERANCE_NS = 40_000_000


def _read(bag: Path) -> dict[str, list]:
    out: dict[str, list] = {}
    for message in bag_messages(bag):
        out.setdefault(message.topic, []).append((message.log_ns, message.msg))
    out['__types__'] = bag_info(bag).topics
    return out


@pytest.fixture(scope='module')
def messages():
    cache: dict[Path, dict] = {}

    def get(bag: Path) -> dict:
        if bag not in cache:
            cache[bag] = _read(bag)
        return cache[bag]
    return get


def _rendered_rig(bag: Path):
    """
    Return the bag's rig with the extrinsics it was rendered with.

    A calibration case's rig.yaml is off them.
    """
    rig = load_rig(bag / 'rig.yaml')
    rendered = rendered_extrinsics(bag)
    return rig if rendered is None else with_extrinsics(rig, *rendered)


def _stamps(items) -> list[int]:
    return [ma.stamp_to_ns(m.header.stamp) for _t, m in items]


# Issue 13 added seven floor cases unlike the Table IV ones (3 MB each): 80 MB holds them and a few
# more.
BAGS_LIMIT_MB = 80


def test_every_case_is_bundled_and_bags_fit_in_80_mb():
    names = {b.name for b in BAGS}
    assert names == set(CASES), f'bags/ differs from the case list: {sorted(names ^ set(CASES))}'
    assert sum(1 for n in names if n.startswith('indoor')) >= 11
    assert sum(1 for n in names if n.startswith('outdoor')) >= 2
    assert sum(1 for n in names if n.startswith('door')) >= 8
    assert any(n.startswith('clutter') for n in names)
    total = sum(f.stat().st_size for f in bags_dir().rglob('*') if f.is_file())
    assert total <= BAGS_LIMIT_MB * 1024 * 1024, f'bags/ holds {total / 1e6:.1f} MB'
    du = subprocess.run(['du', '-sm', str(bags_dir())], capture_output=True, text=True, check=True)
    assert int(du.stdout.split()[0]) <= BAGS_LIMIT_MB


@pytest.mark.parametrize('bag', BAGS, ids=[b.name for b in BAGS])
def test_topics_types_encodings_and_stamps(bag, messages):
    msgs = messages(bag)
    assert msgs['__types__'] == TOPIC_TYPES
    rig = load_rig(bag / 'rig.yaml')
    default = load_rig(default_rig_file())
    offset = get_case(bag.name).extrinsics_offset
    if offset is not None:   # a calibration case: rendered with the default rig, rig.yaml off it
        R, t = rendered_extrinsics(bag)
        np.testing.assert_allclose(R, default.R, atol=1e-12)
        np.testing.assert_allclose(t, default.t, atol=1e-12)
        R_file, t_file = offset.apply(R, t)
        np.testing.assert_allclose(rig.R, R_file, atol=1e-9)
        np.testing.assert_allclose(rig.t, t_file, atol=1e-9)
        rig = with_extrinsics(rig, R, t)
    # The cameras and extrinsics are the default rig's (the mount, if a bag states one, may
    # differ).
    cameras = {k: v for k, v in rig_to_dict(rig).items() if k != 'mount'}
    assert cameras == {k: v for k, v in rig_to_dict(default).items() if k != 'mount'}
    # The mount is how the case wore the rig (its walk's nominal height and pitch): floor_plane's
    # prior.
    walk = build_world(get_case(bag.name)).walk
    assert rig.mount == Mount(height_m=walk.height_m, pitch_deg=walk.pitch_deg, roll_deg=0.0)
    preview = cv2.imread(str(bag / 'preview.png'))
    assert preview is not None and preview.shape[1] >= 1000

    depth, fish = msgs[topics.DEPTH_IMAGE], msgs[topics.FISHEYE_COMPRESSED]
    assert 8 <= len(fish) <= 12
    for log_ns, m in depth:
        assert (m.encoding, m.header.frame_id, m.width, m.height) == ('16UC1', rig.depth.frame_id,
                                                                      640, 480)
        assert log_ns == ma.stamp_to_ns(m.header.stamp)
    for _t, m in fish:
        assert m.format == 'jpeg' and m.header.frame_id == rig.fisheye.frame_id
    bgr = ma.colour_image_to_bgr(fish[0][1])
    assert bgr.shape == (960, 1280, 3)
    assert bgr[0, 0].max() < 10 and bgr[480, 640].mean() > 20       # black corner, lit centre
    mask = ma.image_to_array(msgs[topics.TRUTH_FLOOR_MASK][0][1])
    assert msgs[topics.TRUTH_FLOOR_MASK][0][1].encoding == 'mono8' and mask.shape == (960, 1280)
    assert set(np.unique(mask)) <= {0, 255} and (mask > 0).mean() > 0.05

    info_d = [m for _t, m in msgs[topics.DEPTH_INFO]]
    info_f = [m for _t, m in msgs[topics.FISHEYE_INFO]]
    assert (
        info_d[0].distortion_model == 'plumb_bob' and info_f[0].distortion_model == 'equidistant'
    )
    assert _stamps(msgs[topics.DEPTH_INFO]) == _stamps(depth)
    assert _stamps(msgs[topics.FISHEYE_INFO]) == _stamps(fish)
    assert _stamps(msgs[TRUTH_FLOOR_PLANE]) == _stamps(depth)

    d_stamps, f_stamps = _stamps(depth), _stamps(fish)
    assert d_stamps == sorted(d_stamps) and f_stamps == sorted(f_stamps)
    if get_case(bag.name).paired:
        assert d_stamps == f_stamps
    else:
        assert set(d_stamps).isdisjoint(f_stamps)
        assert np.median(np.diff(d_stamps)) == pytest.approx(1e9 / 30, abs=1e3)
        assert np.median(np.diff(f_stamps)) == pytest.approx(1e9 / 15, abs=1e3)
        d = np.array(d_stamps)
        assert all(np.abs(d - s).min() <= PAIR_TOLERANCE_NS for s in f_stamps)
    for topic in (topics.TRUTH_FLOOR_MASK, topics.TRUTH_SECTORS):
        assert _stamps(msgs[topic]) == f_stamps
    for _t, m in msgs[topics.TRUTH_DOORS]:
        assert all(ma.stamp_to_ns(k.header.stamp) in f_stamps for k in m.markers)
    assert len(msgs[topics.TRUTH_DOORS]) == len(f_stamps)
    for _t, scan in msgs[topics.TRUTH_SECTORS]:
        r = ma.scan_to_ranges(scan)
        assert scan.header.frame_id == topics.FOOTPRINT_FRAME and r.shape == (5,)
        assert scan.angle_min == pytest.approx(
            -math.radians(72)
        ) and scan.angle_increment == pytest.approx(math.radians(36))
        assert np.all((r >= 0) & (r <= 20)) and scan.range_max == 20


def _world_and_frames(bag: Path, msgs: dict):
    case = get_case(bag.name)
    world = build_world(case)
    depth_planes = {ma.stamp_to_ns(m.header.stamp): ma.transform_to_matrix(m) for _t,
                    m in msgs[TRUTH_FLOOR_PLANE]}
    fish = msgs[topics.FISHEYE_COMPRESSED]
    picks = sorted({0, len(fish) // 2})
    return world, depth_planes, [ma.stamp_to_ns(fish[i][1].header.stamp) for i in picks], picks


@pytest.mark.parametrize('bag', BAGS, ids=[b.name for b in BAGS])
def test_true_floor_and_plane_agree_with_the_scene(bag, messages):
    msgs = messages(bag)
    rig = _rendered_rig(bag)
    world, planes, stamps, picks = _world_and_frames(bag, msgs)
    model = fisheye_model(rig.fisheye)
    rays_cam, _valid = model.pixel_rays()
    walkable = truth.WalkableMap(world.scene)
    for stamp_ns, T_depth_footprint in planes.items():   # the truth plane is the pose's true plane
        expected, _w = truth.footprint_in_world(world.pose_at(stamp_ns).T_world_depth)
        np.testing.assert_allclose(T_depth_footprint, expected, atol=1e-6)
    for stamp_ns, i in zip(stamps, picks):
        pose = world.pose_at(stamp_ns)
        T_world_fisheye = fisheye_pose(pose.T_world_depth, rig.T_fisheye_depth)
        mask = ma.image_to_array(msgs[topics.TRUTH_FLOOR_MASK][i][1])
        vv, uu = np.nonzero(mask)
        vv, uu = vv[::9], uu[::9]
        # Cast the true floor pixels onto the true plane, as a perfect perception would.
        rays = rays_cam[vv, uu].astype(np.float64) @ T_world_fisheye[:3, :3].T
        origin = T_world_fisheye[:3, 3]
        t_plane = -origin[2] / rays[:, 2]
        assert (t_plane > 0).all()
        on_plane = origin + t_plane[:, None] * rays
        scene = world.scene.with_solids(wearer_body(pose, trousers=P.WEARER_TROUSERS,
                                                    shirt=P.WEARER_SHIRT))
        hits = raycast.cast(scene, origin, rays.astype(np.float32))
        assert (hits.index == raycast.FLOOR).all(), 'a true floor pixel does not see the floor'
        assert walkable(hits.points[:,
                                    :2]).all(), 'a true floor pixel sees floor under an obstacle'
        if world.scene.height_field is None:
            gap = np.linalg.norm(hits.points - on_plane, axis=1)
            assert gap.max() < 0.01, f'plane and floor differ by {gap.max():.3f} m'
        else:
            surface = world.scene.height_field.height(hits.points[:, :2])
            assert np.abs(hits.points[:, 2] - surface).max() < 0.01
            near = np.hypot(*(on_plane[:, :2] - origin[:2]).T) < 5
            assert np.abs(on_plane[near, 2]).max() < 1e-6
            assert np.linalg.norm(hits.points[near] - on_plane[near], axis=1).max() < 0.3


def _inside_a_wall(scene, point) -> bool:
    for s in scene.solids:
        if isinstance(s, Box) and s.kind in ('wall', 'door_frame'):
            c, sn = math.cos(s.yaw_rad), math.sin(s.yaw_rad)
            d = np.asarray(point) - np.asarray(s.centre)
            local = np.array([c * d[0] + sn * d[1], -sn * d[0] + c * d[1], d[2]])
            if np.all(np.abs(local) <= np.asarray(s.half_size) + 1e-6):
                return True
    return False


@pytest.mark.parametrize('bag', [b for b in BAGS if b.name.startswith('door')],
                         ids=lambda b: b.name)
def test_true_doors_stand_on_the_floor_in_a_wall(bag, messages):
    msgs = messages(bag)
    world, planes, _stamps, _picks = _world_and_frames(bag, msgs)
    seen = 0
    for _t, array in msgs[topics.TRUTH_DOORS]:
        for marker in array.markers:
            stamp = ma.stamp_to_ns(marker.header.stamp)
            assert marker.type == 1 and marker.header.frame_id == topics.FOOTPRINT_FRAME
            width, height = marker.scale.y, marker.scale.z
            # double doors to 1.8 m
            assert 0.7 - 1e-6 <= width <= 1.8 + 1e-6 and 2.0 - 1e-6 <= height <= 2.1 + 1e-6
            T_fp_door = ma.pose_to_matrix(marker.pose)
            assert abs(T_fp_door[2, 3]) < 1e-6 and T_fp_door[2, 2] == pytest.approx(1.0)
            _Td, T_world_fp = truth.footprint_in_world(world.pose_at(stamp).T_world_depth)
            T_world_door = T_world_fp @ T_fp_door
            centre = T_world_door[:3, 3]
            through = T_world_door[:3, 0]
            along = np.cross([0, 0, 1], through)
            match = [d for d in world.scene.doors if math.dist(d.centre_xy, centre[:2]) < 0.01]
            assert len(match) == 1 and abs(centre[2]) < 1e-6
            door = match[0]
            assert abs(abs(math.cos(door.normal_yaw_rad - math.atan2(through[1], through[0])))
                       - 1) < 1e-6
            for side in (-1, 1):   # wall (or its frame) beside both jambs, at hand height
                assert _inside_a_wall(world.scene, centre + along * side * (0.5 * width + 0.08)
                                      + [0, 0, 1.0])
            assert _inside_a_wall(world.scene, centre + [0, 0, height + 0.1])        # lintel above
            # open(ing) in it
            assert not _inside_a_wall(world.scene, centre + [0, 0, 1.0])
            # and the door is in front of the wearer, as the truth orients it
            assert T_fp_door[:2, 3] @ T_fp_door[:2, 0] > 0
            seen += 1
    assert seen >= len(msgs[topics.TRUTH_DOORS])     # on average at least one door per frame


@pytest.mark.parametrize('bag', BAGS, ids=[b.name for b in BAGS])
def test_truth_sectors_match_a_recomputation(bag, messages):
    msgs = messages(bag)
    rig = _rendered_rig(bag)
    world, _planes, stamps, picks = _world_and_frames(bag, msgs)
    stamp_ns, i = stamps[-1], picks[-1]
    pose = world.pose_at(stamp_ns)
    T_world_fisheye = fisheye_pose(pose.T_world_depth, rig.T_fisheye_depth)
    _Td, T_world_fp = truth.footprint_in_world(pose.T_world_depth)
    mask = ma.image_to_array(msgs[topics.TRUTH_FLOOR_MASK][i][1])
    grid = truth.free_grid(mask, fisheye_model(rig.fisheye),
                           invert_transform(T_world_fisheye) @ T_world_fp)
    recomputed = truth.sector_distances(grid)
    stored = ma.scan_to_ranges(msgs[topics.TRUTH_SECTORS][i][1])
    # the bag's truth also counts floor hidden by the wearer's own body as free: never shorter
    assert np.all(stored >= recomputed - 1e-4)
    assert stored.max() > 1.0                         # somewhere to go in every case
    # ... and it is what the scene's geometry alone gives (walkable floor in view, the body aside),
    # within a few cells (the mask samples each cell at one pixel; far away a pixel covers cells).
    x, y = grid.cell_centres()
    cells = truth.walkable_cells_in_view(world.scene, truth.WalkableMap(world.scene),
                                         T_world_fisheye, T_world_fp,
                                         fisheye_model(rig.fisheye), x[0], y[:, 0])
    geometric = truth.sector_distances(truth.FreeGrid(cells, grid.resolution_m, grid.origin_xy))
    np.testing.assert_allclose(stored, geometric, atol=0.25)
