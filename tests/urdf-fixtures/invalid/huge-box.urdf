<?xml version="1.0"?>
<!-- A box 200 m long, beyond the 100 m limit on every length. -->
<robot name="huge_box">
  <link name="base"><collision><geometry><box size="0.1 200 0.1"/></geometry></collision></link>
  <link name="tip"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
