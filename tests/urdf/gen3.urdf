<?xml version="1.0"?>
<!-- Kinova Gen3, 7 degrees of freedom, for the tests. Written for helix from the frame offsets
     in Kinova's Gen3 user guide (m): base to actuator 1 0.1564; 1 to 2: 0.0054 across, 0.1284
     along; 2 to 3: 0.2104 and 0.0064; 3 to 4: 0.0064 and 0.2104; 4 to 5: 0.2084 and 0.0064;
     5 to 6: 0.1059; 6 to 7: 0.1059; 7 to the interface 0.0615 (height at home 1.1873 m).
     Joints 1, 3, 5 and 7 turn without end (continuous); 2, 4 and 6 within +-128.9, +-147.8 and
     +-120.3 degrees (2.41, 2.66, 2.23 rad). Velocity 1.3963 rad/s (joints 1-4) and 1.2218 rad/s
     (5-7). end_effector_link is the tool interface; a gripper's TCP 0.12 m out rides on it. -->
<robot name="gen3">
  <link name="base_link"/>
  <link name="shoulder_link"/>
  <link name="half_arm_1_link"/>
  <link name="half_arm_2_link"/>
  <link name="forearm_link"/>
  <link name="spherical_wrist_1_link"/>
  <link name="spherical_wrist_2_link"/>
  <link name="bracelet_link"/>
  <link name="end_effector_link"/>
  <link name="tool_frame"/>

  <joint name="joint_1" type="continuous">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.1564" rpy="3.141592653589793 0 0"/>
    <axis xyz="0 0 1"/>
    <limit velocity="1.3963" effort="39"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="shoulder_link"/>
    <child link="half_arm_1_link"/>
    <origin xyz="0 0.0054 -0.1284" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.41" upper="2.41" velocity="1.3963" effort="39"/>
  </joint>
  <joint name="joint_3" type="continuous">
    <parent link="half_arm_1_link"/>
    <child link="half_arm_2_link"/>
    <origin xyz="0 -0.2104 -0.0064" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit velocity="1.3963" effort="39"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="half_arm_2_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 0.0064 -0.2104" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.66" upper="2.66" velocity="1.3963" effort="39"/>
  </joint>
  <joint name="joint_5" type="continuous">
    <parent link="forearm_link"/>
    <child link="spherical_wrist_1_link"/>
    <origin xyz="0 -0.2084 -0.0064" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit velocity="1.2218" effort="9"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="spherical_wrist_1_link"/>
    <child link="spherical_wrist_2_link"/>
    <origin xyz="0 0 -0.1059" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.23" upper="2.23" velocity="1.2218" effort="9"/>
  </joint>
  <joint name="joint_7" type="continuous">
    <parent link="spherical_wrist_2_link"/>
    <child link="bracelet_link"/>
    <origin xyz="0 -0.1059 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit velocity="1.2218" effort="9"/>
  </joint>
  <joint name="end_effector" type="fixed">
    <parent link="bracelet_link"/>
    <child link="end_effector_link"/>
    <origin xyz="0 0 -0.0615" rpy="3.141592653589793 0 0"/>
  </joint>
  <joint name="tool_frame_joint" type="fixed">
    <parent link="end_effector_link"/>
    <child link="tool_frame"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
  </joint>
</robot>
