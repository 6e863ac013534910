# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Options of door detection, one group per stage.

The one source of thresholds, descriptions and ranges (node parameters `<group>.<name>`).
Distances are metres, angles degrees, colour distances CIE76 (Lab), shares 0..1.
"""
from __future__ import annotations

from dataclasses import dataclass

from guidance_nodes.options import group
from guidance_nodes.options import option


@dataclass(frozen=True)
class ViewSpec:
    """The vertical-preserving view: its size, angular extent and when its tables are rebuilt."""

    width_px: int = option(720, 'columns of the view (bearings around the floor normal)', low=16,
                           high=4096)
    height_px: int = option(480, 'rows of the view (elevation angles)', low=16, high=4096)
    azimuth_max_deg: float = option(90.0,
                                    'columns span +azimuth_max (left) .. -azimuth_max (right)',
                                    low=1.0, high=180.0)
    elevation_min_deg: float = option(-70.0, 'elevation of the bottom row', low=-90.0, high=0.0)
    elevation_max_deg: float = option(50.0, 'elevation of the top row', low=0.0, high=90.0)
    coarse_step_px: int = option(6,
                                 'the tables are projected every coarse_step_px and interpolated',
                                 low=1, high=64)
    rebuild_tilt_deg: float = option(
        0.5, "the view's tables are rebuilt when the floor plane turned more "
        'than this (a smaller turn reuses them)', low=0.0, high=10.0)


@dataclass(frozen=True)
class BoundaryOptions:
    """Where the floor seen from below ends in each view column."""

    close_px: int = option(
        9, 'holes in the floor this many rows tall (markers, reflections) are bridged, so '
        'a run does not stop early (1: none)', low=1, high=99)
    min_depression_deg: float = option(
        1.0, 'a boundary less than this below the horizon gives no distance', low=0.0, high=90.0
    )
    max_distance_m: float = option(10.0, 'boundary feet further than this are not used', low=0.0,
                                   high=100.0)


@dataclass(frozen=True)
class WallFootOptions:
    """
    The wall's foot from the image.

    The floor boundary carried up to the floor-wall junction, and straight walls fitted along it.
    """

    enabled: bool = option(True, "carry the mask's boundary up to the junction the image shows")
    max_gain_m: float = option(
        3.0, "the junction is looked for up to this much beyond the mask's boundary", low=0.0,
        high=20.0)
    floor_rows: int = option(6, "the floor's colour: the rows just below the mask's boundary",
                             low=1, high=50)
    floor_tolerance: float = option(
        24.0, "a pixel within this of the floor's colour (8-bit BGR, largest channel "
        'difference) is still floor', low=0.0, high=255.0)
    gap_rows: int = option(
        3, 'runs of other colour this short (grout, a mark on the floor; an odd count is '
        'taken as the next even one) do not end the floor', low=0, high=50)
    agree_cols: int = option(
        2, 'a column moves only when it moves like the columns this close (median)', low=1, high=10
    )
    agree_rows: int = option(2, '... within this many rows', low=0, high=100)
    reach_rows: int = option(
        10, "where the climb finds no junction the wall's foot may be this many rows beyond "
        "the mask's boundary (the wall check's reach)", low=0, high=200)
    fit_walls: bool = option(
        True, 'fit straight walls along the boundary (their distance bridges obstacles)'
    )
    max_walls: int = option(6, 'walls fitted per frame at most', low=0, high=50)
    min_wall_columns: int = option(24, 'a wall needs this many boundary columns near its line',
                                   low=2, high=2000)
    ransac_iterations: int = option(64, 'line samples per wall', low=1, high=10000)
    wall_tolerance_m: float = option(0.05, 'a boundary foot within this of the line is on it',
                                     low=0.0, high=1.0)
    wall_tolerance_rows: float = option(1.5,
                                        "plus this many view rows' worth of distance (far walls)",
                                        low=0.0, high=50.0)
    bridge_m: float = option(
        2.0, "gaps in a wall's support up to this long (along the wall) are spanned", low=0.0,
        high=20.0)


@dataclass(frozen=True)
class LineOptions:
    """World-vertical lines: view columns with edge support over a door post's span."""

    gradient_min: float = option(40.0, 'Sobel-x magnitude (max over B, G, R) counted as an edge',
                                 low=0.0, high=255.0)
    span_low_m: float = option(
        0.15, 'the span checked for edge support starts this high above the floor', low=0.0,
        high=3.0)
    span_high_m: float = option(1.85, '... and ends this high', low=0.0, high=3.0)
    min_score: float = option(0.7, "share of the span's rows with an edge", low=0.0, high=1.0)
    min_span_px: int = option(12, 'shorter spans (far away) are not trusted', low=1, high=1000)
    foot_window_px: int = option(
        4, 'the foot of a line: the nearest floor boundary this many columns close', low=0, high=50
    )
    min_separation_px: int = option(3, 'non-maximum suppression along the columns', low=0, high=50)
    min_seen: float = option(0.9, 'share of a span inside the fisheye for it to be scored',
                             low=0.0, high=1.0)


