# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Time to unproject a whole image grid and project it back, per camera model (medians)."""
from __future__ import annotations

import statistics
import time

from guidance_nodes.geometry.camera_models import EquidistantModel
from guidance_nodes.geometry.camera_models import OcamModel
from guidance_nodes.geometry.camera_models import PinholeModel
from guidance_nodes.geometry.camera_models import read_ocam_calib
from guidance_nodes.paths import real_data
import numpy as np

REPEATS = 20


def _median_ms(fn) -> float:
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        fn()
        times.append((time.perf_counter() - start) * 1e3)
    return statistics.median(times)


def _models():
    yield 'pinhole 640x480', PinholeModel(width=640, height=480, fx=570.3, fy=570.3, cx=319.5,
                                          cy=239.5)
    yield 'equidistant 1280x960 (k=0)', EquidistantModel(width=1280, height=960, fx=330, fy=330,
                                                         cx=639.5, cy=479.5, k=(0, 0, 0, 0),
                                                         fov_deg=182)
    yield 'equidistant 1280x960 (k!=0)', EquidistantModel(width=1280, height=960, fx=330, fy=330,
                                                          cx=639.5,
                                                          cy=479.5,
                                                          k=(0.02, -0.01, 0.003, -0.0004),
                                                          fov_deg=182)
    calib = real_data('ocam_corridor_komatsu') / 'calib_results_0.txt'
    if calib.is_file():
        real = read_ocam_calib(calib)
        yield 'ocam 1600x1600 (real corridor)', OcamModel(calib=real, fov_deg=185)
        # The same lens scaled to the rig's 1280x960, to compare at the rig's size.
        yield 'ocam 1280x960 (same lens, cropped)', OcamModel(
            calib=type(real)(**{**real.__dict__, 'height': 960, 'width': 1280,
                                'xc': 479.5, 'yc': 639.5}), fov_deg=185)


def main() -> None:
    print(f'{"model":36s} {"unproject grid ms":>18s} {"project back ms":>16s} {"max err px":>11s}')
    for name, model in _models():
        grid = model.pixel_grid()
        rays, valid = model.unproject(grid)
        unproject_ms = _median_ms(lambda: model.unproject(grid))
        project_ms = _median_ms(lambda: model.project(rays[valid]))
        back, _ = model.project(rays[valid])
        err = float(np.max(np.abs(back - grid[valid])))
        print(f'{name:36s} {unproject_ms:18.1f} {project_ms:16.1f} {err:11.2e}')
    print(
        f'(medians of {REPEATS}; pixel_rays() caches the grid once per calibration, so nodes pay'
        ' this once)')


if __name__ == '__main__':
    main()
