<?xml version="1.0"?>
<!-- A small made-up arm for the tests, with what the published arms lack: a prismatic joint, a
     continuous joint, fixed joints between moving ones, axes that are not unit vectors (the
     reader normalises them, as the URDF spec asks) and rotated joint frames. Branches off the
     chain base -> wrist: a lidar on the base and a wheel (continuous) on the column. -->
<robot name="slider_arm">
  <link name="base"/>
  <link name="lidar"/>
  <link name="column"/>
  <link name="wheel"/>
  <link name="column_top"/>
  <link name="carriage"/>
  <link name="forearm"/>
  <link name="wrist"/>
  <link name="gripper"/>

  <joint name="lidar_mount" type="fixed">
    <parent link="base"/>
    <child link="lidar"/>
    <origin xyz="0.1 0 0.05" rpy="0 0 0"/>
  </joint>
  <joint name="swivel" type="revolute">
    <parent link="base"/>
    <child link="column"/>
    <origin xyz="0 0 0.2" rpy="0 0 0.3"/>
    <axis xyz="0 0 2"/>
    <limit lower="-2.5" upper="2.5" velocity="1.5" effort="50"/>
  </joint>
  <joint name="wheel_joint" type="continuous">
    <parent link="column"/>
    <child link="wheel"/>
    <origin xyz="0 0.1 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit velocity="10" effort="5"/>
  </joint>
  <joint name="column_extension" type="fixed">
    <parent link="column"/>
    <child link="column_top"/>
    <origin xyz="0.05 0 0.3" rpy="0.1 -0.2 0.05"/>
  </joint>
  <joint name="lift" type="prismatic">
    <parent link="column_top"/>
    <child link="carriage"/>
    <origin xyz="0 0.02 0.1" rpy="0 0 0"/>
    <axis xyz="0.1 0 1"/>
    <limit lower="-0.15" upper="0.25" velocity="0.3" effort="200"/>
  </joint>
  <joint name="roll" type="continuous">
    <parent link="carriage"/>
    <child link="forearm"/>
    <origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <limit velocity="2.0" effort="20"/>
  </joint>
  <joint name="pitch" type="revolute">
    <parent link="forearm"/>
    <child link="wrist"/>
    <origin xyz="0.03 -0.01 0.2" rpy="-0.4 0 0.7"/>
    <axis xyz="0.6 0 0.8"/>
    <limit lower="-1.9" upper="1.2" velocity="2.5" effort="10"/>
  </joint>
  <joint name="gripper_mount" type="fixed">
    <parent link="wrist"/>
    <child link="gripper"/>
    <origin xyz="0 0 0.08" rpy="0.2 0.3 -0.1"/>
  </joint>
</robot>
