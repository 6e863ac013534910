"""rclpy plumbing shared by the nodes: parameters, diagnostics, QoS profiles and the runner."""
