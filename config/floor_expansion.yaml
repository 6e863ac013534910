# floor_expansion: fisheye image + /floor/plane + /floor/depth_mask -> /floor/expanded_mask
# Only values that differ from the defaults: the node's PARAMS (rig_file, pair_tolerance_s,
# input_wait_s) and the expander's options, one parameter per field of ExpansionOptions
# (guidance_nodes/floor_expansion/expansion_options.py), named by group: `growing.similarity_min`,
# `watershed.enabled`, ... (`ros2 param describe /floor_expansion <name>` says what each is).
# The launcher passes rig_file (replay: the bag's rig.yaml).
floor_expansion:
  ros__parameters: {}
