"""Door detection (the paper's Two-line method), one module per stage; detector.py runs them in order.

options.py          every threshold of the stages below (one group each), the node's parameters
vertical_view.py    the fisheye resampled so that world-vertical lines are view columns
floor_boundary.py   per view column, where the expanded floor ends: the foot of what stands there
lines.py            vertical lines: columns with edge support over a door post's span
hypotheses.py       pairs of lines a door's width apart, their feet on a wall line fitted to the boundary
wall_check.py       does the floor boundary say the pair stands in a wall (not a wardrobe, a cabinet's edge)?
texture.py          the wall through a pair resampled fronto-parallel in CIE Lab, and its blocks' colours
verification.py     is that texture a door: one colour from the floor to a top edge at a door's height?
detector.py         DoorDetector: the stages above for one frame -> Door results (DoorResult)
picture.py          the vertical view with boundary, lines, hypotheses and doors drawn, for people
medians.py          the one median helper of the stages (np.partition, no np.median overhead)
"""
