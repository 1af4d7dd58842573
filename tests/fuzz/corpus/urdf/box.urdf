<?xml version="1.0"?>
<robot name="box">
  <link name="base"><visual><geometry><box size="0.5 0.4 0.8"/></geometry></visual></link>
  <link name="door"><visual><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.02 0.7"/></geometry></visual></link>
  <link name="drawer"><visual><geometry><cylinder radius="0.05" length="0.1"/></geometry></visual></link>
  <joint name="hinge" type="revolute"><parent link="base"/><child link="door"/>
    <origin xyz="0.25 -0.2 0.4" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="0" upper="1.57" effort="5" velocity="1"/></joint>
  <joint name="slide" type="prismatic"><parent link="base"/><child link="drawer"/>
    <origin xyz="0.25 0.1 0.2"/><axis xyz="1 0 0"/><limit lower="0" upper="0.3" effort="5" velocity="1"/></joint>
</robot>
