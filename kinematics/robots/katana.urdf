<?xml version="1.0"?>
<!-- Neuronics Katana 6M180, joint convention of the ROS uos/katana_driver 300/400-series
     URDF (katana_description/urdf/katana_300_6m180.urdf.xacro), tool frame = 6M180 TCP
     (L34 = 0.1523 + 0.1505 = 0.3028 m). Collision capsules: splice-kinematics estimates
     (see splice_kinematics::robot). Generated to match Robot::katana(). -->
<robot name="katana">
  <link name="katana_base_link">
    <collision>
      <origin xyz="0.0 0.0 0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.14"/></geometry>
    </collision>
  </link>
  <link name="katana_motor1_pan_link">
    <collision>
      <origin xyz="0.0 0.0 -0.035" rpy="0 0 0"/>
      <geometry><capsule radius="0.06" length="0.07"/></geometry>
    </collision>
  </link>
  <link name="katana_motor2_lift_link">
    <collision>
      <origin xyz="0.095 0.0 0.0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.045" length="0.19"/></geometry>
    </collision>
  </link>
  <link name="katana_motor3_lift_link">
    <collision>
      <origin xyz="0.0695 0.0 0.0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.04" length="0.139"/></geometry>
    </collision>
  </link>
  <link name="katana_motor4_lift_link">
    <collision>
      <origin xyz="0.07615 0.0 0.0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.035" length="0.1523"/></geometry>
    </collision>
  </link>
  <link name="katana_motor5_wrist_roll_link">
    <collision>
      <origin xyz="0.0 0.0 -0.06999999999999999" rpy="0 0 0"/>
      <geometry><capsule radius="0.045" length="0.09999999999999999"/></geometry>
    </collision>
  </link>
  <link name="katana_gripper_tool_frame"/>
  <joint name="katana_motor1_pan_joint" type="revolute">
    <parent link="katana_base_link"/>
    <child link="katana_motor1_pan_link"/>
    <origin xyz="0.0 0.0 0.2015" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.025528" upper="2.891097" effort="0" velocity="2.208932"/>
  </joint>
  <joint name="katana_motor2_lift_joint" type="revolute">
    <parent link="katana_motor1_pan_link"/>
    <child link="katana_motor2_lift_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.135228" upper="2.168572" effort="0" velocity="1.190799"/>
  </joint>
  <joint name="katana_motor3_lift_joint" type="revolute">
    <parent link="katana_motor2_lift_link"/>
    <child link="katana_motor3_lift_link"/>
    <origin xyz="0.19 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.221804" upper="2.054223" effort="0" velocity="1.190799"/>
  </joint>
  <joint name="katana_motor4_lift_joint" type="revolute">
    <parent link="katana_motor3_lift_link"/>
    <child link="katana_motor4_lift_link"/>
    <origin xyz="0.139 0.0 0.0" rpy="3.141592653589793 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.033309" upper="1.876133" effort="0" velocity="2.208932"/>
  </joint>
  <joint name="katana_motor5_wrist_roll_joint" type="revolute">
    <parent link="katana_motor4_lift_link"/>
    <child link="katana_motor5_wrist_roll_link"/>
    <origin xyz="0.1523 0.0 0.0" rpy="1.5707963267948966 0.0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.99324" upper="2.870985" effort="0" velocity="2.208932"/>
  </joint>
  <joint name="katana_gripper_tool_frame_joint" type="fixed">
    <parent link="katana_motor5_wrist_roll_link"/>
    <child link="katana_gripper_tool_frame"/>
    <origin xyz="0.0 0.0 -0.1505" rpy="0.0 1.5707963267948966 0.0"/>
  </joint>
</robot>
