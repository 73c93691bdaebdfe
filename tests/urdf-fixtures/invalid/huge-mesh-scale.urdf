<?xml version="1.0"?>
<!-- A one-metre triangle scaled by a million: its vertices land 1e6 m away. -->
<robot name="huge_mesh_scale">
  <link name="base"><collision><geometry><mesh filename="meshes/triangle.stl" scale="1e6 1e6 1e6"/></geometry></collision></link>
  <link name="tip"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
