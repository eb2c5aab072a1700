<?xml version="1.0"?>
<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="ns" default=""/>
  <xacro:property name="namespace" value="$(arg ns)"/>
  <xacro:property name="r" value="0.033"/>
  <xacro:property name="sep" value="${2 * 0.08}"/>
  <xacro:property name="half" value="${sep / 2}"/>
  <link name="${namespace}base_link"/>
  <link name="wheel"><visual><geometry><cylinder radius="${r}" length="${-(0.018 - 0.036) * 1}"/></geometry></visual></link>
  <joint name="j" type="continuous"><parent link="base_link"/><child link="wheel"/><origin xyz="0 ${half} ${r + 0.001}"/><axis xyz="0 1 0"/></joint>
  <!-- <xacro:property name="hidden" value="1"/> -->
</robot>
