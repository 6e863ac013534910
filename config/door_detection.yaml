# door_detection: fisheye + expanded floor mask + floor plane -> /doors/poses, /doors/markers.
# Restrictive on purpose: a false door sends a blind user into a wall.
# Only values that differ from the defaults belong here: the node's own parameters (rig_file,
# pair_tolerance_s, input_wait_s, image_reduction, max_rate_hz) are in nodes/door_detection_node.py,
# the detector's (view.*, boundary.*, lines.*, hypotheses.*, verify.*, door_thickness_m, ...) in
# guidance_nodes/doors/options.py, the tracker's (tracker.confirm_captures, tracker.gate.*,
# tracker.smoothing.*, ...) in guidance_nodes/doors/tracker.py and pose_filter.py;
# `ros2 param describe /door_detection <name>` says what each is.
# Today every default is the value used.
door_detection:
  ros__parameters: {}