@dataclass(frozen=True)
class HypothesisOptions:
    """Two-line pairs and the floor boundary's wall check."""

    width_min_m: float = option(0.6, "narrowest door (jambs' feet apart)", low=0.0, high=5.0)
    width_max_m: float = option(1.9, 'widest door (double; see single_width_max_m)', low=0.0,
                                high=5.0)
    single_width_max_m: float = option(1.4, 'widest single door (and One-line region); a wider '
                                       'pair needs a line between the jambs', low=0.0, high=5.0)
    leaf_min_m: float = option(0.4, '... leaving each leaf this wide (a double door)', low=0.0,
                               high=2.0)
    max_distance_m: float = option(
        7.5, 'jambs further than this are no hypotheses (doors are counted to 8 m)', low=0.0,
        high=50.0)
    guess_slack: tuple[float, float] = option(
        (0.66, 1.6),
        'pairs whose first guess of the width is outside guess_slack x (width_min_m, width_max_m) '
        'are not fitted (the fit moves it by less than that)', low=0.0, high=10.0)
    fit_tolerance_scale: float = option(
        2.0, 'the wall line is fitted to boundary points within this many '
        'wall_tolerance_m of the first guess', low=0.0, high=20.0)
    fit_iterations: int = option(
        2, 'rounds of the wall fit (each refits the points near the last line)', low=1, high=10
    )
    fit_min_points: int = option(5, 'the wall fit needs this many boundary points near the line',
                                 low=2, high=1000)
    fit_min_share: float = option(0.5, '... and this share of the points it was given', low=0.0,
                                  high=1.0)
    jamb_clearance_px: int = option(
        2, "columns beside a jamb's own that belong to it (its edge is dilated): "
        'left out of the wall fit; its occluder check starts past them', low=0, high=20)
    margin_m: float = option(0.3, 'wall checked beside each jamb', low=0.05, high=2.0)
    margin_gap_m: float = option(0.05, 'the margins start this far outside each jamb', low=0.0,
                                 high=0.5)
    wall_tolerance_m: float = option(0.06,
                                     'boundary within this of the wall line is "on the wall"',
                                     low=0.0, high=1.0)
    wall_tolerance_rows: float = option(2.5,
                                        "plus this many view rows' worth of distance (far walls)",
                                        low=0.0, high=50.0)
    min_margin_on_wall: float = option(0.7, "share of a seen margin's columns on the wall line",
                                       low=0.0, high=1.0)
    min_margin_spread: float = option(
        0.5, 'a margin on the wall: its on-wall points span this share of it (points '
        'bunched at the jamb are a corner seen edge-on)', low=0.0, high=1.0)
    min_margin_behind: float = option(0.3,
                                      '... behind it: the pair stands out of the wall (wardrobe)',
                                      low=0.0, high=1.0)
    min_margin_front: float = option(0.8,
                                     '... on or in front of it: a recess, a pillar, an open leaf',
                                     low=0.0, high=1.0)
    min_margin_seen: float = option(0.5, 'a margin counts as seen when this share has a boundary',
                                    low=0.0, high=1.0)
    inside_inset: float = option(
        0.1,
        'share of the width left out inside each jamb when the boundary between them is checked',
        low=0.0, high=0.45)
    max_inside_in_front: float = option(
        0.1, 'share of the columns between the jambs in front of the wall', low=0.0, high=1.0
    )
    min_inside_seen: float = option(0.6, 'share of the columns between the jambs with a boundary',
                                    low=0.0, high=1.0)
    min_inside_on_wall: float = option(
        0.8, "'inner' pairs: share of the boundary between them on the line", low=0.0, high=1.0
    )
    max_incidence_deg: float = option(75.0, 'the wall seen more obliquely gives unreliable widths',
                                      low=0.0, high=90.0)
    bearing_error_px: float = option(1.0,
                                     "how well a jamb's column is known (sub-column bearings)",
                                     low=0.0, high=20.0)
    jamb_window_px: int = option(4, 'columns just outside a jamb checked for an occluder', low=0,
                                 high=50)
    max_along_error_m: float = option(
        0.1, 'pairs placed less precisely than this along the wall are not doors', low=0.0,
        high=5.0)
    wall_cover_px: int = option(
        6, 'a wall fitted along the boundary places a pair when it covers this many '
        'columns beyond both jambs', low=0, high=200)
    local_parallel_deg: float = option(
        10.0, "a line fitted near the pair's feet places it beside a covering wall "
        "only when within this of parallel to it (a recess\'s back wall is "
        'parallel; a line across the wall is a chord of its boundary)', low=0.0, high=90.0)


