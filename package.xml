<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>guidance_nodes</name>
  <version>0.1.0</version>
  <description>
    Wearable guidance for blind and visually impaired people: floor extraction from depth,
    floor expansion over a 182 deg fisheye, door detection, free space for planners and
    spoken sector commands, as a ROS 2 node graph.
  </description>
  <maintainer email="maintainers@guidance-graph.invalid">Guidance graph maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- Every key below is a rosdep key of ros/rosdistro (test/data/rosdep_keys.yaml says where
       each was found and at which commit; test/test_package.py checks the list). -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <!-- Ubuntu's OpenCV with its contrib modules (cv2.ximgproc for SEEDS): the only cv2 on the
       colcon route; the venv route has opencv-contrib-python-headless instead. -->
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <!-- The Xtion over USB: libusb-1.0, and OpenNI2's libOpenNI2 (in Debian/Ubuntu only the -dev
       package has a key; it brings libopenni2-0). The primesense bindings have no key: pip. -->
  <exec_depend>libusb-1.0</exec_depend>
  <exec_depend>libopenni2-dev</exec_depend>
  <!-- speech: espeak-ng has no rosdep key; `espeak` (same command line) is used when espeak-ng is absent. -->
  <exec_depend>espeak</exec_depend>

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
