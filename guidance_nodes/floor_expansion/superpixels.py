# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""SEEDS superpixels of the working image, their colour histograms, brightness and adjacency."""
from __future__ import annotations

from dataclasses import dataclass
import time

import cv2
from guidance_nodes.floor_expansion.colour_bins import colour_bins
from guidance_nodes.floor_expansion.colour_bins import label_histograms
from guidance_nodes.floor_expansion.colour_bins import smooth_histograms
from guidance_nodes.floor_expansion.expansion_options import ExpansionOptions
from guidance_nodes.floor_expansion.expansion_options import SuperpixelOptions
from guidance_nodes.floor_expansion.working_grid import WorkingGrid
import numpy as np

# Working pixels at the image circle's rim left out of the superpixels' descriptors.
RIM_PX = 2
# Means that need no more (chromaticity, the angle off the axis) are taken on every n-th pixel and
# row.
MEAN_STEP_PX = 2


@dataclass(frozen=True, eq=False)
class Superpixels:
    """One image's superpixels and what region growing needs of them."""

    labels: np.ndarray       # (h, w) int32
    count: int
    area: np.ndarray         # (L,) pixels inside the image circle (at least 1)
    bins: np.ndarray         # (h, w) colour bin of every pixel
    n_bins: int
    # (L, n_bins) square roots of the normalised colour histograms, smoothed
    roots: np.ndarray
    # (L, n_bins) the same unsmoothed (to tell floor from what is surely not)
    sharp_roots: np.ndarray
    value_image: np.ndarray  # (h, w) uint8 HSV value (brightness)
    value: np.ndarray        # (L,) mean brightness
    # (L, 3) chromaticity: mean b, g, r over their sum (brightness left out)
    chroma: np.ndarray
    off_axis2: np.ndarray    # (L,) mean squared angle of its rays off the optical axis (rad^2)
    small: np.ndarray        # (h, w, 3) the working-resolution BGR image
    starts: np.ndarray       # (L + 1,) CSR adjacency of the superpixels (see adjacency)
    neighbours: np.ndarray
    prepare_ms: float = 0.0  # what computing all this took
    recipe: tuple = ()       # the options they were made with (superpixel_recipe)

    def share(self, mask: np.ndarray) -> np.ndarray:
        """
        Return the share of each superpixel's pixels (inside the image circle) in mask.

        The mask is (h, w) bool, itself inside the image circle.
        """
        return np.bincount(self.labels.ravel()[mask.ravel()], minlength=self.count) / self.area


def superpixel_recipe(options: ExpansionOptions) -> tuple:
    """
    Return the options superpixels depend on.

    Superpixels made with other ones do not fit this expander.
    """
    return options.geometry.work_scale, options.superpixels, options.colour


class SuperpixelEngine:
    """SEEDS superpixels for one image size (the OpenCV object is built once and reused)."""

    def __init__(self, width: int, height: int, options: SuperpixelOptions) -> None:
        self.options = options
        self._seeds = cv2.ximgproc.createSuperpixelSEEDS(
            width, height, 3, options.count, options.levels, options.prior, options.histogram_bins,
            False)

    def labels(self, image: np.ndarray) -> tuple[np.ndarray, int]:
        """Label a 3-channel uint8 image of this engine's size: (h, w) int32 and their count."""
        self._seeds.iterate(image, self.options.iterations)
        return self._seeds.getLabels(), int(self._seeds.getNumberOfSuperpixels())


def adjacency(labels: np.ndarray, n_labels: int) -> tuple[np.ndarray, np.ndarray]:
    """
    CSR adjacency of superpixels (4-neighbouring pixels with different labels).

    (starts, neighbours).
    """
    flat = labels.ravel()
    w = labels.shape[1]
    right = np.flatnonzero(labels[:, :-1] != labels[:, 1:])
    right += right // (w - 1)          # index of the left pixel in the whole image
    down = np.flatnonzero(labels[:-1] != labels[1:])
    a = np.concatenate([flat[right], flat[down]]).astype(np.int64)
    b = np.concatenate([flat[right + 1], flat[down + w]]).astype(np.int64)
    touching = np.zeros(n_labels * n_labels, bool)
    touching[a * n_labels + b] = True
    touching[b * n_labels + a] = True
    src, dst = np.nonzero(touching.reshape(n_labels, n_labels))
    return np.searchsorted(src, np.arange(n_labels + 1)), dst


def touching(selected: np.ndarray, starts: np.ndarray, neighbours: np.ndarray) -> np.ndarray:
    """Superpixels adjacent to a selected one (CSR adjacency)."""
    src = np.repeat(np.arange(len(starts) - 1), np.diff(starts))
    out = np.zeros(len(selected), bool)
    out[neighbours[selected[src]]] = True
    return out


