<?xml version="1.0"?>
<!-- A joint origin 1e15 m away, beyond the 100 m limit on every coordinate. -->
<robot name="huge_origin">
  <link name="base"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="tip"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="j1" type="revolute"><origin xyz="1e15 0 0" rpy="0 0 0"/><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
