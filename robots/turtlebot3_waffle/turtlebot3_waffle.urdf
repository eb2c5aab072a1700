<?xml version="1.0"?>
<!-- TurtleBot3 Waffle for rlnav, written from the published specifications (ROBOTIS e-manual,
     TurtleBot3 "Specifications"): 281 x 306 x 141 mm, about 1.8 kg, wheel radius 0.033 m, wheel
     separation 0.287 m, 0.26 m/s and 1.82 rad/s (XM430-W210-T servos), an LDS-01 lidar. The
     frames sit where ROBOTIS's description puts them (the body centred 0.064 m behind the wheel axle, the
     lidar 0.122 m above base_link); two ball casters at the back. Like our Burger it carries an
     IMU and three ultrasonic frames at the front (HC-SR04 style), so both give the same state
     vector. The body is a plain box (no mesh); wheels and lidar reuse the Burger's meshes (the
     same parts). Inertias are those of the collision solids with the listed masses. -->
<robot name="turtlebot3_waffle">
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
      <origin xyz="-0.064 0 0.047" rpy="0 0 0"/>
      <geometry><box size="0.281 0.266 0.094"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="-0.064 0 0.047" rpy="0 0 0"/>
      <geometry><box size="0.281 0.266 0.094"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.064 0 0.047" rpy="0 0 0"/>
      <mass value="1.62"/>
      <inertia ixx="1.0745e-02" ixy="0" ixz="0" iyy="1.1853e-02" iyz="0" izz="2.0212e-02"/>
    </inertial>
  </link>

  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0 0.1435 0.023" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="wheel_left_link">
    <visual>
      <geometry><mesh filename="../turtlebot3_burger/meshes/wheel.obj"/></geometry>
      <material name="tire"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.033" length="0.018"/></geometry>
    </collision>
    <inertial>
      <mass value="0.0285"/>
      <inertia ixx="8.529e-06" ixy="0" ixz="0" iyy="8.529e-06" iyz="0" izz="1.5518e-05"/>
    </inertial>
  </link>

  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0 -0.1435 0.023" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="wheel_right_link">
    <visual>
      <geometry><mesh filename="../turtlebot3_burger/meshes/wheel.obj"/></geometry>
      <material name="tire"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.033" length="0.018"/></geometry>
    </collision>
    <inertial>
      <mass value="0.0285"/>
      <inertia ixx="8.529e-06" ixy="0" ixz="0" iyy="8.529e-06" iyz="0" izz="1.5518e-05"/>
    </inertial>
  </link>

  <!-- Ball casters touching the ground: their centres one radius above it. -->
  <joint name="caster_back_left_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_back_left_link"/>
    <origin xyz="-0.177 0.064 0.0" rpy="0 0 0"/>
  </joint>

  <link name="caster_back_left_link">
    <collision>
      <geometry><sphere radius="0.010"/></geometry>
    </collision>
    <inertial>
      <mass value="0.005"/>
      <inertia ixx="2.0e-07" ixy="0" ixz="0" iyy="2.0e-07" iyz="0" izz="2.0e-07"/>
    </inertial>
  </link>

  <joint name="caster_back_right_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_back_right_link"/>
    <origin xyz="-0.177 -0.064 0.0" rpy="0 0 0"/>
  </joint>

  <link name="caster_back_right_link">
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
    <origin xyz="0 0 0.068" rpy="0 0 0"/>
  </joint>
  <link name="imu_link"/>

  <joint name="scan_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base_scan"/>
    <origin xyz="-0.064 0 0.122" rpy="0 0 0"/>
  </joint>

  <link name="base_scan">
    <visual>
      <geometry><mesh filename="../turtlebot3_burger/meshes/lds.obj"/></geometry>
      <material name="lidar"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.035" length="0.0315"/></geometry>
    </collision>
    <inertial>
      <mass value="0.114"/>
      <inertia ixx="4.434e-05" ixy="0" ixz="0" iyy="4.434e-05" iyz="0" izz="6.9825e-05"/>
    </inertial>
  </link>

  <joint name="sonar_front_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_front"/>
    <origin xyz="0.065 0 0.040" rpy="0 0 0"/>
  </joint>
  <link name="sonar_front"/>

  <joint name="sonar_front_left_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_front_left"/>
    <origin xyz="0.060 0.100 0.040" rpy="0 0 0.5235987755982988"/>
  </joint>
  <link name="sonar_front_left"/>

  <joint name="sonar_front_right_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_front_right"/>
    <origin xyz="0.060 -0.100 0.040" rpy="0 0 -0.5235987755982988"/>
  </joint>
  <link name="sonar_front_right"/>
</robot>
