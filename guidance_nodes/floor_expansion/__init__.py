# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Stage 2.

Expand the depth camera's floor across the fisheye image by colour (expander.FloorExpander).

The paper's method: the depth floor mask, cast onto the floor plane and projected into the
fisheye, seeds a region growing over SEEDS superpixels; a superpixel joins when its
Hue-Saturation histogram resembles the seed's reference histograms and it lies below the
horizon (rays with v . n < 0) inside the image circle; the floor under obstacles (obstacle
points dropped vertically onto the plane) is removed. Beyond the paper, for precision:
- one reference per seed superpixel, from its seed pixels only (a floor of several colours
  keeps them all; an obstacle's foot inside a seed superpixel does not become a floor colour),
  and a required similarity learnt from how alike the seed's superpixels are (colour_model);
- greyish pixels go to brightness bins (a hue of a grey pixel is noise) split by a coarse tint
  when they have some saturation (a bluish grey floor is not a beige wall of its brightness),
  and a superpixel's brightness must lie in the seed's range (a dark bookcase of the floor's
  hue is not floor) (colour_bins, colour_model);
- histograms are compared after spreading a share of every bin to its neighbours, so a shadow
  or a lamp shifting the floor's colour by a bin is not a different colour (colour_bins);
- what lies above the horizon is certainly not floor: a superpixel that looks as much like
  that as like the seed (grey tiles under white walls) is kept only where a marker watershed
  (seed against above-the-horizon and seen obstacles) gives it to the seed, so the border
  falls on the edge where floor meets wall (watershed, far_markers);
- obstacles seen by the depth camera are no floor, and neither is the wearer's own body; but
  points barely over stage 1's height threshold (floor noise, a slightly tilted plane) are
  ignored, as a band of them would cut the floor in two (depth_evidence);
- refinements of the grown floor, each a step `(mask, context) -> mask` of its own module, run in
  the order of expander.STEPS (DESIGN.md, "Floor expansion pipeline").
Everything runs on a downscaled copy of the image (geometry.work_scale) and is scaled back up.
"""