@dataclass(frozen=True)
class OneLineOptions:
    """One-line hypotheses (one jamb and a region to one side) and their verification."""

    enabled: bool = option(True, 'make and verify One-line hypotheses')
    max_hypotheses: int = option(
        8, 'One-line hypotheses verified in full per frame at most (best lines first; '
        'three times as many are screened on a coarse texture)', low=0, high=1000)
    assumed_width_m: float = option(
        0.9, "a door's width when its far end is not seen (its centre is placed "
        'that far along the wall, or as far as its region is seen)', low=0.3, high=2.0)
    max_unknown_width_m: float = option(
        1.1, 'a region whose far end is not seen is seen at most this wide (it is '
        'placed assumed_width_m wide)', low=0.3, high=3.0)
    reach_m: float = option(1.4, 'the region is looked for this far along the wall from the jamb',
                            low=0.3, high=3.0)
    inset_m: float = option(0.08,
                            'left out beside the jamb (its frame) when the region is measured',
                            low=0.0, high=0.5)
    check_m: float = option(0.45,
                            'the floor boundary in the door is checked this far from the jamb',
                            low=0.1, high=2.0)
    corner_gap_m: float = option(
        0.25, 'a jamb against a corner: the other wall meets this one within this', low=0.0,
        high=1.0)
    seed_m: float = option(0.2, "the region's colour: this much of the wall past the inset",
                           low=0.04, high=1.0)
    end_run_m: float = option(
        0.06, 'the region ends where this much of the wall in a row is not its colour', low=0.02,
        high=0.5)
    min_visible_m: float = option(0.35, 'the region is seen at least this wide', low=0.05,
                                  high=2.0)
    cross_ratio_tolerance_m: float = option(
        0.12, 'the cross-ratio height at the jamb (from its foot in the image) '
        'and the height measured on the wall agree within this', low=0.0, high=1.0)
    floor_contact_m: float = option(
        0.06, "the region's lowest rows are at most this far above the floor", low=0.0, high=1.0
    )
    contact_share: float = option(
        0.6, '... a row counts when this share of its region columns has its colour', low=0.0,
        high=1.0)
    aspect: tuple[float, float] = option((1.4, 6.5),
                                         "height / width of the region's oriented bounding box",
                                         low=0.5, high=20.0)
    max_tilt_deg: float = option(8.0, 'the oriented bounding box stands upright within this',
                                 low=0.0, high=45.0)
    score_factor: float = option(
        0.9, 'One-line doors score this share of their verification (Two-line first)', low=0.0,
        high=1.0)


