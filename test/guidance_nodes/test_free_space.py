# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Free space from a synthetic plane and fisheye mask: the floor lands on the right cells."""
from __future__ import annotations

import math

import cv2
from guidance_nodes import paths
from guidance_nodes.free_space import cell_pixels
from guidance_nodes.free_space import compute_free_space
from guidance_nodes.free_space import FREE
from guidance_nodes.free_space import free_space_scan
from guidance_nodes.free_space import FreeSpaceOptions
from guidance_nodes.free_space import GridSpec
from guidance_nodes.free_space import OCCUPIED
from guidance_nodes.free_space import SCAN_HIT_INTENSITY
from guidance_nodes.free_space import SCAN_NO_HIT_INTENSITY
from guidance_nodes.free_space import UNKNOWN
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.floor_frame import footprint_transform
from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.geometry.floor_frame import transform_points
from guidance_nodes.rig import load_rig
from guidance_nodes.rig import rig_from_dict
from guidance_nodes.rig import rig_to_dict
from guidance_nodes.sectors import bin_word
from guidance_nodes.sectors import sector_free_distances
import numpy as np
import pytest

RIG = load_rig(paths.default_rig_file())
MODEL = fisheye_model(RIG.fisheye)
PITCH = math.radians(45)
# The default rig's pose: 1.3 m above the floor, pitched 45 deg down (normal up, in the depth
# frame).
PLANE = FloorPlane(np.array([0.0, -math.cos(PITCH), -math.sin(PITCH)]), 1.3)
SPEC = GridSpec()


def fisheye_floor_hits(plane: FloorPlane = PLANE) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    Where each fisheye pixel's ray meets the floor, in user_footprint.

    (xy (H,W,2), origin, down).
    """
    T_footprint_fisheye = invert_transform(RIG.T_fisheye_depth @ footprint_transform(plane))
    rays, valid = MODEL.pixel_rays()
    d = rays.reshape(-1, 3).astype(np.float64) @ T_footprint_fisheye[:3, :3].T
    origin = T_footprint_fisheye[:3, 3]
    down = (d[:, 2] < -1e-6) & valid.ravel()
    t = np.where(down, -origin[2] / np.where(down, d[:, 2], -1.0), np.nan)
    xy = origin[:2] + t[:, None] * d[:, :2]
    return xy.reshape(MODEL.height, MODEL.width,
                      2), origin, down.reshape(MODEL.height, MODEL.width)


def render_mask(inside) -> np.ndarray:
    """mono8 fisheye mask: 255 where the pixel's floor point satisfies inside(x, y)."""
    xy, _origin, down = fisheye_floor_hits()
    with np.errstate(invalid='ignore'):
        floor = down & inside(xy[..., 0], xy[..., 1])
    return np.where(floor, 255, 0).astype(np.uint8)


def cell_xy(spec: GridSpec = SPEC) -> tuple[np.ndarray, np.ndarray]:
    x, y = spec.cell_centres()
    return np.meshgrid(x, y)


NO_WEARER = FreeSpaceOptions(wearer_top_m=0.0)


def run(mask: np.ndarray, obstacles: np.ndarray | None = None, plane: FloorPlane | None = PLANE, *,
        options: FreeSpaceOptions = NO_WEARER):
    return compute_free_space(mask, plane, RIG.T_fisheye_depth, MODEL, obstacles, SPEC,
                              options=options)


def test_a_rectangle_of_floor_in_front_projects_to_the_right_cells():
    def rect(x, y):
        return (x > 0.5) & (x < 8.0) & (np.abs(y) < 1.0)

    result = run(render_mask(rect))
    assert result.ok and result.cells.dtype == np.int8 and result.cells.shape == SPEC.shape
    X, Y = cell_xy()
    truth = rect(X, Y)
    free = result.cells == FREE
    assert (free & truth).sum() / (free | truth).sum() > 0.97
    # Well inside: all free; well outside (not next to the rectangle): never free.
    inner = (X > 0.7) & (X < 7.8) & (np.abs(Y) < 0.9)
    assert free[inner].all()
    far_out = (np.abs(Y) > 1.3) | (X > 8.3) | (X < 0.3)
    assert not free[far_out].any()


