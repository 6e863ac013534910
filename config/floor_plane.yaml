# floor_plane: /depth/image_raw -> /floor/plane, /floor/depth_mask, /floor/points, /obstacles/points
# Only values that differ from the defaults belong here. The defaults, ranges and descriptions
# are those of guidance_nodes/floor_plane_options.py (FloorOptions) and of the node module's
# wiring parameters; `ros2 param describe /floor_plane NAME` shows them.
floor_plane:
  ros__parameters: {}
