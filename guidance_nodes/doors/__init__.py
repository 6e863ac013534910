# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Door detection (the paper's Two-line and One-line hypotheses), one module per stage.

detector.py runs them.

options.py          every threshold of the stages below (one group each), the node's parameters
vertical_view.py    the fisheye resampled so that world-vertical lines are view columns
floor_boundary.py   per view column, where the expanded floor ends: the foot of what stands there
wall_foot.py        the boundary carried up to the floor-wall junction the image shows; straight
walls along it lines.py            vertical lines: columns with edge support over a door post's
span hypotheses.py       pairs of lines a door's width apart, their feet on a wall line fitted to
the boundary one_line.py         One-line hypotheses: a single jamb and the door to one side of it
along its wall wall_check.py       does the floor boundary say the pair stands in a wall (not a
wardrobe, a cabinet's edge)? texture.py          the wall through a pair resampled fronto-parallel
in CIE Lab, and its blocks' colours verification.py     is that texture a door: one colour from the
floor to a top edge at a door's height? one_line_verify.py  the region beside one jamb measured
along the wall, verify() on it, the paper's checks cross_ratio.py      a point's height on a
vertical line from its image and the camera's height detector.py         DoorDetector: the stages
above for one frame -> Door results (DoorResult) picture.py          the vertical view with
boundary, lines, hypotheses and doors drawn, for people medians.py          the one median helper
of the stages (np.partition, no np.median overhead)
"""