def test_where_the_floor_stops_is_occupied_and_behind_it_unknown():
    def room(x, y):
        return (x < 4.0) & (np.abs(y) < 2.0)

    cells = run(render_mask(room)).cells
    X, Y = cell_xy()
    wall_base = (X > 4.0) & (X < 4.05) & (np.abs(Y) < 1.5)   # the first cells past the floor
    assert (cells[wall_base] == OCCUPIED).mean() > 0.95
    beyond = (X > 4.3) & (X < 15) & (np.abs(Y) < 1.5)
    assert (cells[beyond] == UNKNOWN).all()
    d = sector_free_distances(cells, SPEC.resolution_m, SPEC.origin_xy)
    assert bin_word(d[2]) == '7' and 3.9 < d[2] < 4.6


def test_far_floor_has_no_holes():
    """15 m ahead a pixel covers ~10 cells along the ray; the grid must still be solid."""
    def far(x, y):
        return (x > 1.0) & (x < 18.0) & (np.abs(y) < 1.5)

    cells = run(render_mask(far)).cells
    X, Y = cell_xy()
    band = (X > 10.0) & (X < 17.5) & (np.abs(Y) < 1.3)
    assert (cells[band] == FREE).all()


def test_depth_obstacle_points_are_occupied_over_the_floor():
    def open_floor(x, y):
        return (x > 0.4) & (x < 10.0) & (np.abs(y) < 5.0)

    # A box 0.4 x 0.4 m, 0.1..0.6 m high at x = 2, y = 0.5: its points, in the depth frame.
    g = np.linspace(-0.2, 0.2, 9)
    box = np.array([[2.0 + a, 0.5 + b, h] for a in g for b in g for h in (0.1, 0.35, 0.6)])
    low = np.array([[3.0, -1.0, 0.01]])                      # floor noise: not an obstacle
    T_depth_footprint = footprint_transform(PLANE)
    pts = transform_points(T_depth_footprint, np.vstack([box, low, [[np.nan] * 3]]))
    cells = run(render_mask(open_floor), obstacles=pts).cells
    X, Y = cell_xy()
    assert (cells[(np.abs(X - 2.0) < 0.15) & (np.abs(Y - 0.5) < 0.15)] == OCCUPIED).all()
    assert cells[(np.abs(X - 3.0) < 0.03) & (np.abs(Y + 1.0) < 0.03)][0] == FREE


def test_sparse_wall_points_close_into_a_solid_wall_that_does_not_move():
    def open_floor(x, y):
        return (x > 0.4) & (x < 10.0) & (np.abs(y) < 5.0)

    # A wall face at y = 1.0 (x 2..6 m) seen as points 0.09 m apart: gaps of one cell between them.
    x = np.arange(2.0, 6.0, 0.09)
    wall = np.array([[a, 1.0 + 0.01, h] for a in x for h in (0.2, 0.8)])
    pts = transform_points(footprint_transform(PLANE), wall)
    cells = run(render_mask(open_floor), obstacles=pts).cells
    X, Y = cell_xy()
    along = (X > 2.2) & (X < 5.8)
    # no gap a strip slips through
    assert (cells[along & (np.abs(Y - 1.025) < 0.01)] == OCCUPIED).all()
    # the floor up to the wall stays
    assert (cells[along & (np.abs(Y - 0.975) < 0.01)] == FREE).all()
    inflated = run(render_mask(open_floor), obstacles=pts,
                   options=FreeSpaceOptions(wearer_top_m=0.0, obstacle_inflate_cells=1)).cells
    # a margin when asked for
    assert (inflated[along & (np.abs(Y - 0.975) < 0.01)] == OCCUPIED).all()


