# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The floor's colours, learnt from the seed.

Reference histograms and what they say of every superpixel.
"""
from __future__ import annotations

from dataclasses import dataclass

from guidance_nodes.floor_expansion.colour_bins import label_histograms
from guidance_nodes.floor_expansion.colour_bins import majority
from guidance_nodes.floor_expansion.colour_bins import per_bin
from guidance_nodes.floor_expansion.colour_bins import similarities
from guidance_nodes.floor_expansion.colour_bins import smooth_histograms
from guidance_nodes.floor_expansion.expansion_options import ExpansionOptions
from guidance_nodes.floor_expansion.superpixels import Superpixels
import numpy as np

# The seed's brightness range: these percentiles of its pixels' HSV value (and the median).
SEED_VALUE_PERCENTILES = (2, 50, 98)
# How alike the seed's superpixels typically are: this percentile of their best likeness to
# another.
TYPICAL_LIKENESS_PERCENTILE = 10
# Fewer reference superpixels than this say nothing of how alike they typically are.
MIN_REFERENCES_TO_ADAPT = 3
# A superpixel is surely not floor when this share of its pixels is (above the horizon, obstacles).
SURELY_NOT_SHARE = 0.95


@dataclass(frozen=True, eq=False)
class ColourModel:
    """What the seed's colours say of one frame's superpixels (L of them) and pixels."""

    is_seed: np.ndarray        # (L,) superpixels the seed covers (below the horizon)
    # (R, n_bins) histograms of the seed's pixels in its largest superpixels
    references: np.ndarray
    similarity: np.ndarray     # (L,) best Bhattacharyya coefficient to a reference
    similarity_min: float      # what a superpixel needs of it (learnt from the seed)
    seed_median: float         # the seed pixels' median brightness (HSV value)
    # (L,) brightness within the seed's range, and not more like the walls
    value_ok: np.ndarray
    contrast: np.ndarray       # (L,) similarity minus that to what is surely not floor
    colour_ok: np.ndarray      # (h, w) pixels of a colour the references hold (pixel_support_min)
    colour_strict: np.ndarray  # (h, w) ... and hold well (strict_support_min)

    @property
    def start(self) -> np.ndarray:
        """(L,) seed superpixels like a reference: region growing starts from them."""
        return self.is_seed & (self.similarity >= self.similarity_min)


def pick_references(is_seed: np.ndarray, area: np.ndarray, max_references: int) -> np.ndarray:
    """
    Pick the seed superpixels whose histograms serve as references.

    The largest, up to max_references.
    """
    idx = np.flatnonzero(is_seed)
    if len(idx) > max_references:
        idx = idx[np.argsort(area[idx])[::-1][:max_references]]
    return idx


def learnt_similarity_min(seed_cross: np.ndarray, options: ExpansionOptions) -> float:
    """
    Learn the similarity a superpixel needs from how alike the seed's superpixels are.

    seed_cross (R, R): each reference superpixel against every reference histogram. A
    uniform floor (its superpixels alike, as 0.95) asks as much of a candidate (less
    adaptive_slack); a varied one (planks, grass) falls back to similarity_min.
    """
    o = options.growing
    if o.adaptive_slack <= 0 or len(seed_cross) < MIN_REFERENCES_TO_ADAPT:
        return o.similarity_min
    others = seed_cross.copy()
    np.fill_diagonal(others, -1.0)   # leave each one out
    typical = float(np.percentile(others.max(axis=1), TYPICAL_LIKENESS_PERCENTILE))
    return float(np.clip(typical - o.adaptive_slack, o.similarity_min, o.similarity_cap))


def non_floor_similarity(sp: Superpixels, surely_not: np.ndarray, valid: np.ndarray,
                         max_references: int) -> np.ndarray:
    """
    Return each superpixel's best Bhattacharyya coefficient to superpixels surely not floor.

    Those are wholly above the horizon or on seen obstacles, inside the image circle.
    """
    negatives = np.flatnonzero((sp.share(surely_not & valid) > SURELY_NOT_SHARE))
    if len(negatives) == 0:
        return np.zeros(sp.count)
    keep = np.linspace(0, len(negatives) - 1, min(len(negatives), max_references))
    negatives = negatives[keep.astype(int)]
    return similarities(sp.sharp_roots, sp.sharp_roots[negatives]).max(axis=1)


def colour_model(sp: Superpixels, seeds: np.ndarray, allowed: np.ndarray, horizon: np.ndarray,
                 seen: np.ndarray,
                 valid: np.ndarray, options: ExpansionOptions) -> ColourModel | None:
    """
    Learn the floor's colours from the seed pixels.

    None when the seed covers no allowed superpixel.

    allowed: superpixels mostly below the horizon and free of obstacles; horizon: pixels below it;
    seen: pixels of seen obstacles; valid: pixels inside the image circle.
    """
    o = options.growing
    is_seed = (sp.share(seeds) >= options.seed.min_fraction) & allowed
    if not np.any(is_seed):
        return None
    # References from the seed's own pixels only: a seed superpixel that straddles the foot
    # of an obstacle must not make the obstacle's colour a floor colour.
    picked = pick_references(is_seed, sp.area, options.seed.max_references)
    at = np.flatnonzero(seeds)
    references = label_histograms(sp.bins.ravel()[at], sp.labels.ravel()[at], sp.count,
                                  sp.n_bins)[picked]
    cross = similarities(sp.roots, np.sqrt(smooth_histograms(references, options.colour)))
    similarity = cross.max(axis=1)
    lo, seed_median, hi = np.percentile(sp.value_image.ravel()[at], SEED_VALUE_PERCENTILES)
    value_ok = (sp.value >= lo / o.value_ratio) & (sp.value <= hi * o.value_ratio)
    # What lies above the horizon is certainly not floor (walls, doors, ceiling): a
    # superpixel below it that looks more like those than like the seed is no floor.
    contrast = similarity - non_floor_similarity(sp, ~horizon | seen, valid,
                                                 options.seed.max_references)
    if o.contrast_margin > -1:
        value_ok &= contrast >= o.contrast_margin
    support = references.max(axis=0)
    return ColourModel(
        is_seed=is_seed, references=references, similarity=similarity,
        similarity_min=learnt_similarity_min(cross[picked], options),
        seed_median=float(seed_median),
        value_ok=value_ok, contrast=contrast,
        colour_ok=majority(per_bin(sp.bins, support >= o.pixel_support_min)),
        # A stricter per-pixel colour test for pixels of refused superpixels (their floor part).
        colour_strict=majority(per_bin(sp.bins, support >= o.strict_support_min)))


__all__ = ['ColourModel', 'colour_model', 'learnt_similarity_min', 'non_floor_similarity',
           'pick_references']
