"""rclpy nodes: each module wires parameters, topics and diagnostics around an algorithm."""