def mean_chromaticity(small: np.ndarray, flat_labels: np.ndarray, count: int) -> np.ndarray:
    """
    Return (count, 3) each label's mean b, g, r over their sum.

    Equal thirds for a black or empty one; from every other pixel of every other row (a mean over a
    superpixel's ~100 of them: a quarter of the work).
    """
    h, w = small.shape[:2]
    labels = flat_labels.reshape(h, w)[::MEAN_STEP_PX, ::MEAN_STEP_PX].ravel()
    pixels = small[::MEAN_STEP_PX, ::MEAN_STEP_PX].reshape(-1, 3)
    sums = np.stack([np.bincount(labels, weights=pixels[:, k], minlength=count) for k in range(3)],
                    axis=1)
    total = sums.sum(axis=1, keepdims=True)
    return np.where(total > 0, sums / np.maximum(total, 1e-9), 1.0 / 3.0)


class SuperpixelMaker:
    """Make the Superpixels of one rig's fisheye images (prepare's work)."""

    def __init__(self, grid: WorkingGrid, options: ExpansionOptions) -> None:
        self.grid = grid
        self.options = options
        h, w = grid.shape
        # SEEDS runs over the columns the image circle spans (nothing outside it is floor).
        cols = np.flatnonzero(grid.valid.any(axis=0))
        self._columns = (int(cols[0]), int(cols[-1]) + 1) if len(cols) else (0, w)
        self._engine = SuperpixelEngine(self._columns[1] - self._columns[0], h,
                                        options.superpixels)
        # The circle's outermost pixels are blurred with the black outside it (downscaling, the
        # lens): they are left out of the descriptors too.
        rim = cv2.erode(grid.valid.view(np.uint8), np.ones((2 * RIM_PX + 1, 2 * RIM_PX + 1),
                                                           np.uint8))
        self._outside = ~rim.view(bool).ravel()
        with np.errstate(invalid='ignore'):
            off_axis = np.arccos(np.clip(grid.rays[2], -1.0, 1.0))
        self._off_axis2 = np.where(grid.valid, off_axis * off_axis,
                                   0.0)[::MEAN_STEP_PX, ::MEAN_STEP_PX].ravel()

    def make(self, bgr: np.ndarray) -> Superpixels:
        """Superpixels of a full-size fisheye BGR image, computed at working resolution."""
        o = self.options
        scale = o.geometry.work_scale
        t0 = time.perf_counter()
        h, w = self.grid.shape
        small = cv2.resize(bgr[:h * scale, :w * scale], (w, h), interpolation=cv2.INTER_AREA)
        hsv = cv2.cvtColor(small, cv2.COLOR_BGR2HSV)
        c0, c1 = self._columns
        labels, count = self._engine.labels(cv2.cvtColor(np.ascontiguousarray(small[:, c0:c1]),
                                                         cv2.COLOR_BGR2Lab))
        if (c0, c1) != (0, w):
            labels = cv2.copyMakeBorder(labels, 0, 0, c0, w - c1, cv2.BORDER_REPLICATE)
        bins, n_bins = colour_bins(hsv, o.colour)
        # A superpixel on the rim of the image circle is described by its pixels inside the circle
        # only (those outside are black, no colour of the scene): label `count` collects them.
        flat = labels.ravel().copy()
        flat[self._outside] = count
        area = np.maximum(np.bincount(flat, minlength=count + 1)[:count], 1).astype(np.float32)
        value_image = np.ascontiguousarray(hsv[..., 2])
        value = np.bincount(flat, weights=value_image.ravel(), minlength=count + 1)[:count] / area
        chroma = mean_chromaticity(small, flat, count + 1)[:count]
        sampled = flat.reshape(h, w)[::MEAN_STEP_PX, ::MEAN_STEP_PX].ravel()
        off_axis2 = (np.bincount(sampled, weights=self._off_axis2, minlength=count + 1)[:count]
                     / np.maximum(np.bincount(sampled, minlength=count + 1)[:count], 1))
        hist = label_histograms(bins, flat, count + 1, n_bins)[:count]
        roots = np.sqrt(smooth_histograms(hist, o.colour))
        sharp = (
            roots if o.colour.bin_smoothing <= 0 or not o.colour.sharp_contrast else np.sqrt(hist)
        )
        # The adjacency depends on the labels only: made here, before the depth outputs come.
        starts, neighbours = adjacency(labels, count)
        return Superpixels(labels=labels, count=count, area=area, bins=bins, n_bins=n_bins,
                           roots=roots,
                           starts=starts, neighbours=neighbours, sharp_roots=sharp,
                           value_image=value_image,
                           value=value, chroma=chroma, off_axis2=off_axis2, small=small,
                           prepare_ms=(time.perf_counter() - t0) * 1e3,
                           recipe=superpixel_recipe(o))


__all__ = ['SuperpixelEngine', 'SuperpixelMaker', 'Superpixels', 'adjacency', 'mean_chromaticity',
           'superpixel_recipe',
           'touching']
