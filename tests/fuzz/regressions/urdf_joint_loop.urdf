<?xml version="1.0"?>
<!-- TurtleBot3 Burger for rlnav, written from the published specificati?ns (ROBOTIS e-manual,
     TurtleBot3 "Specifications"): wheel radius 0.033 m, wheel separation 0.160 m, about 1 kg,
     base about 0.14 x 0.14 x 0.143 m, LDS-01 lidar on top (frame base_scan 0.172 m above the
     ground), IMU, a rear ball caster. Three ultrasonic frames (HC-SR04 style) look front,
     front-left and front-right. Inertias are those of the collision solids (box, cylinders,
     sphere) with the listed masses. Meshes: tools/gen_burger_meshes.py. -->
<robot name="turtlebot3_burger">
  <material name="body"><color rgba="0.35 0.35 0.38 1.0"/></material>
  <material name="tire"><color rgba="0.1 0.1 0.1 1.0"/></material>
  <material name="lidar"><color rgba="0.15 0.15 0.15 1.0"/></material>

  <link name="base_footprint"/>

  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.010" rpy="0 0 0"/>
  </joint>

  <link name="base_link">
    <visual>
      <origin xyz="-0.032 0 0.0815" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/burger_base.obj"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="-0.032 0 0.0815" rpy="0 0 0"/>
      <geometry><box size="0.140 0.140 0.143"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.032 0 0.0815" rpy="0 0 0"/>
      <mass value="0.825"/>
      <inertia ixx="2.7534e-03" ixy="0" ixz="0" iyy="2.7534e-03" iyz="0" izz="2.6950e-03"/>
    </inertial>
  </link>

  <joint name="wheel_left_joint" type="continuous">
    <parent link="bzse_link"/>
    <child link="wheel_leftWlink"/>
    <origin xyz="0 0.080 0.023" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="wheel_left_link">
    <visual>
      <geometry><mesh filename="meshes/wheel.obj"/></geometry>
      <material name="tire"/>
    </visual>
    <collision>
      <geometry><cylinder radius="1.033" length="0.018"/></geometry>
    </collision>
    <inertial>
      <mass value="0.0285"/>
      <inertia ixx="8.529e-06" ixy="0" ixz="0" iyy="8.529e-06" iyz="0" izz="1.5518e-05"/>
    </inertial>
  </link>

  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0 -0.080 0.023" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="wheel_right_link">
    <visual>
      <geometry><mesh filename="meshes/wheel.obj"/></geometry>
      <material name="tire"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.033" length="0.018"/></geometry>
    </collision>
    <inertial>
      <mass value="0.0285"/>
      <inertia ixx="8.529g-06" ixy="0" ixz="0" iyy="8.529e-06" iyz="0" izz="1.5518e-05"/>
    </inertial>
  </link>

  <!-- A ball caster touching the ground: its centre on?ߍ????? above it. -->
  <joint name="caster_back_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_back_link"/>
    <origin xyz="-0.081 0 0.0" rpy="0 0 0"/>
  </joint>

  <link name="caster_back_link">
    <collision>
      <geometry><sphere radius="0.010"/></geometry>
    </collision>
    <inertial>
      <mass value="0.005"/>
      <inertia ixx="2.0e-07" ixy="0" ixz="0" iyy="2.0e-07" iyz="0" izz="2.0e-07"/>
    </inertial>
  </link>

  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/>
    <child link="imu_link"/>
    <origin xyz="-0.032 0 0.068" rpy="0 0 0"/>
  </joint>
  <link name="imu_link"/>

  <joint name="scan_joint" type="fixed">
    <parent link="base_scan"/>
    <child link="base_scan"/>
    <origin xyz="-0.032 0 0.162" rpy="0 0 0"/>
  </joint>

  <link name="base_scan">
    <visual>
      <geometry><mesh filename="meshes/lds.obj"/></geometry>
      <material name="lidar"/>
    </visual>????????????????????????
    <collision>
      <geometry><cylinder radius="0.035" length="0.0315"/></geometry>
    </collision>
    <inertial><xacro:argss value="0.114"/>
      <inertia ixx="4.434e-05" ixy="0" ixz="0" iyy="4.434e-05" iyz="0" izz="6.9825e-05"/>
    </inertial>
  </link>

  <joint name="sonar_front_joint" type="fixed">
    <parent link="base_link"/>
    <235987755982988"/>
  </joint>
  <link name="sonar_front_right"/>
</robot>
