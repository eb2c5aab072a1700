<?xml version="1.0"?>
<robot name="r">
  <link name="base_link"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="wheel_left_link"><collision><geometry><cylinder radius="0.033" length="0.018"/></geometry></collision></link>
  <joint name="wheel_left_joint" type="continuous"><parent link="base_link"/><child link="wheel_left_link"/><origin xyz="0 0.08 0" rpy="-1.57 0 0"/><axis xyz="0 0 1"/></joint>
</robot>
