<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>aeroassist_ros</name>
  <version>0.1.0</version>
  <description>
    Guidance simulation of an aeroassisted (synergistic) orbit plane change: minimum-fuel trajectory
    planning (CasADi + IPOPT), inverse simulation of the aerodynamic and propulsive controls, 6-DOF
    dynamics on a rotating spherical Earth, and MCAP recording and analysis.
  </description>
  <maintainer email="maintainers@aeroassist-ros.example">aeroassist_ros maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- ROS packages: every one the nodes, the analysis and the launch file import. -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>aeroassist_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <!-- Python libraries, by their rosdep keys (rosdistro rosdep/base.yaml, python.yaml).
       ussa1976 has no key: `pip install ussa1976==0.3.4` (see README); nor are dask and
       distributed declared here (only `aeroassist campaign` needs them):
       `pip install dask==2026.11.0 distributed==2026.11.0`. -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>casadi-pip</exec_depend>
  <exec_depend>mcap-ros2-support</exec_depend>

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-catkin-pkg</test_depend>
  <test_depend>python3-rosbags-pip</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
