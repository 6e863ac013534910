# overlay: the picture for a person on /guidance/overlay
# Only values that differ from the defaults belong here. The defaults, ranges and descriptions
# are those of guidance_nodes/overlay.py (OverlayOptions) and of the node module's
# wiring parameters; `ros2 param describe /overlay NAME` shows them.
overlay:
  ros__parameters: {}
