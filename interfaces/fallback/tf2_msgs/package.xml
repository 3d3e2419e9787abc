<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <!-- The TFMessage of ROS 2's tf2_msgs (geometry2), from its interface definition only: built
       where the environment has no tf2_msgs (the PyPI wheels ship none). Same type name,
       definition and type hash as upstream, so it interoperates with real ROS nodes. With a
       ROS installation the system's tf2_msgs is used and this is not built. -->
  <name>tf2_msgs</name>
  <version>0.36.0</version>
  <description>The TFMessage interface of tf2 (/tf, /tf_static), from its definition.</description>
  <maintainer email="maintainers@aeroassist-ros.example">aeroassist_ros maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>geometry_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>

  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
