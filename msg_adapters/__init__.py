"""Conversions between numpy arrays and ROS 2 messages, for rclpy and rosbags message objects alike."""
