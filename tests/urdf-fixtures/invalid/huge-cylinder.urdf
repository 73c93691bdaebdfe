<?xml version="1.0"?>
<!-- A cylinder 1e15 m long (1e18 mm), far beyond the 100 m limit on every length. -->
<robot name="huge_cylinder">
  <link name="base"><collision><geometry><cylinder radius="0.05" length="1e15"/></geometry></collision></link>
  <link name="tip"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
