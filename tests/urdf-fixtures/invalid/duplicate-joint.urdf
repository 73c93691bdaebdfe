<?xml version="1.0"?>
<!-- Two joints named j1 in one robot: a log column or a programme could not tell them apart. -->
<robot name="duplicate_joint">
  <link name="base"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="mid"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="tip"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="mid"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j1" type="revolute"><parent link="mid"/><child link="tip"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
