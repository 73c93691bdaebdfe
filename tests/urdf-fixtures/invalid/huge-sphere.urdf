<?xml version="1.0"?>
<!-- A sphere of radius 1e9 m, beyond the 10 m limit on radii. -->
<robot name="huge_sphere">
  <link name="base"><collision><geometry><sphere radius="1e9"/></geometry></collision></link>
  <link name="tip"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