@dataclass(frozen=True)
class VerifyOptions:
    """Two-line verification on the wall's fronto-parallel texture."""

    # the texture
    texture_step_m: float = option(0.02, 'resolution of the fronto-parallel wall texture',
                                   low=0.005, high=0.2)
    texture_top_m: float = option(2.6, 'the texture reaches this high', low=1.0, high=5.0)
    margin_m: float = option(0.3, 'wall beside each jamb compared with the door', low=0.05,
                             high=2.0)
    margin_gap_m: float = option(0.08, 'left out next to the jamb (frames, shadows)', low=0.0,
                                 high=0.5)
    floor_strip_m: tuple[float, float] = option((0.02, 0.12),
                                                'floor sampled this far in front of the wall',
                                                low=0.0, high=1.0)
    # the region between the jambs
    inset_m: float = option(0.08, 'left out inside each jamb', low=0.0, high=0.5)
    reveal_depth_m: float = option(0.08, 'depth of the reveal a panel sits back in the wall',
                                   low=0.0, high=0.5)
    min_visible_width_m: float = option(
        0.3, 'the door between the insets is at least this wide (else too oblique to verify)',
        low=0.0, high=2.0)
    min_seen_share: float = option(0.98,
                                   "of the door's pixels up to door_height_min_m in the fisheye",
                                   low=0.0, high=1.0)
    colour_rows_m: tuple[float, float] = option((0.4, 1.7), "heights whose colour is the door's",
                                                low=0.0, high=3.0)
    # the top edge
    door_height_min_m: float = option(1.9, 'lowest top edge of a door', low=0.5, high=4.0)
    door_height_max_m: float = option(2.25, 'highest top edge of a door', low=0.5, high=4.0)
    top_edge_search_m: tuple[float, float] = option((1.6, 2.5),
                                                    'the top edge is the strongest step between '
                                                    'these heights', low=0.0, high=5.0)
    min_row_seen: float = option(0.9,
                                 'share of a row inside the fisheye for a top edge against it',
                                 low=0.0, high=1.0)
    min_top_step: float = option(7.0, "CIE76 step of the rows' colour at the top edge", low=0.0,
                                 high=100.0)
    top_band_m: float = option(0.12, 'bands compared above and below a candidate top edge',
                               low=0.02, high=1.0)
    top_trim_m: float = option(0.04,
                               "... the band below may start up to this lower (a frame's trim)",
                               low=0.0, high=0.5)
    top_edge_gap_m: float = option(0.02,
                                   'the bands of the sharpness check start this far from the edge',
                                   low=0.0, high=0.5)
    top_edge_search_rows: int = option(
        3, 'the sharp step is looked for within this many rows of the edge', low=0, high=50
    )
    top_edge_rows_apart: int = option(2, 'the sharp step: between rows this far apart', low=1,
                                      high=20)
    top_edge_step_share: float = option(0.5,
                                        '... at least this share of the step between the bands',
                                        low=0.0, high=1.0)
    min_top_edge_share: float = option(0.7,
                                       "share of the door's columns with that step at the edge",
                                       low=0.0, high=1.0)
    # the wall above and beside it
    above_rows_m: tuple[float, float] = option((0.04, 0.25),
                                               'the wall above: heights above the top edge',
                                               low=0.0, high=1.0)
    min_above_row_seen: float = option(0.8,
                                       'share of a row above inside the fisheye for it to count',
                                       low=0.0, high=1.0)
    min_above_seen_m: float = option(0.08,
                                     'wall seen above the top edge (rows within the fisheye)',
                                     low=0.0, high=1.0)
    top_rows_m: tuple[float, float] = option((0.06, 0.25),
                                             "the door's top: heights below the top edge",
                                             low=0.0, high=1.0)
    min_wall_contrast: float = option(8.0, 'CIE76 distance door <-> wall, at least on one side',
                                      low=0.0, high=100.0)
    above_contrast_share: float = option(
        0.75, '... and above its top edge this share of it (in bright light the wall above and the'
        " door's top wash out alike; the top edge itself must still be sharp)", low=0.0, high=1.0)
    beside_rows_m: tuple[float, float] = option((0.08, 0.25),
                                                'the wall beside continues past the top edge: '
                                                'heights below and above it compared', low=0.0,
                                                high=1.0)
    side_rows_m: tuple[float, float] = option((0.1, 1.8),
                                              'the wall beside compared with the door at these '
                                              'heights (up to the top edge)', low=0.0, high=3.0)
    min_side_columns: int = option(3, 'a side of the door needs this many texture columns', low=1,
                                   high=100)
    min_side_seen: float = option(0.8, "share of a side's rows inside the fisheye for it to count",
                                  low=0.0, high=1.0)
    min_side_contrast_share: float = option(
        0.5, 'the weaker side differs by this share of min_wall_contrast '
        "(else the door's colour continues beside a jamb)", low=0.0, high=1.0)
    # the region's body
    body_bottom_m: float = option(0.04,
                                  "rows checked from here (a window's sill is far higher) ...",
                                  low=0.0, high=1.0)
    body_top_gap_m: float = option(0.1, "... up to this below the top edge (a frame's head trim)",
                                   low=0.0, high=1.0)
    colour_tolerance: float = option(16.0, "CIE76 distance from its row's colour still 'door'",
                                     low=0.0, high=100.0)
    min_row_share: float = option(0.75, 'each row from the floor to the top: share of door colour',
                                  low=0.0, high=1.0)
    min_row_contrast_share: float = option(
        0.5, "a row differs from the wall's at its height by this share of min_wall_contrast ...",
        low=0.0, high=1.0)
    min_distinct_rows: float = option(
        0.95, '... in this share of the rows (the region reaches the floor)', low=0.0, high=1.0
    )
    body_band_m: float = option(0.06, 'bands compared for jumps of colour inside the region',
                                low=0.02, high=1.0)
    max_body_step: float = option(10.0,
                                  'CIE76: a larger jump between bands is not one region (a sill)',
                                  low=0.0, high=100.0)
    # the floor-wall junction
    wall_foot_m: tuple[float, float] = option((0.02, 0.08), "the wall's foot beside the door ...",
                                              low=0.0, high=1.0)
    min_junction_contrast: float = option(
        5.0, '... differs from the floor just in front of it by this (CIE76)', low=0.0, high=100.0
    )
    wall_above_foot_m: tuple[float, float] = option(
        (0.12, 0.4), 'a wall within min_wall_contrast of the floor here shows no junction: '
        "with both sides so, the door's own foot must", low=0.0, high=2.0)
    # the verdict
    dark_lightness_max: float = option(
        25.0, "L* below which the region is 'dark' (an opening or a dark panel)", low=0.0,
        high=100.0)
    score_contrast_scale: float = option(
        3.0, 'contrast counts fully in the score at this many min_wall_contrast', low=0.1,
        high=100.0)


