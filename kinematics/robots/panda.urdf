<?xml version="1.0"?>
<!-- Franka Emika Panda arm: joint origins of Franka's franka_description URDF (they equal the
     modified DH table of the Franka docs), libfranka limits, tool frame = flange panda_link8
     0.107 m beyond joint 7. Franka's own coarse collision capsules (franka_description), base radii,
     not inflated by the 0.03 m safety distance, hand included (see splice_kinematics::robot).
     Generated to match Robot::panda(). -->
<robot name="panda">
  <link name="panda_link0">
    <collision>
      <origin xyz="-0.075 0.0 0.06" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.06" length="0.03"/></geometry>
    </collision>
  </link>
  <link name="panda_link1">
    <collision>
      <origin xyz="0.0 0.0 -0.1915" rpy="0 0 0"/>
      <geometry><capsule radius="0.06" length="0.2829999999999999"/></geometry>
    </collision>
  </link>
  <link name="panda_link2">
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <geometry><capsule radius="0.06" length="0.12"/></geometry>
    </collision>
  </link>
  <link name="panda_link3">
    <collision>
      <origin xyz="0.0 0.0 -0.145" rpy="0 0 0"/>
      <geometry><capsule radius="0.06" length="0.14999999999999997"/></geometry>
    </collision>
  </link>
  <link name="panda_link4">
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <geometry><capsule radius="0.06" length="0.12"/></geometry>
    </collision>
  </link>
  <link name="panda_link5">
    <collision>
      <origin xyz="0.0 0.0 -0.26" rpy="0 0 0"/>
      <geometry><capsule radius="0.06" length="0.09999999999999998"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0 0.08 -0.13" rpy="0 0 0"/>
      <geometry><capsule radius="0.025" length="0.14"/></geometry>
    </collision>
  </link>
  <link name="panda_link6">
    <collision>
      <origin xyz="0.0 0.0 -0.03" rpy="0 0 0"/>
      <geometry><capsule radius="0.05" length="0.08"/></geometry>
    </collision>
  </link>
  <link name="panda_link7">
    <collision>
      <origin xyz="0.0 0.0 0.009999999999999998" rpy="0 0 0"/>
      <geometry><capsule radius="0.04" length="0.14"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.042426406871192854 0.042426406871192854 0.082" rpy="0 1.5707963267948966 0.7853981633974483"/>
      <geometry><capsule radius="0.03" length="0.01"/></geometry>
    </collision>
  </link>
  <!-- The hand (franka_hand.xacro) rides on the flange; hand frame = flange turned -pi/4 about z,
       capsule axes along the hand's y. -->
  <link name="panda_link8">
    <collision>
      <origin xyz="0 0 0.04" rpy="-1.5707963267948966 0 -0.7853981633974483"/>
      <geometry><capsule radius="0.04" length="0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.1" rpy="-1.5707963267948966 0 -0.7853981633974483"/>
      <geometry><capsule radius="0.02" length="0.1"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0.0 0.0 0.333" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="0" velocity="2.175"/>
  </joint>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="0" velocity="2.175"/>
  </joint>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0.0 -0.316 0.0" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="0" velocity="2.175"/>
  </joint>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0.0 0.0" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="0" velocity="2.175"/>
  </joint>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0.0" rpy="-1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="0" velocity="2.61"/>
  </joint>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="0" velocity="2.61"/>
  </joint>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0.0 0.0" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="0" velocity="2.61"/>
  </joint>
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0.0 0.0 0.107" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
