# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Options of stage 2, one group per step of the pipeline (see expander.py for the order)."""
from __future__ import annotations

from dataclasses import dataclass

from guidance_nodes.image_check import ImageCheckOptions
from guidance_nodes.options import group
from guidance_nodes.options import option


@dataclass(frozen=True)
class GeometryOptions:
    """The working grid and the horizon: which pixels can be floor at all."""

    work_scale: int = option(2, 'process the fisheye image at 1/work_scale', low=1, high=8)
    horizon_margin_deg: float = option(
        1.0, 'floor rays point at least this far below the horizon (deg)', low=0.0, high=45.0
    )
    below_horizon_fraction: float = option(
        0.5, "share of a superpixel's pixels that must be below the horizon", low=0.0, high=1.0
    )


@dataclass(frozen=True)
class SuperpixelOptions:
    """SEEDS superpixels over the working image (OpenCV ximgproc)."""

    count: int = option(800, 'SEEDS superpixels asked for', low=16, high=20000)
    levels: int = option(3, 'SEEDS block levels', low=1, high=10)
    prior: int = option(2, 'SEEDS boundary smoothness', low=0, high=5)
    histogram_bins: int = option(5, "SEEDS's own colour histogram bins", low=1, high=32)
    iterations: int = option(1, 'SEEDS iterations per frame', low=1, high=20)


@dataclass(frozen=True)
class ColourOptions:
    """
    Colour bins and histograms.

    Hue-Saturation, and brightness (with a coarse tint) for greyish pixels.
    """

    hue_bins: int = option(16, 'hue bins of a chromatic pixel', low=1, high=64)
    saturation_bins: int = option(8, 'saturation bins of a chromatic pixel', low=1, high=32)
    achromatic_value_bins: int = option(
        8, 'brightness bins for greyish pixels (0: plain H-S, as the paper)', low=0, high=32
    )
    achromatic_saturation_max: int = option(
        40, "below this saturation (0..255) a pixel's hue is unstable", low=0, high=255
    )
    achromatic_value_min: int = option(40, '... and below this brightness (0..255)', low=0,
                                       high=255)
    achromatic_tint_bins: int = option(
        4, 'greyish pixels with some saturation keep this coarse a hue (0: off)', low=0, high=16
    )
    achromatic_tint_saturation_min: int = option(24,
                                                 '... the saturation (0..255) they need for it',
                                                 low=0, high=255)
    bin_smoothing: float = option(0.15, "share of a bin's count spread to each neighbouring bin "
                                  '(a shadow shifts brightness and saturation by a bin or so)',
                                  low=0.0, high=0.33)
    sharp_contrast: bool = option(True,
                                  'compare with what is surely not floor on unsmoothed histograms')


@dataclass(frozen=True)
class SeedOptions:
    """
    The seed and its reference histograms.

    The seed is the depth floor seen by the fisheye; the reference histograms are taken from it.
    """

    stride_px: int = option(8, "every n-th depth floor pixel, projected, bounds the seed's box",
                            low=1, high=64)
    min_fraction: float = option(0.5, 'share of a superpixel the seed must cover', low=0.0,
                                 high=1.0)
    max_references: int = option(64, 'reference histograms at most (the largest seed superpixels)',
                                 low=1, high=4096)


@dataclass(frozen=True)
class GrowingOptions:
    """Region growing over superpixels from the seed, and the per-pixel colour test inside them."""

    similarity_min: float = option(0.70,
                                   'Bhattacharyya coefficient to a reference histogram, at least',
                                   low=0.0, high=1.0)
    adaptive_slack: float = option(0.05,
                                   "... or as alike as the seed's superpixels are to each other, "
                                   'less this (0: off)', low=0.0, high=1.0)
    similarity_cap: float = option(0.92, '... but never more than this', low=0.0, high=1.0)
    neighbour_similarity_min: float = option(0.80,
                                             'or this close to the floor neighbour admitting it',
                                             low=0.0, high=1.0)
    neighbour_reference_min: float = option(0.50, '... while still this close to a reference',
                                            low=0.0, high=1.0)
    value_ratio: float = option(1.25,
                                "brightness (V) within the seed's range widened by this factor",
                                low=1.0, high=10.0)
    neighbour_value_ratio: float = option(1.08,
                                          '... or this close to the floor neighbour admitting it',
                                          low=1.0, high=10.0)
    contrast_margin: float = option(
        -0.1, 'similarity to the seed minus that to above the horizon, at least (-1: off)',
        low=-1.0, high=1.0)
    pixel_support_min: float = option(0.002,
                                      "a floor pixel's colour bin holds this share of a reference "
                                      '(0: off)', low=0.0, high=1.0)
    strict_support_min: float = option(0.02,
                                       '... the stricter share for pixels of refused superpixels '
                                       '(border completion, border band)', low=0.0, high=1.0)


