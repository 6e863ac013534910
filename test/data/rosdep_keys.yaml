# The rosdep keys package.xml may name, each found in a snapshot of github.com/ros/rosdistro:
# ROS packages in jazzy/distribution.yaml (release repository and version there), system and pip
# keys in rosdep/base.yaml or rosdep/python.yaml (with what they install on Ubuntu). Only these
# keys are kept here, not the snapshot. test/test_package.py checks package.xml against it.
rosdistro_commit: 8468e88ccd523427f9131e39d2af0938f1c298b2   # 2026-08-22
keys:
  rclpy: jazzy/distribution.yaml, repository rclpy 7.1.11-1
  rcl_interfaces: jazzy/distribution.yaml, repository rcl_interfaces 2.0.4-1
  builtin_interfaces: jazzy/distribution.yaml, repository rcl_interfaces 2.0.4-1
  rosgraph_msgs: jazzy/distribution.yaml, repository rcl_interfaces 2.0.4-1
  std_msgs: jazzy/distribution.yaml, repository common_interfaces 5.3.8-1
  sensor_msgs: jazzy/distribution.yaml, repository common_interfaces 5.3.8-1
  geometry_msgs: jazzy/distribution.yaml, repository common_interfaces 5.3.8-1
  nav_msgs: jazzy/distribution.yaml, repository common_interfaces 5.3.8-1
  visualization_msgs: jazzy/distribution.yaml, repository common_interfaces 5.3.8-1
  diagnostic_msgs: jazzy/distribution.yaml, repository common_interfaces 5.3.8-1
  tf2_msgs: jazzy/distribution.yaml, repository geometry2 0.36.22-1
  launch: jazzy/distribution.yaml, repository launch 3.4.11-1
  launch_ros: jazzy/distribution.yaml, repository launch_ros 0.26.12-1
  ament_flake8: jazzy/distribution.yaml, repository ament_lint 0.17.5-1 (test_depend)
  ament_pep257: jazzy/distribution.yaml, repository ament_lint 0.17.5-1 (test_depend)
  python3-numpy: rosdep/python.yaml, ubuntu python3-numpy
  python3-opencv: rosdep/python.yaml, ubuntu python3-opencv
  python3-yaml: rosdep/python.yaml, ubuntu python3-yaml
  python3-rosbags-pip: rosdep/python.yaml, ubuntu pip rosbags
  python3-pytest: rosdep/python.yaml, ubuntu python3-pytest
  python3-open3d-pip: rosdep/python.yaml, ubuntu pip open3d (benchmarks only; not declared)
  libusb-1.0: rosdep/base.yaml, ubuntu libusb-1.0-0
  libopenni2-dev: rosdep/base.yaml, ubuntu libopenni2-dev
  espeak: rosdep/base.yaml, ubuntu espeak
# Not keys in that snapshot (so never declared): espeak-ng, libopenni2-0, python3-primesense(-pip).