@dataclass(frozen=True)
class DoorOptions:
    """Door detection: its stages' options and what the detector itself decides."""

    view: ViewSpec = group(ViewSpec)
    boundary: BoundaryOptions = group(BoundaryOptions)
    wall_foot: WallFootOptions = group(WallFootOptions)
    lines: LineOptions = group(LineOptions)
    hypotheses: HypothesisOptions = group(HypothesisOptions)
    verify: VerifyOptions = group(VerifyOptions)
    one_line: OneLineOptions = group(OneLineOptions)
    door_thickness_m: float = option(
        0.12, 'thickness reported for a door (wall thickness); the centre sits mid-wall', low=0.0,
        high=1.0)
    nms_distance_m: float = option(0.4, 'verified doors closer than this: keep the best', low=0.0,
                                   high=5.0)
    max_column_overlap: float = option(
        0.25, 'verified doors sharing more than this share of their view columns: '
        'keep the best (one opening seen on two walls)', low=0.0, high=1.0)
    max_hypotheses: int = option(
        24, 'Two-line verifications per frame at most (best line pairs first)', low=0, high=10000
    )
    min_camera_height_m: float = option(0.05, 'a plane that puts the camera lower gives no doors',
                                        low=0.0, high=3.0)


__all__ = ['BoundaryOptions', 'DoorOptions', 'HypothesisOptions', 'LineOptions', 'OneLineOptions',
           'VerifyOptions', 'ViewSpec', 'WallFootOptions']
