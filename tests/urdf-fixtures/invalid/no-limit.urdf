<?xml version="1.0"?>
<!-- A revolute joint without limit. -->
<robot name="no_limit">
  <link name="base"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="tip"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/></joint>
</robot>
