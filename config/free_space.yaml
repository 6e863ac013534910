# free_space: expanded floor -> /free_space/grid (latched) and /free_space/scan
# Only values that differ from the defaults belong here. The defaults, ranges and descriptions
# are those of guidance_nodes/free_space.py (GridSpec as grid.*, FreeSpaceOptions) and of the node module's
# wiring parameters; `ros2 param describe /free_space NAME` shows them.
free_space:
  ros__parameters: {}