@dataclass(frozen=True)
class FloodOptions:
    """
    The floor and what is surely not floor compete for every superpixel.

    They compete by the smallest largest step (superpixel_flood): the floor follows its gradual
    change toward the rim, the step at a wall decides.
    """

    enabled: bool = option(
        True, 'flood the superpixel graph from both sides; what the floor claims joins'
    )
    similarity_step: float = option(0.80,
                                    "a gradual step: neighbours' histograms this alike at least",
                                    low=0.0, high=1.0)
    value_step: float = option(1.08, '... and their brightness within this ratio', low=1.0,
                               high=10.0)
    pixel_chroma_max: float = option(
        0.06, "... and their pixels that of the superpixel's nearest reference "
        '(L1; a pixel is noisier than a mean)', low=0.0, high=2.0)
    falloff: bool = option(
        True, "take the floor's smooth fall-off toward the rim (vignetting, light) out of "
        'the brightness steps, fitted to the grown floor')
    chroma_max: float = option(
        0.04, 'what the floor reaches keeps the chromaticity (b, g, r over their sum) of '
        'a reference superpixel this closely (L1): light and vignetting change brightness, '
        'not colour', low=0.0, high=2.0)
    max_floor_step: float = option(1.0, 'the floor takes steps up to this many gradual steps',
                                   low=0.0,
                                   high=100.0)
    marker_contrast: float = option(
        0.15, 'grown floor this much more like the seed than like what lies above '
        'the horizon floods as floor too', low=-1.0, high=1.0)
    marker_margin: float = option(
        0.5, 'what the floor reaches by this many gradual steps less than the other '
        'side marks floor for the watershed', low=0.0, high=100.0)


@dataclass(frozen=True)
class WatershedOptions:
    """Where colour is ambiguous (floor as alike to the walls as to the seed), the edge decides."""

    enabled: bool = option(True, 'keep what a seed-against-not-floor watershed gives the seed')
    contrast: float = option(
        0.15, 'ambiguous: similarity to the seed minus that to above the horizon, below this',
        low=-1.0, high=1.0)
    near_m: float = option(
        0.85, 'grown floor this near the wearer (m, along the floor) floods as floor too (0: off)',
        low=0.0, high=20.0)
    blur_px: int = option(2, 'smooth first: thin grout lines must not beat the wall edge (0: off)',
                          low=0, high=10)


@dataclass(frozen=True)
class FarAheadOptions:
    """
    The floor far ahead, where superpixels span the floor and the wall.

    Border completion, far markers, far pockets.
    """

    min_m: float = option(2.0,
                          'at least this far ahead (m, along the view direction; 0: anywhere)',
                          low=0.0, high=50.0)
    cone_deg: float = option(20.0, "within this bearing of the camera's view direction (deg)",
                             low=0.0, high=90.0)


@dataclass(frozen=True)
class FarMarkerOptions:
    """
    Grown floor far ahead that the first flood lost floods again as floor.

    The first flood loses it beyond a lamp's bright band.
    """

    enabled: bool = option(True, 'flood again from lost far floor (needs the watershed)')
    contrast: float = option(
        0.06, 'it tells the seed from what lies above the horizon this well at least', low=-1.0,
        high=1.0)
    value_ratio: tuple[float, float] = option(
        (0.9, 1.3), "its brightness over the seed's median, low and high", low=0.0, high=10.0)
    max_m: float = option(8.0,
                          'up to this far (m): further, superpixels span the floor and the wall',
                          low=0.0, high=50.0)
    share: float = option(0.95, "the share of its superpixel's pixels that must lie in that range",
                          low=0.0, high=1.0)
    lost_share: float = option(0.4,
                               '... and that the first flood lost (only lost floor floods again)',
                               low=0.0, high=1.0)


@dataclass(frozen=True)
class BorderCompletionOptions:
    """
    Refused superpixels on the floor's border far ahead give their floor-coloured pixels.

    Those on the watershed's floor side.
    """

    enabled: bool = option(True, 'complete the floor border far ahead (needs the watershed)')
    similarity_min: float = option(0.5, '... superpixels at least this close to a reference',
                                   low=0.0, high=1.0)
    rings: int = option(3, '... ring after ring of superpixels, at most this many', low=1, high=20)
    pass_share: float = option(0.5,
                               '... the next ring when this share of a ring superpixel joined',
                               low=0.0, high=1.0)


@dataclass(frozen=True)
class BorderBandOptions:
    """
    A thin band of floor-coloured pixels along the grown floor's border joins it.

    (Superpixel borders.)
    """

    enabled: bool = option(True, 'join the floor-coloured band along the border')
    band_px: int = option(2, '... this wide (working pixels)', low=1, high=20)


