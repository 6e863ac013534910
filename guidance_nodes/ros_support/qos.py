# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""QoS profiles of the graph."""
from rclpy.qos import DurabilityPolicy
from rclpy.qos import HistoryPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy

# Camera and processing streams: reliable (lockstep replay must not lose a frame), short queue.
STREAM_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                        depth=5, durability=DurabilityPolicy.VOLATILE)

# Inputs of the critical path (depth / fisheye -> floor_plane -> floor_expansion -> free_space): a
# queue of 10 rides out a second of CPU contention at 15 Hz (the fisheye frame waits in DDS while
# floor_expansion works on an earlier one) instead of losing captures at the reader; the side
# branches keep STREAM_QOS and skip a backlog instead. The drivers publish with it too: a reliable
# writer keeping only 5 drops what a momentarily slow reader has not yet acknowledged (a consumer
# process at load 14 got 3 of 7 depth frames).
CAPTURE_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                         depth=10, durability=DurabilityPolicy.VOLATILE)

# Latched like map_server: a subscriber that joins late gets the last message (grid, camera_info).
LATCHED_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                         depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)

# /tf, as tf2_ros's TransformBroadcaster offers it (/tf_static takes LATCHED_QOS, as its
# StaticTransformBroadcaster does).
TF_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                    depth=100, durability=DurabilityPolicy.VOLATILE)

# /diagnostics, as the diagnostic_updater publishes it.
DIAGNOSTICS_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE,
                             history=HistoryPolicy.KEEP_LAST,
                             depth=10, durability=DurabilityPolicy.VOLATILE)

# How often a pairing node looks for frames whose inputs did not come in time (input_wait_s,
# 0.5 s by default). Every tick wakes the node's executor (~0.2 ms of Python): 50 Hz timers in
# four nodes cost the graph several % of a core for no better answer.
WAIT_CHECK_PERIOD_S = 0.1

# Depth outputs a critical-path node keeps for pairing: 3 s of a 30 Hz depth camera, so that a
# fisheye frame answered late (a backlog) still finds its plane instead of waiting out.
CAPTURE_CACHE_FRAMES = 90
