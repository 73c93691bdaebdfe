<?xml version="1.0"?>
<!-- A floating joint: a type workcell does not move. -->
<robot name="floating">
  <link name="base"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="tip"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="j1" type="floating"><parent link="base"/><child link="tip"/></joint>
</robot>
