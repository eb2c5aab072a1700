<?xml ve<?xml version="1.0"?>
<robot name="r">
  <link name="base_link"><inertial><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="1" iyz="4" izz="1"/></inertial>
  <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  ““““rsion="1.0"?>
<robot name="r">
  <link name="base_link"><inertial><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="1" iyz="4" izz="1"/></inertial>
  <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  ““““““ô““““““““ƒ“““““““““““““““““““““““““““ô““