<?xml version="1.0"?>
<!-- The PUMA560 in modified (Craig) DH, written as a URDF by hand: joint i has origin
     rpy = (alpha_{i-1}, 0, 0) and xyz = (a_{i-1}, -d_i sin alpha_{i-1}, d_i cos alpha_{i-1}) in metres, axis z;
     the same arm as craig-puma.robot.toml (tests/urdf.rs compares their frames). -->
<robot name="craig_puma">
  <link name="link0"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="link1"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="link2"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="link3"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="link4"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="link5"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="link6"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="joint1" type="revolute"><origin xyz="0 0 0" rpy="0 0 0"/><parent link="link0"/><child link="link1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="joint2" type="revolute"><origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><parent link="link1"/><child link="link2"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="joint3" type="revolute"><origin xyz="0.4318 0 0.14909" rpy="0 0 0"/><parent link="link2"/><child link="link3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="joint4" type="revolute"><origin xyz="-0.02032 0.43307 0" rpy="-1.5707963267948966 0 0"/><parent link="link3"/><child link="link4"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="joint5" type="revolute"><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><parent link="link4"/><child link="link5"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="joint6" type="revolute"><origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><parent link="link5"/><child link="link6"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>
