<?xml version="1.0"?>
<!-- A non-finite number in a joint origin. -->
<robot name="nan_origin">
  <link name="base"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="tip"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="j1" type="revolute"><origin xyz="NaN 0 0" rpy="0 0 0"/><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