@dataclass(frozen=True)
class PocketOptions:
    """What a pocket of not-floor must look like to join (shadow pockets and far pockets)."""

    value_ratio: tuple[float, float] = option((0.4, 1.6),
                                              "its brightness over the floor's, low and high",
                                              low=0.0, high=10.0)
    chroma_max: float = option(
        0.03, "its chromaticity (b, g, r over their sum) this close to the floor's (L1)", low=0.0,
        high=2.0)
    max_fraction: float = option(0.05, 'up to this share of the working image each', low=0.0,
                                 high=1.0)


@dataclass(frozen=True)
class ShadowPocketOptions:
    """
    The wearer's shadow (or a lamp's highlight) near the feet.

    It is enclosed by floor and the wearer.
    """

    enabled: bool = option(True, 'join enclosed pockets of the floor colour near the wearer')
    near_m: float = option(1.5, '... within this range (m along the floor)', low=0.0, high=20.0)
    open_share: float = option(
        0.15, '... at most this share of their border open (not floor nor the wearer)', low=0.0,
        high=1.0)


@dataclass(frozen=True)
class FarPocketOptions:
    """
    A lamp's bright band across the floor far ahead.

    A pocket of the floor's colour between floor.
    """

    enabled: bool = option(True,
                           'join such pockets on the watershed floor side (needs the watershed)')
    open_share: float = option(
        0.4, '... at most this share of their border open (it spans the corridor)', low=0.0,
        high=1.0)


@dataclass(frozen=True)
class HoleOptions:
    """
    Refused pockets wholly inside the floor, free of obstacles (off by default).

    On the bags they are mostly small objects the depth camera cannot see.
    """

    enabled: bool = option(False, 'fill enclosed holes of the floor')
    max_fraction: float = option(0.002, '... up to this share of the working image each', low=0.0,
                                 high=1.0)


@dataclass(frozen=True)
class NotFloorOptions:
    """
    What the depth camera says is no floor.

    Obstacles, the floor under them, and the wearer's body.
    """

    obstacle_dilate_px: int = option(
        2, 'grow seen obstacles and the floor under them (working pixels)', low=0, high=20
    )
    obstacle_min_height_m: float = option(
        0.07, 'obstacle points lower than this above the plane are ignored (m)', low=0.0, high=2.0
    )
    body_radius_m: float = option(
        0.12, 'the wearer, a cylinder behind the rig that hides the floor (m; 0: off)', low=0.0,
        high=1.0)
    body_offset_m: float = option(0.18, "its axis this far behind the camera's foot point (m)",
                                  low=0.0, high=1.0)


@dataclass(frozen=True)
class AreaOptions:
    """The floor areas A1 (depth floor) and A2 (expanded floor)."""

    max_distance_m: float = option(20.0, 'floor beyond this range is not counted in A1/A2 (m)',
                                   low=0.0, high=1000.0)
    stride_px: int = option(4, 'A1 from every n-th depth pixel (its footprint varies smoothly)',
                            low=1, high=64)


@dataclass(frozen=True)
class ExpansionOptions:
    """Stage 2's options, one group per step."""

    image_check: ImageCheckOptions = group(ImageCheckOptions)
    geometry: GeometryOptions = group(GeometryOptions)
    superpixels: SuperpixelOptions = group(SuperpixelOptions)
    colour: ColourOptions = group(ColourOptions)
    seed: SeedOptions = group(SeedOptions)
    not_floor: NotFloorOptions = group(NotFloorOptions)
    growing: GrowingOptions = group(GrowingOptions)
    flood: FloodOptions = group(FloodOptions)
    watershed: WatershedOptions = group(WatershedOptions)
    far_ahead: FarAheadOptions = group(FarAheadOptions)
    far_markers: FarMarkerOptions = group(FarMarkerOptions)
    border_completion: BorderCompletionOptions = group(BorderCompletionOptions)
    border_band: BorderBandOptions = group(BorderBandOptions)
    pockets: PocketOptions = group(PocketOptions)
    shadow_pockets: ShadowPocketOptions = group(ShadowPocketOptions)
    far_pockets: FarPocketOptions = group(FarPocketOptions)
    holes: HoleOptions = group(HoleOptions)
    areas: AreaOptions = group(AreaOptions)


__all__ = ['AreaOptions', 'BorderBandOptions', 'BorderCompletionOptions', 'ColourOptions',
           'ExpansionOptions',
           'FarAheadOptions', 'FarMarkerOptions', 'FarPocketOptions', 'FloodOptions',
           'GeometryOptions',
           'GrowingOptions', 'HoleOptions', 'NotFloorOptions', 'PocketOptions', 'SeedOptions',
           'ShadowPocketOptions',
           'SuperpixelOptions', 'WatershedOptions']