def legs_hide(hits_xy: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """
    Return the pixels whose ray passes one of two legs before the floor.

    The legs are cylinders r 0.07 m, 0.85 m high.
    """
    hidden = np.zeros(hits_xy.shape[:2], bool)
    # mid-stride: one forward, one back
    for leg_x, leg_y in ((-0.05, 0.09), (-0.3, -0.09)):
        # sample the ray from camera to floor
        for s in np.linspace(0.0, 1.0, 24):
            z = origin[2] * (1 - s)
            if z > 0.85:
                continue
            p = origin[:2] + s * (hits_xy - origin[:2])
            with np.errstate(invalid='ignore'):
                hidden |= np.hypot(p[..., 0] - leg_x, p[..., 1] - leg_y) < 0.07
    return hidden


def test_floor_hidden_by_the_wearers_legs_counts_as_free():
    xy, origin, down = fisheye_floor_hits()
    with np.errstate(invalid='ignore'):
        floor = down & (xy[..., 0] > -1.0) & (xy[..., 0] < 9.0) & (np.abs(xy[..., 1]) < 3.0)
    legs = legs_hide(xy, origin) & down
    assert legs.sum() > 5000                                   # the legs are in view
    mask = np.where(floor & ~legs, 255, 0).astype(np.uint8)
    with_zone = run(mask, options=FreeSpaceOptions()).cells
    without = run(mask).cells
    d_with = sector_free_distances(with_zone, SPEC.resolution_m, SPEC.origin_xy)
    d_clear = sector_free_distances(run(np.where(floor, 255, 0).astype(np.uint8)).cells,
                                    SPEC.resolution_m, SPEC.origin_xy)
    d_without = sector_free_distances(without, SPEC.resolution_m, SPEC.origin_xy)
    np.testing.assert_allclose(d_with, d_clear, atol=0.06)     # as if the legs were not there
    # taken literally, the legs block a sector
    assert d_without.min() < 0.5
    X, Y = cell_xy()
    ahead_far = (X > 0) & (np.hypot(X, Y) > 1.1)
    assert (with_zone[ahead_far] == without[ahead_far]).all()   # ahead, only near the feet changes
    # no floor: none
    assert not (run(np.zeros_like(mask), options=FreeSpaceOptions()).cells == FREE).any()


def test_scan_is_the_thin_free_distance_per_bearing():
    def room(x, y):
        return (x > -0.5) & (x < 6.0) & (np.abs(y) < 3.0)

    result = run(render_mask(room))
    scan = result.scan.ranges_m
    assert (
        scan.shape == (181,) and scan.dtype == np.float32
        and result.scan.intensities.shape == (181,))
    assert scan[90] == pytest.approx(6.0, abs=0.1)                                  # straight on
    # 45 deg left
    assert scan[90 + 45] == pytest.approx(3.0 / math.sin(math.radians(45)), abs=0.15)
    assert scan[0] == pytest.approx(3.0, abs=0.1)                                   # 90 deg right
    # Every ray ends at the room's walls, where the seen floor stops: occupied, a hit (REP 117).
    assert (result.scan.intensities == SCAN_HIT_INTENSITY).all()
    scan_again = free_space_scan(result.cells, SPEC)
    np.testing.assert_array_equal(scan, scan_again.ranges_m)
    np.testing.assert_array_equal(result.scan.intensities, scan_again.intensities)


def test_a_scan_ray_free_to_range_max_is_inf():
    # floor as far as the grid goes
    result = run(render_mask(lambda x, y: np.ones(x.shape, bool)))
    assert np.isposinf(result.scan.ranges_m).all(), result.scan.ranges_m
    assert (result.scan.intensities == SCAN_NO_HIT_INTENSITY).all()


def test_a_scan_ray_that_ends_where_the_floor_is_no_longer_seen_has_intensity_0():
    data = rig_to_dict(RIG)
    # the floor beside the wearer leaves the view
    data['fisheye']['fov_deg'] = 120.0
    narrow = rig_from_dict(data)
    model = fisheye_model(narrow.fisheye)
    result = compute_free_space(np.full((model.height, model.width), 255, np.uint8), PLANE,
                                narrow.T_fisheye_depth,
                                model, None, SPEC, options=NO_WEARER)
    ranges, intensities = result.scan.ranges_m, result.scan.intensities
    assert np.isposinf(ranges[80:101]).all()               # straight on: seen all the way
    side = np.r_[0:30, 151:181]
    assert np.isfinite(ranges[side]).all() and (ranges[side] < 20).all()
    assert (intensities[side] == SCAN_NO_HIT_INTENSITY).all()    # unknown, not an obstacle
    # ... and it ends exactly where the grid's free cells end along the ray.
    X, Y = cell_xy()
    along_ray, beside_ray = -Y, X                              # bearing -90 deg: along -y
    on_ray = (np.abs(beside_ray) < SPEC.resolution_m / 2) & (along_ray > 0.3)
    along = along_ray[on_ray & (result.cells != FREE)]
    assert ranges[0] == pytest.approx(along.min(), abs=2 * SPEC.resolution_m)


def _grid(value_of) -> np.ndarray:
    """Make a grid of SPEC whose cell values are value_of(x, y) (arrays of cell centres)."""
    X, Y = cell_xy()
    return value_of(X, Y).astype(np.int8)


@pytest.mark.parametrize('end, want_range, want_intensity', [
    # a ray that ends at an occupied cell: a hit at its distance
    (OCCUPIED, 2.0, SCAN_HIT_INTENSITY),
    (UNKNOWN, 2.0, SCAN_NO_HIT_INTENSITY),      # one that ends where the floor is no longer seen
])
def test_scan_of_a_hand_made_grid_tells_a_hit_from_unknown(end, want_range, want_intensity):
    cells = _grid(lambda x, y: np.where(np.hypot(x, y) < 2.0, FREE, end))
    scan = free_space_scan(cells, SPEC)
    np.testing.assert_allclose(scan.ranges_m, want_range, atol=SPEC.resolution_m)
    assert (scan.intensities == want_intensity).all()


def test_scan_rays_with_nothing_seen_are_nan_and_an_obstacle_at_the_feet_is_range_min():
    # Unknown from the start on the right half, an obstacle at the wearer's edge on the left half.
    cells = _grid(lambda x, y: np.where(y < 0, UNKNOWN, OCCUPIED))
    scan = free_space_scan(cells, SPEC, start_m=0.3)
    assert (
        np.isnan(scan.ranges_m[:85]).all()
        and (scan.intensities[:85] == SCAN_NO_HIT_INTENSITY).all())
    np.testing.assert_allclose(scan.ranges_m[95:], 0.3)
    assert (scan.intensities[95:] == SCAN_HIT_INTENSITY).all()


def test_degenerate_inputs_give_an_all_unknown_grid_and_a_nan_scan_with_a_reason():
    no_plane = run(np.full((MODEL.height, MODEL.width), 255, np.uint8), plane=None)
    assert not no_plane.ok and 'plane' in no_plane.reason
    assert (no_plane.cells == UNKNOWN).all()
    no_floor = run(np.zeros((MODEL.height, MODEL.width), np.uint8),
                   obstacles=np.array([[0.0, 0.5, 2.0]]))
    assert not no_floor.ok and not (no_floor.cells == FREE).any()
    wrong_size = run(np.zeros((480, 640), np.uint8))
    assert not wrong_size.ok and '1280x960' in wrong_size.reason
    # REP 117: no floor information, no measurement
    for result in (no_plane, no_floor, wrong_size):
        assert np.isnan(result.scan.ranges_m).all() and result.scan.ranges_m.shape == (181,)
        assert (result.scan.intensities == 0).all()


def test_inputs_are_not_modified():
    mask = render_mask(lambda x, y: (x > 0.5) & (x < 3.0) & (np.abs(y) < 1.0))
    pts = np.array([[0.0, 0.5, 2.0]])
    before_mask, before_pts, before_normal = mask.copy(), pts.copy(), PLANE.normal.copy()
    run(mask, obstacles=pts)
    np.testing.assert_array_equal(mask, before_mask)
    np.testing.assert_array_equal(pts, before_pts)
    np.testing.assert_array_equal(PLANE.normal, before_normal)


def _lookup_error_px(model, plane: FloorPlane, *, within_m: float = 30.0) -> float:
    """Largest distance between the cell -> pixel lookup and model.project, over cells in view."""
    T_fisheye_footprint = RIG.T_fisheye_depth @ footprint_transform(plane)
    u, v, in_view = (a[::3, ::3].ravel() for a in cell_pixels(model, T_fisheye_footprint, SPEC))
    X, Y = (a[::3, ::3].ravel() for a in cell_xy(SPEC))
    uv, valid = model.project(transform_points(T_fisheye_footprint,
                                               np.column_stack([X, Y, np.zeros(X.size)])))
    assert in_view.sum() > 0.3 * X.size
    assert not (in_view & ~valid).any()       # never claims a cell the model cannot see
    inside = valid & in_view & (np.hypot(X, Y) < within_m)
    return float(np.hypot(u[inside] - uv[inside, 0], v[inside] - uv[inside, 1]).max())


def test_the_cell_to_pixel_lookup_matches_the_equidistant_model():
    assert _lookup_error_px(MODEL, PLANE) < 0.3


def test_the_cell_to_pixel_lookup_matches_an_ocam_model():
    calib = paths.real_data('ocam_corridor_komatsu')
    files = sorted(calib.glob('calib_results*.txt')) if calib.is_dir() else []
    if not files:
        pytest.skip(f'real OCamCalib data not found in {calib}')
    d = rig_to_dict(RIG)
    lines = [ln.split() for ln in files[0].read_text().splitlines() if ln.strip()
             and not ln.startswith('#')]
    height, width = (int(float(x)) for x in lines[4][:2])
    d['fisheye'] = {'frame_id': 'fisheye_optical_frame', 'width': width, 'height': height,
                    'fov_deg': 185, 'model': 'ocam', 'ocam_file': files[0].name}
    model = fisheye_model(rig_from_dict(d, base_dir=calib).fisheye)
    assert _lookup_error_px(model, PLANE, within_m=10.0) < 0.5     # this lens: 470 px per radian
    assert _lookup_error_px(model, PLANE) < 1.5                    # at the rim, far away


def test_grid_spec_meets_the_contract_by_default():
    rows, cols = SPEC.shape
    ox, oy = SPEC.origin_xy
    assert SPEC.resolution_m <= 0.05
    assert (
        ox + cols * SPEC.resolution_m >= 15 and oy <= -10 and oy + rows * SPEC.resolution_m >= 10
    )


def test_grid_picture(tmp_path_factory):
    """Write the grid of a room with a doorway as a picture (x up, y left) to look at."""
    def room(x, y):
        return ((x < 4.0) & (np.abs(y) < 2.5)) | ((x >= 4.0) & (x < 9) & (np.abs(y) < 0.45))

    cells = run(render_mask(room)).cells
    view = np.full(cells.shape + (3,), 90, np.uint8)
    view[cells == FREE] = (255, 255, 255)
    view[cells == OCCUPIED] = (0, 0, 255)
    # rows: +x upwards; columns: +y to the left
    view = view.transpose(1, 0, 2)[::-1, ::-1]
    cv2.imwrite(str(tmp_path_factory.mktemp('grid') / 'free_space_grid_test.png'), view)
    assert (cells == FREE).sum() > 1000
